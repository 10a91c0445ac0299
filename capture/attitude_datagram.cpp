#include "capture/attitude_datagram.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "core/angles.h"
#include "core/time.h"

namespace aotrack::capture {
namespace {

core::Error bad(const std::string& what) { return core::Error{"attitude datagram: " + what}; }

bool number_in(const nlohmann::json& j, const char* key, double lo, double hi, double& out) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_number()) return false;
  out = it->get<double>();
  return std::isfinite(out) && out >= lo && out <= hi;
}

}  // namespace

core::Result<core::AttitudeSample> parse_attitude_datagram(std::string_view datagram) {
  if (datagram.size() > 1024) return bad("longer than 1024 bytes");
  // The JSON reader may stop at a NUL: what follows one would pass unread.
  if (datagram.find('\0') != std::string_view::npos) return bad("contains a NUL byte");
  const nlohmann::json j = nlohmann::json::parse(datagram, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return bad("not valid JSON");
  if (!j.is_object()) return bad("not a JSON object");
  for (const auto& [key, value] : j.items()) {
    if (key != "type" && key != "utc_ns" && key != "utc" && key != "roll_deg" &&
        key != "pitch_deg" && key != "yaw_deg" && key != "rates_dps") {
      return bad("unknown key '" + key + "'");
    }
  }
  if (!j.contains("type") || !j["type"].is_string() || j["type"].get<std::string>() != "attitude") {
    return bad("\"type\" must be \"attitude\"");
  }
  core::AttitudeSample s;
  if (j.contains("utc_ns")) {
    if (!j["utc_ns"].is_number_integer()) return bad("\"utc_ns\" must be an integer");
    s.utc_ns = j["utc_ns"].get<std::int64_t>();
  } else if (j.contains("utc") && j["utc"].is_string()) {
    auto t = core::parse_utc(j["utc"].get<std::string>());
    if (!t) return bad("\"utc\": " + t.error().message);
    s.utc_ns = *t;
  } else {
    return bad("missing \"utc_ns\" or \"utc\"");
  }
  // 1980-01-01 to 2200-01-01: any real sample, and latencies against the receive time then fit
  // in 64 bits (found by fuzz/fuzz_meta.cpp: a year-1722 time overflowed that subtraction).
  constexpr std::int64_t kMinUtcNs = 315'532'800LL * 1'000'000'000LL;
  constexpr std::int64_t kMaxUtcNs = 7'258'118'400LL * 1'000'000'000LL;
  if (s.utc_ns < kMinUtcNs || s.utc_ns > kMaxUtcNs) {
    return bad("time outside 1980-01-01 .. 2200-01-01 (\"utc_ns\" or \"utc\")");
  }
  double roll = 0, pitch = 0, yaw = 0;
  if (!number_in(j, "roll_deg", -180, 180, roll))
    return bad("\"roll_deg\" missing or outside -180..180");
  if (!number_in(j, "pitch_deg", -90, 90, pitch))
    return bad("\"pitch_deg\" missing or outside -90..90");
  if (!number_in(j, "yaw_deg", -360, 360, yaw))
    return bad("\"yaw_deg\" missing or outside -360..360");
  s = core::AttitudeSample::from_euler(s.utc_ns, core::EulerZYX::from_deg(roll, pitch, yaw));
  if (j.contains("rates_dps")) {
    const auto& r = j["rates_dps"];
    if (!r.is_array() || r.size() != 3) return bad("\"rates_dps\" must be an array of 3 numbers");
    Eigen::Vector3d w = Eigen::Vector3d::Zero();
    for (int i = 0; i < 3; ++i) {
      const auto& v = r[static_cast<std::size_t>(i)];
      if (!v.is_number() || !std::isfinite(v.get<double>()) || std::abs(v.get<double>()) > 3600) {
        return bad("\"rates_dps\" values must be finite and within +-3600 deg/s");
      }
      w[i] = core::deg2rad(v.get<double>());
    }
    s.body_rates_rps = w;
  }
  return s;
}

}  // namespace aotrack::capture
