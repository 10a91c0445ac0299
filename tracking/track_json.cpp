#include "tracking/track_json.h"

#include <cmath>
#include <fstream>

#include "core/angles.h"
#include "core/time.h"
#include "tracking/measurement.h"

namespace aotrack::tracking {
namespace {

using nlohmann::json;

json vec3(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

const char* detector_names[] = {"morphological", "differencing"};

std::string_view polarity_text(core::Polarity p) { return core::polarity_name(p); }

class Reader {
 public:
  Reader(const json& j, const std::string& where) : j_(j), where_(where) {}
  bool failed() const { return !error_.empty(); }
  const std::string& error() const { return error_; }

  const json* field(const char* key, bool required = true) {
    if (failed()) return nullptr;
    auto it = j_.find(key);
    if (it == j_.end() || it->is_null()) {
      if (required) fail(key, "is missing");
      return nullptr;
    }
    return &*it;
  }
  double number(const char* key, double fallback = 0.0, bool required = true) {
    const json* f = field(key, required);
    if (!f) return fallback;
    if (!f->is_number() || !std::isfinite(f->get<double>())) {
      fail(key, "must be a finite number");
      return fallback;
    }
    return f->get<double>();
  }
  std::int64_t integer(const char* key, bool required = true) {
    const json* f = field(key, required);
    if (!f) return 0;
    if (!f->is_number_integer()) {
      fail(key, "must be an integer");
      return 0;
    }
    return f->get<std::int64_t>();
  }
  std::string text(const char* key, bool required = true) {
    const json* f = field(key, required);
    if (!f) return {};
    if (!f->is_string()) {
      fail(key, "must be a string");
      return {};
    }
    return f->get<std::string>();
  }
  bool boolean(const char* key) {
    const json* f = field(key);
    if (!f) return false;
    if (!f->is_boolean()) {
      fail(key, "must be true or false");
      return false;
    }
    return f->get<bool>();
  }
  std::optional<Eigen::VectorXd> vector(const char* key, int n, bool required) {
    const json* f = field(key, required);
    if (!f) return std::nullopt;
    if (!f->is_array() || static_cast<int>(f->size()) != n) {
      fail(key, "must be an array of " + std::to_string(n) + " numbers");
      return std::nullopt;
    }
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i) {
      const json& e = (*f)[static_cast<std::size_t>(i)];
      if (!e.is_number() || !std::isfinite(e.get<double>())) {
        fail(key, "must be an array of " + std::to_string(n) + " finite numbers");
        return std::nullopt;
      }
      v(i) = e.get<double>();
    }
    return v;
  }
  void fail(const std::string& key, const std::string& what) {
    if (error_.empty()) error_ = where_ + ": field '" + key + "' " + what;
  }

 private:
  const json& j_;
  std::string where_;
  std::string error_;
};

}  // namespace

const char* attitude_source_name(AttitudeSource s) {
  switch (s) {
    case AttitudeSource::kNone:
      return "none";
    case AttitudeSource::kImu:
      return "imu";
    case AttitudeSource::kImuImage:
      return "imu+image";
    case AttitudeSource::kImage:
      return "image";
  }
  return "unknown";
}

json track_to_json(const TrackReport& r) {
  json j;
  j["v"] = kTracksFormatVersion;
  j["frame"] = r.frame_index;
  j["utc_ns"] = r.utc_ns;
  j["utc"] = core::format_utc(r.utc_ns);
  j["id"] = r.id;
  j["status"] = std::string(status_name(r.status));
  j["valid"] = r.valid;
  j["bearing_ned"] = vec3(r.bearing_ned);
  j["azimuth_deg"] = core::rad2deg(r.azimuth_rad);
  j["elevation_deg"] = core::rad2deg(r.elevation_rad);
  j["rate_ned_dps"] = vec3(r.rate_ned * core::rad2deg(1.0));
  j["azimuth_rate_dps"] =
      r.azimuth_rate_rps ? json(core::rad2deg(*r.azimuth_rate_rps)) : json(nullptr);
  j["elevation_rate_dps"] = core::rad2deg(r.elevation_rate_rps);
  j["sigma_deg"] = core::rad2deg(r.sigma_rad);
  j["attitude_source"] = attitude_source_name(r.attitude_source);
  j["camera"] = r.camera_id;
  j["pixel"] = r.pixel ? json::array({r.pixel->x(), r.pixel->y()}) : json(nullptr);
  j["pixel_source"] = r.pixel ? (r.pixel_measured ? "measured" : "predicted") : "none";
  j["score"] = r.score;
  j["size_px"] = r.size_px;
  const auto opt = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
  j["range_m"] = r.range ? json(r.range->range_m) : json(nullptr);
  j["range_sigma_m"] = r.range ? json(r.range->range_sigma_m) : json(nullptr);
  j["range_source"] = r.range ? json("size") : json(nullptr);
  j["ttc_s"] = r.range ? opt(r.range->ttc_s) : json(nullptr);
  j["ttc_sigma_s"] = r.range ? opt(r.range->ttc_sigma_s) : json(nullptr);
  j["contrast"] = r.contrast;
  j["polarity"] = std::string(polarity_text(r.polarity));
  json dets = json::array();
  for (int k = 0; k < 2; ++k) {
    if (r.detectors & (1u << k)) dets.push_back(detector_names[k]);
  }
  j["detectors"] = dets;
  j["age_frames"] = r.age_frames;
  j["age_s"] = r.age_s;
  j["hits"] = r.hits;
  j["masked"] = r.masked;
  j["misses"] = r.consecutive_misses;
  if (r.rejection.reason == RejectReason::kNone) {
    j["rejection"] = nullptr;
  } else {
    j["rejection"] = {{"reason", std::string(reject_name(r.rejection.reason))},
                      {"frame", r.rejection.frame_index},
                      {"detail", r.rejection.detail}};
  }
  return j;
}

std::string track_to_json_line(const TrackReport& r) { return track_to_json(r).dump(); }

core::Result<TrackReport> track_from_json(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) return core::Error{where + ": a track record must be a JSON object"};
  Reader rd(j, where);
  TrackReport r;
  const std::int64_t version = rd.integer("v");
  if (!rd.failed() && version != kTracksFormatVersion) {
    rd.fail("v", "is " + std::to_string(version) + ", this reader knows version " +
                     std::to_string(kTracksFormatVersion));
  }
  r.frame_index = rd.integer("frame");
  r.utc_ns = rd.integer("utc_ns");
  r.id = rd.integer("id");
  const std::string status = rd.text("status");
  bool status_ok = false;
  for (TrackStatus s : {TrackStatus::kTentative, TrackStatus::kConfirmed, TrackStatus::kCoasting,
                        TrackStatus::kDeleted}) {
    if (status_name(s) == status) {
      r.status = s;
      status_ok = true;
    }
  }
  if (!rd.failed() && !status_ok) {
    rd.fail("status", "is '" + status + "', expected tentative, confirmed, coasting or deleted");
  }
  r.valid = rd.boolean("valid");
  if (auto b = rd.vector("bearing_ned", 3, true)) {
    r.bearing_ned = Eigen::Vector3d((*b)(0), (*b)(1), (*b)(2));
    const double n = r.bearing_ned.norm();
    if (std::abs(n - 1.0) > 1e-6) rd.fail("bearing_ned", "must be a unit vector");
    r.bearing_ned /= n;
  }
  if (auto v = rd.vector("rate_ned_dps", 3, false)) {
    r.rate_ned = Eigen::Vector3d((*v)(0), (*v)(1), (*v)(2)) * core::deg2rad(1.0);
  }
  r.azimuth_rad = core::deg2rad(rd.number("azimuth_deg", 0.0, false));
  r.elevation_rad = core::deg2rad(rd.number("elevation_deg", 0.0, false));
  if (rd.field("azimuth_rate_dps", false)) {
    r.azimuth_rate_rps = core::deg2rad(rd.number("azimuth_rate_dps"));
  }
  r.elevation_rate_rps = core::deg2rad(rd.number("elevation_rate_dps", 0.0, false));
  r.sigma_rad = core::deg2rad(rd.number("sigma_deg", 0.0, false));
  if (rd.field("attitude_source", false)) {
    const std::string src = rd.text("attitude_source");
    bool src_ok = false;
    for (AttitudeSource a : {AttitudeSource::kNone, AttitudeSource::kImu, AttitudeSource::kImuImage,
                             AttitudeSource::kImage}) {
      if (src == attitude_source_name(a)) {
        r.attitude_source = a;
        src_ok = true;
      }
    }
    if (!rd.failed() && !src_ok) {
      rd.fail("attitude_source", "is '" + src + "', expected none, imu, imu+image or image");
    }
  }
  r.camera_id = rd.text("camera", false);
  if (auto p = rd.vector("pixel", 2, false)) r.pixel = Eigen::Vector2d((*p)(0), (*p)(1));
  r.pixel_measured = rd.text("pixel_source", false) == "measured";
  r.score = rd.number("score", 0.0, false);
  r.size_px = rd.number("size_px", 0.0, false);
  if (rd.field("range_m", false)) {
    RangeEstimate e;
    e.range_m = rd.number("range_m");
    e.range_sigma_m = rd.number("range_sigma_m");
    if (rd.field("ttc_s", false)) {
      e.ttc_s = rd.number("ttc_s");
      e.ttc_sigma_s = rd.number("ttc_sigma_s");
    }
    r.range = e;
  }
  r.contrast = rd.number("contrast", 0.0, false);
  r.polarity =
      rd.text("polarity", false) == "bright" ? core::Polarity::kBright : core::Polarity::kDark;
  if (const json* d = rd.field("detectors", false); d && d->is_array()) {
    for (const json& e : *d) {
      for (int k = 0; k < 2; ++k) {
        if (e.is_string() && e.get<std::string>() == detector_names[k]) {
          r.detectors |= static_cast<std::uint8_t>(1u << k);
        }
      }
    }
  }
  r.age_frames = static_cast<int>(rd.integer("age_frames", false));
  r.age_s = rd.number("age_s", 0.0, false);
  r.hits = static_cast<int>(rd.integer("hits", false));
  r.masked = static_cast<int>(rd.integer("masked", false));
  r.consecutive_misses = static_cast<int>(rd.integer("misses", false));
  if (const json* rej = rd.field("rejection", false)) {
    if (!rej->is_object()) {
      rd.fail("rejection", "must be null or an object");
    } else {
      Reader rr(*rej, where);
      const std::string reason = rr.text("reason");
      const auto rs = reject_from_name(reason);
      if (!rr.failed() && (!rs || *rs == RejectReason::kNone)) {
        rr.fail("rejection.reason",
                "is '" + reason + "', expected static, ground, flare_mask or flare_motion");
      }
      if (rs) r.rejection.reason = *rs;
      r.rejection.frame_index = rr.integer("frame");
      r.rejection.detail = rr.text("detail", false);
      if (rr.failed()) return core::Error{rr.error()};
    }
  }
  if (rd.failed()) return core::Error{rd.error()};
  return r;
}

core::Result<std::vector<TrackReport>> parse_tracks_jsonl(std::istream& in,
                                                          const std::string& name) {
  std::vector<TrackReport> out;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = name + ":" + std::to_string(number);
    json j = json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded()) return core::Error{where + ": not valid JSON"};
    auto r = track_from_json(j, where);
    if (!r) return r.error();
    out.push_back(std::move(r.value()));
  }
  if (in.bad()) return core::Error{name + ": read error"};
  return out;
}

core::Result<std::vector<TrackReport>> read_tracks_jsonl(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) return core::Error{file.string() + ": cannot open for reading"};
  return parse_tracks_jsonl(in, file.string());
}

}  // namespace aotrack::tracking
