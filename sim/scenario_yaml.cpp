#include "sim/scenario_yaml.h"

#include <optional>
#include <set>

#include "config/camera_yaml.h"
#include "config/yaml_reader.h"
#include "core/angles.h"

namespace aotrack::sim {
namespace {

using config::YamlMap;
using core::Error;
using core::Result;

// Reads optional fields into a struct, keeping the first error.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}
  bool failed() const { return err_.has_value(); }
  const Error& error() const { return *err_; }
  const std::string& file() const { return file_; }
  void fail(Error e) {
    if (!err_) err_ = std::move(e);
  }
  bool check(const core::Status& s) {
    if (!s) fail(s.error());
    return !failed();
  }

  void num(const YamlMap& m, const char* k, double lo, double hi, double& out) {
    if (failed()) return;
    auto r = m.opt_number(k, lo, hi);
    if (!r) return fail(r.error());
    if (*r) out = **r;
  }
  void deg(const YamlMap& m, const char* k, double lo, double hi, double& out_rad) {
    double d = core::rad2deg(out_rad);
    num(m, k, lo, hi, d);
    out_rad = core::deg2rad(d);
  }
  template <typename I>
  void integer(const YamlMap& m, const char* k, std::int64_t lo, std::int64_t hi, I& out) {
    if (failed()) return;
    auto r = m.opt_integer(k, lo, hi);
    if (!r) return fail(r.error());
    if (*r) out = static_cast<I>(**r);
  }
  void text(const YamlMap& m, const char* k, std::string& out) {
    if (failed()) return;
    auto r = m.opt_text(k);
    if (!r) return fail(r.error());
    if (*r) out = **r;
  }
  void boolean(const YamlMap& m, const char* k, bool& out) {
    if (failed() || !m.has(k)) return;
    auto r = m.boolean(k);
    if (!r) return fail(r.error());
    out = *r;
  }
  std::optional<std::string> choice(const YamlMap& m, const char* k,
                                    const std::vector<std::string>& allowed) {
    if (failed()) return std::nullopt;
    auto r = m.opt_choice(k, allowed);
    if (!r) {
      fail(r.error());
      return std::nullopt;
    }
    return *r;
  }
  // A child mapping, or nullopt when absent (an error when present but not a mapping).
  std::optional<YamlMap> child(const YamlMap& m, const char* k) {
    if (failed() || !m.has(k)) return std::nullopt;
    YamlMap c(m.get(k), file_, m.path(k));
    if (!check(c.require_map())) return std::nullopt;
    return c;
  }
  // A child sequence's elements as mappings.
  std::vector<YamlMap> list(const YamlMap& m, const char* k) {
    std::vector<YamlMap> out;
    if (failed() || !m.has(k)) return out;
    const YAML::Node n = m.get(k);
    if (!n.IsSequence()) {
      fail(config::yaml_error(file_, n, m.path(k), "expected a list"));
      return out;
    }
    for (std::size_t i = 0; i < n.size(); ++i) {
      YamlMap e(n[i], file_, m.path(k) + "[" + std::to_string(i) + "]");
      if (!check(e.require_map())) return {};
      out.push_back(e);
    }
    return out;
  }
  void finish(const YamlMap& m) {
    if (!failed()) check(m.finish());
  }

 private:
  std::string file_;
  std::optional<Error> err_;
};

void read_manoeuvre(Reader& r, const YamlMap& m, Manoeuvre& mv) {
  m.allow({"type", "at_s", "delta_deg", "rate_deg_s", "duration_s", "vs_mps"});
  if (r.failed()) return;
  auto type = m.choice("type", {"heading_change", "turn", "climb"});
  if (!type) return r.fail(type.error());
  r.num(m, "at_s", 0.0, 1e6, mv.at_s);
  if (*type == "heading_change") {
    mv.kind = Manoeuvre::Kind::kHeadingChange;
    if (!m.has("delta_deg"))
      return r.fail(m.error("delta_deg", "missing, expected a number in [-180, 180]"));
    r.deg(m, "delta_deg", -180.0, 180.0, mv.delta_rad);
  } else if (*type == "turn") {
    mv.kind = Manoeuvre::Kind::kTurn;
    r.deg(m, "rate_deg_s", -10.0, 10.0, mv.rate_rps);
    r.num(m, "duration_s", 0.0, 1e5, mv.duration_s);
  } else {
    mv.kind = Manoeuvre::Kind::kClimb;
    r.num(m, "vs_mps", -30.0, 30.0, mv.vs_mps);
    r.num(m, "duration_s", 0.0, 1e5, mv.duration_s);
  }
  r.finish(m);
}

void read_ownship(Reader& r, const YamlMap& m, Ownship& o, const std::filesystem::path& base) {
  r.num(m, "speed_mps", 10.0, 400.0, o.speed_mps);
  r.deg(m, "heading_deg", -360.0, 360.0, o.heading_rad);
  r.deg(m, "max_bank_deg", 0.0, 60.0, o.max_bank_rad);
  r.deg(m, "roll_rate_deg_s", 0.1, 90.0, o.roll_rate_rps);
  r.num(m, "heading_gain", 0.01, 5.0, o.heading_gain);
  r.deg(m, "trim_pitch_deg", -10.0, 15.0, o.trim_pitch_rad);
  r.deg(m, "turbulence_deg", 0.0, 5.0, o.turbulence_rad);
  for (const YamlMap& e : r.list(m, "manoeuvres")) {
    Manoeuvre mv;
    read_manoeuvre(r, e, mv);
    o.manoeuvres.push_back(mv);
  }
  if (auto lg = r.child(m, "log")) {
    LogTrajectory l;
    std::string seq;
    lg->allow({"sequence", "start_offset_s"});
    if (!lg->has("sequence")) {
      r.fail(lg->error("sequence", "missing, expected the directory of an imported sequence"));
    }
    r.text(*lg, "sequence", seq);
    r.num(*lg, "start_offset_s", 0.0, 1e6, l.start_offset_s);
    l.sequence = seq;
    if (l.sequence.is_relative()) l.sequence = base / l.sequence;
    r.finish(*lg);
    o.log = l;
  }
  r.finish(m);
}

void read_intruder(Reader& r, const YamlMap& m, Intruder& in) {
  r.text(m, "id", in.id);
  if (!r.failed() && !core::valid_camera_id(in.id)) {
    r.fail(m.error("id", "expected [A-Za-z0-9_-]+, got '" + in.id + "'"));
  }
  if (auto g = r.choice(m, "geometry", {"head_on", "crossing", "overtaking", "bearing"})) {
    if (*g == "head_on") in.geometry = Intruder::Geometry::kHeadOn;
    if (*g == "crossing") in.geometry = Intruder::Geometry::kCrossing;
    if (*g == "overtaking") in.geometry = Intruder::Geometry::kOvertaking;
    if (*g == "bearing") in.geometry = Intruder::Geometry::kBearing;
  }
  if (!r.failed() && in.geometry == Intruder::Geometry::kCrossing && !m.has("bearing_deg")) {
    r.fail(m.error("bearing_deg", "missing: a crossing intruder needs its relative bearing"));
  }
  r.deg(m, "bearing_deg", -180.0, 180.0, in.bearing_rad);
  r.deg(m, "elevation_deg", -60.0, 60.0, in.elevation_rad);
  r.num(m, "t_cpa_s", -1e5, 1e5, in.t_cpa_s);
  r.num(m, "miss_distance_m", 0.0, 1e5, in.miss_distance_m);
  r.deg(m, "miss_direction_deg", -360.0, 360.0, in.miss_direction_rad);
  r.num(m, "speed_mps", 1.0, 400.0, in.speed_mps);
  r.num(m, "wingspan_m", 1.0, 80.0, in.wingspan_m);
  if (auto s = r.choice(m, "shape", {"low_wing", "high_wing", "glider"})) {
    in.shape = *s == "glider"      ? Intruder::Shape::kGlider
               : *s == "high_wing" ? Intruder::Shape::kHighWing
                                   : Intruder::Shape::kLowWing;
  }
  if (auto a = r.choice(m, "appearance", {"dark", "bright"})) {
    in.appearance = *a == "bright" ? Intruder::Appearance::kBright : Intruder::Appearance::kDark;
  }
  r.finish(m);
}

void read_ghost(Reader& r, const YamlMap& m, GhostSpec& g) {
  r.num(m, "magnification", -3.0, 3.0, g.magnification);
  r.num(m, "radius_frac", 0.0005, 0.3, g.radius_frac);
  r.integer(m, "blades", 0, 16, g.blades);
  if (!r.failed() && (g.blades == 1 || g.blades == 2)) {
    r.fail(m.error("blades", "expected 0 (disk) or 3..16, got " + std::to_string(g.blades)));
  }
  r.deg(m, "rotation_deg", -360.0, 360.0, g.rotation_rad);
  r.num(m, "intensity", 0.0, 10.0, g.intensity);
  r.num(m, "rim", 0.0, 1.0, g.rim);
  r.finish(m);
}

void read_environment(Reader& r, const YamlMap& m, Environment& e,
                      const std::filesystem::path& base) {
  std::string dtm;
  r.text(m, "dtm", dtm);
  if (!dtm.empty())
    e.dtm = std::filesystem::path(dtm).is_relative() ? base / dtm : std::filesystem::path(dtm);
  r.num(m, "ground_alt_m", -500.0, 9000.0, e.ground_alt_m);
  r.num(m, "visibility_m", 500.0, 500000.0, e.visibility_m);
  r.num(m, "haze_scale_height_m", 100.0, 10000.0, e.haze_scale_height_m);
  r.num(m, "sky_brightness", 0.01, 2.0, e.sky_brightness);
  r.num(m, "zenith_darkness", 0.0, 1.0, e.zenith_darkness);
  r.num(m, "sun_glow", 0.0, 10.0, e.sun_glow);
  r.num(m, "ground_albedo", 0.01, 1.0, e.ground_albedo);
  r.num(m, "texture_contrast", 0.0, 1.5, e.texture_contrast);
  if (auto c = r.child(m, "clouds")) {
    Clouds& cl = e.clouds;
    r.num(*c, "cover", 0.0, 1.0, cl.cover);
    r.num(*c, "base_alt_m", 0.0, 15000.0, cl.base_alt_m);
    r.num(*c, "scale_m", 50.0, 50000.0, cl.scale_m);
    r.num(*c, "brightness", 0.0, 5.0, cl.brightness);
    r.num(*c, "darkness", 0.0, 1.0, cl.darkness);
    r.num(*c, "wind_north_mps", -100.0, 100.0, cl.wind_north_mps);
    r.num(*c, "wind_east_mps", -100.0, 100.0, cl.wind_east_mps);
    r.finish(*c);
  }
  if (auto f = r.child(m, "flare")) {
    FlareModel& fm = e.flare;
    r.num(*f, "strength", 0.0, 10.0, fm.strength);
    r.deg(*f, "outside_fov_deg", 0.0, 60.0, fm.outside_fov_rad);
    r.num(*f, "decentring_px", 0.0, 200.0, fm.decentring_px);
    r.num(*f, "bloom", 0.0, 10.0, fm.bloom);
    r.integer(*f, "starburst_rays", 0, 64, fm.starburst_rays);
    r.num(*f, "starburst_length_frac", 0.0, 1.0, fm.starburst_length_frac);
    for (const YamlMap& g : r.list(*f, "ghosts")) {
      GhostSpec gs;
      read_ghost(r, g, gs);
      fm.ghosts.push_back(gs);
    }
    r.finish(*f);
  }
  r.finish(m);
}

void read_sensor(Reader& r, const YamlMap& m, SensorModel& s) {
  r.num(m, "exposure_s", 0.0, 0.1, s.exposure_s);
  r.num(m, "gain", 0.01, 100.0, s.gain);
  r.num(m, "exposure_drift", 0.0, 0.5, s.exposure_drift);
  r.num(m, "exposure_drift_period_s", 0.1, 1e4, s.exposure_drift_period_s);
  r.num(m, "vignetting", 0.0, 0.9, s.vignetting);
  r.num(m, "full_well_e", 10.0, 1e13, s.full_well_e);
  r.num(m, "read_noise_e", 0.0, 1000.0, s.read_noise_e);
  r.num(m, "gamma", 0.5, 4.0, s.gamma);
  if (!r.failed() && m.has("bits")) {
    auto b = m.integer("bits", 8, 16);
    if (!b) return r.fail(b.error());
    if (*b != 8 && *b != 16)
      return r.fail(m.error("bits", "expected 8 or 16, got " + std::to_string(*b)));
    s.bits = static_cast<int>(*b);
  }
  r.finish(m);
}

void read_errors(Reader& r, const YamlMap& m, SensorErrors& e) {
  if (auto i = r.child(m, "imu")) {
    r.num(*i, "rate_hz", 1.0, 1000.0, e.imu.rate_hz);
    r.deg(*i, "attitude_noise_deg", 0.0, 10.0, e.imu.attitude_noise_rad);
    r.deg(*i, "roll_bias_deg", -20.0, 20.0, e.imu.roll_bias_rad);
    r.deg(*i, "pitch_bias_deg", -20.0, 20.0, e.imu.pitch_bias_rad);
    r.deg(*i, "yaw_bias_deg", -20.0, 20.0, e.imu.yaw_bias_rad);
    r.num(*i, "delay_s", 0.0, 5.0, e.imu.delay_s);
    r.finish(*i);
  }
  if (auto g = r.child(m, "gps")) {
    r.num(*g, "rate_hz", 0.1, 100.0, e.gps.rate_hz);
    r.num(*g, "horizontal_noise_m", 0.0, 1000.0, e.gps.horizontal_noise_m);
    r.num(*g, "vertical_noise_m", 0.0, 1000.0, e.gps.vertical_noise_m);
    r.finish(*g);
  }
  r.finish(m);
}

void read_cameras(Reader& r, const YamlMap& root, std::vector<core::CameraSpec>& cams,
                  const std::filesystem::path& base) {
  if (r.failed() || !root.has("cameras")) {
    cams = nose_pod_cameras();
    return;
  }
  const YAML::Node n = root.get("cameras");
  if (n.IsScalar()) {
    if (n.Scalar() != "nose_pod") {
      r.fail(
          config::yaml_error(r.file(), n, "cameras",
                             "expected nose_pod or a list of cameras, got '" + n.Scalar() + "'"));
    }
    cams = nose_pod_cameras();
    return;
  }
  for (const YamlMap& c : r.list(root, "cameras")) {
    c.allow({"id", "description", "intrinsics", "mount_deg", "file"});
    core::CameraSpec cam;
    if (c.has("file")) {
      std::string f;
      r.text(c, "file", f);
      if (r.failed()) return;
      std::filesystem::path p =
          std::filesystem::path(f).is_relative() ? base / f : std::filesystem::path(f);
      auto loaded = config::load_camera_yaml(p);
      if (!loaded) return r.fail(loaded.error());
      cam = *loaded;
      if (c.has("mount_deg")) {
        auto mt = config::parse_mount_node(c.get("mount_deg"), r.file(), c.path("mount_deg"));
        if (!mt) return r.fail(mt.error());
        cam.mount = *mt;
      }
    } else {
      if (!c.has("intrinsics")) return r.fail(c.error("intrinsics", "missing, expected a mapping"));
      auto k = config::parse_intrinsics_node(c.get("intrinsics"), r.file(), c.path("intrinsics"));
      if (!k) return r.fail(k.error());
      cam.intrinsics = *k;
      if (!c.has("mount_deg"))
        return r.fail(c.error("mount_deg", "missing, expected {roll, pitch, yaw}"));
      auto mt = config::parse_mount_node(c.get("mount_deg"), r.file(), c.path("mount_deg"));
      if (!mt) return r.fail(mt.error());
      cam.mount = *mt;
    }
    r.text(c, "id", cam.id);
    r.text(c, "description", cam.description);
    if (!r.failed() && !core::valid_camera_id(cam.id)) {
      return r.fail(c.error("id", "expected [A-Za-z0-9_-]+, got '" + cam.id + "'"));
    }
    r.finish(c);
    cams.push_back(cam);
  }
  if (!r.failed() && cams.empty()) r.fail(root.error("cameras", "the list is empty"));
}

Result<Scenario> scenario_from_root(const YAML::Node& root, const std::string& name,
                                    const std::filesystem::path& base) {
  Reader r(name);
  YamlMap m(root, name, "");
  if (!r.check(m.require_map())) return r.error();
  m.allow({"name", "description", "seed", "duration_s", "frame_rate_hz", "start_utc", "start",
           "ownship", "intruders", "cameras", "environment", "sensor", "sensor_errors", "output"});
  Scenario s;
  s.source_file = base / "scenario.yaml";
  if (!m.has("name")) return m.error("name", "missing, expected text");
  r.text(m, "name", s.name);
  r.text(m, "description", s.description);
  r.integer(m, "seed", 0, std::int64_t{1} << 53, s.seed);
  r.num(m, "duration_s", 0.1, 36000.0, s.duration_s);
  r.num(m, "frame_rate_hz", 0.1, 200.0, s.frame_rate_hz);
  if (auto o = r.child(m, "ownship")) read_ownship(r, *o, s.ownship, base);
  const bool from_log = s.ownship.log.has_value();
  if (!r.failed()) {
    if (m.has("start_utc")) {
      std::string t;
      r.text(m, "start_utc", t);
      auto utc = core::parse_utc(t);
      if (!utc)
        return config::yaml_error(name, m.get("start_utc"), "start_utc", utc.error().message);
      s.start_utc = *utc;
    } else if (!from_log) {
      return m.error("start_utc", "missing, expected an ISO-8601 UTC time (or ownship.log)");
    }
  }
  if (auto st = r.child(m, "start")) {
    double lat = 0, lon = 0, alt = 0;
    if (!st->has("lat_deg") || !st->has("lon_deg") || !st->has("alt_m")) {
      r.fail(st->error("", "expected lat_deg, lon_deg and alt_m"));
    }
    r.num(*st, "lat_deg", -89.0, 89.0, lat);
    r.num(*st, "lon_deg", -180.0, 180.0, lon);
    r.num(*st, "alt_m", -500.0, 20000.0, alt);
    r.finish(*st);
    s.start = core::Geodetic::from_deg(lat, lon, alt);
  } else if (!r.failed() && !from_log) {
    return m.error("start", "missing, expected {lat_deg, lon_deg, alt_m} (or ownship.log)");
  }
  std::set<std::string> ids;
  for (const YamlMap& e : r.list(m, "intruders")) {
    Intruder in;
    in.id = std::string(1, static_cast<char>('A' + static_cast<int>(s.intruders.size() % 26)));
    read_intruder(r, e, in);
    if (!r.failed() && !ids.insert(in.id).second) {
      r.fail(e.error("id", "duplicate intruder id '" + in.id + "'"));
    }
    s.intruders.push_back(in);
  }
  read_cameras(r, m, s.cameras, base);
  if (!r.failed()) {
    std::set<std::string> cids;
    for (const auto& c : s.cameras) {
      if (!cids.insert(c.id).second) {
        return m.error("cameras", "duplicate camera id '" + c.id + "'");
      }
    }
  }
  if (auto e = r.child(m, "environment")) read_environment(r, *e, s.environment, base);
  if (auto se = r.child(m, "sensor")) read_sensor(r, *se, s.sensor);
  if (auto er = r.child(m, "sensor_errors")) read_errors(r, *er, s.errors);
  if (auto out = r.child(m, "output")) {
    r.boolean(*out, "sky_mask", s.output.sky_mask);
    r.finish(*out);
  }
  r.finish(m);
  if (r.failed()) return r.error();
  return s;
}

}  // namespace

Result<Scenario> parse_scenario_yaml(const std::string& text, const std::string& name,
                                     const std::filesystem::path& base_dir) {
  auto root = config::parse_yaml_text(text, name);
  if (!root) return root.error();
  try {
    return scenario_from_root(*root, name, base_dir);
  } catch (const YAML::Exception& e) {
    return Error{name + ": YAML error: " + e.msg};
  }
}

Result<Scenario> load_scenario_yaml(const std::filesystem::path& file) {
  auto root = config::load_yaml_file(file.string());
  if (!root) return root.error();
  try {
    auto s = scenario_from_root(*root, file.string(), file.parent_path());
    if (s) s->source_file = file;
    return s;
  } catch (const YAML::Exception& e) {
    return Error{file.string() + ": YAML error: " + e.msg};
  }
}

}  // namespace aotrack::sim
