// PX4 ULog -> nav and attitude samples.
//
// vehicle_attitude.q is [w, x, y, z] rotating body (FRD) vectors into NED (PX4's msg/
// VehicleAttitude.msg), i.e. q_NB; aotrack stores q_BN = conj(q). Its sample time is
// timestamp_sample when logged, else timestamp (us since boot). vehicle_gps_position gives lat/lon
// as int32 1e-7 deg and alt_ellipsoid in mm (older logs) or latitude_deg/longitude_deg/
// altitude_ellipsoid_m (newer), vel_n/e/d_m_s valid when vel_ned_valid, fix_type, and
// time_utc_usec, from which the boot-time -> UTC offset is taken (median over the records).
#include <algorithm>
#include <cmath>

#include "capture/log_import.h"
#include "sequence/sequence_csv.h"

namespace aotrack::capture {

using core::Error;
using core::Result;

Result<ImportedMeta> import_ulog(const UlogFile& log) {
  ImportedMeta m;
  m.warnings = log.warnings;
  m.altitude_reference = core::AltitudeReference::kEllipsoid;
  auto gps = UlogTopic::open(log, "vehicle_gps_position");
  if (!gps && log.find("sensor_gps")) gps = UlogTopic::open(log, "sensor_gps");  // raw receiver
  if (!gps) return gps.error();
  auto att = UlogTopic::open(log, "vehicle_attitude");
  if (!att) return att.error();

  // Boot time -> UTC offset from the GPS's UTC time.
  std::vector<double> offsets_us;
  for (std::size_t i = 0; i < gps->size(); ++i) {
    const auto ts = gps->u64(i, "timestamp");
    const auto utc = gps->u64(i, "time_utc_usec");
    if (ts && utc && *utc > 0 && *utc < (std::uint64_t{1} << 62)) {
      offsets_us.push_back(static_cast<double>(*utc) - static_cast<double>(*ts));
    }
  }
  if (offsets_us.empty()) {
    return Error{log.name +
                 ": vehicle_gps_position has no UTC time (time_utc_usec), so the log "
                 "cannot be put on the UTC clock"};
  }
  std::sort(offsets_us.begin(), offsets_us.end());
  const double offset_us = offsets_us[offsets_us.size() / 2];
  m.utc_offset_spread_s = (offsets_us.back() - offsets_us.front()) * 1e-6;
  // Boot time [us] -> UTC [ns]; nullopt outside the UtcNs range (a corrupt timestamp).
  auto to_utc = [offset_us](std::uint64_t boot_us) -> std::optional<core::UtcNs> {
    const double us = static_cast<double>(boot_us) + offset_us;
    if (!(std::abs(us) < 9.0e15)) return std::nullopt;
    return static_cast<core::UtcNs>(std::llround(us)) * 1000;
  };

  const bool new_gps = gps->has_field("latitude_deg");
  m.gps_records = static_cast<std::int64_t>(gps->size());
  for (std::size_t i = 0; i < gps->size(); ++i) {
    ++m.rows;
    const auto ts = gps->u64(i, "timestamp");
    const auto fix = gps->number(i, "fix_type");
    std::optional<double> lat, lon, alt;
    if (new_gps) {
      lat = gps->number(i, "latitude_deg");
      lon = gps->number(i, "longitude_deg");
      alt = gps->number(i, "altitude_ellipsoid_m");
    } else {
      lat = gps->number(i, "lat");
      lon = gps->number(i, "lon");
      alt = gps->number(i, "alt_ellipsoid");
      if (lat) *lat *= 1e-7;
      if (lon) *lon *= 1e-7;
      if (alt) *alt *= 1e-3;
    }
    if (!ts || !fix || !lat || !lon || !alt) {
      ++m.rows_rejected;
      continue;
    }
    if (!std::isfinite(*fix) || *fix < 0 || *fix > 255) {  // fix_type is a uint8 in PX4's logs
      ++m.rows_rejected;
      continue;
    }
    const int fx = static_cast<int>(*fix);
    m.best_fix = std::max(m.best_fix, fx);
    if (fx < core::kFix2D) {
      ++m.gps_without_fix;
      continue;
    }
    if (!std::isfinite(*lat) || !std::isfinite(*lon) || !std::isfinite(*alt) ||
        std::abs(*lat) > 90 || std::abs(*lon) > 180) {
      ++m.rows_rejected;
      continue;
    }
    const auto utc = to_utc(*ts);
    if (!utc) {
      ++m.rows_rejected;
      continue;
    }
    core::NavSample s;
    s.utc_ns = *utc;
    s.position = core::Geodetic::from_deg(*lat, *lon, *alt);
    s.fix = fx;
    const auto valid = gps->number(i, "vel_ned_valid");
    const auto vn = gps->number(i, "vel_n_m_s"), ve = gps->number(i, "vel_e_m_s"),
               vd = gps->number(i, "vel_d_m_s");
    if (valid && *valid != 0 && vn && ve && vd && std::isfinite(*vn) && std::isfinite(*ve) &&
        std::isfinite(*vd)) {
      s.vel_ned_mps = Eigen::Vector3d(*vn, *ve, *vd);
    }
    if ((!m.nav.empty() && s.utc_ns <= m.nav.back().utc_ns) ||
        !sequence::nav_sample_problem(s).empty()) {
      ++m.rows_rejected;
      continue;
    }
    m.nav.push_back(s);
  }

  const bool has_sample_time = att->has_field("timestamp_sample");
  for (std::size_t i = 0; i < att->size(); ++i) {
    ++m.rows;
    const auto ts = has_sample_time ? att->u64(i, "timestamp_sample") : att->u64(i, "timestamp");
    const auto w = att->number(i, "q", 0), x = att->number(i, "q", 1), y = att->number(i, "q", 2),
               z = att->number(i, "q", 3);
    if (!ts || !w || !x || !y || !z) {
      ++m.rows_rejected;
      continue;
    }
    Eigen::Quaterniond q_NB(*w, *x, *y, *z);
    const double n = q_NB.norm();
    if (!std::isfinite(n) || n < 0.5 || n > 1.5) {
      ++m.rows_rejected;
      continue;
    }
    const auto utc = to_utc(*ts);
    if (!utc) {
      ++m.rows_rejected;
      continue;
    }
    core::AttitudeSample s;
    s.utc_ns = *utc;
    s.q_BN = q_NB.normalized().conjugate();
    if (!m.attitude.empty() && s.utc_ns <= m.attitude.back().utc_ns) {
      ++m.rows_rejected;
      continue;
    }
    m.attitude.push_back(s);
  }
  if (m.rows_rejected > 0) {
    m.warnings.push_back({core::Severity::kWarning, log.name, 0,
                          std::to_string(m.rows_rejected) +
                              " GPS/attitude records incomplete, non-finite or out of order, "
                              "skipped"});
  }
  if (m.nav.empty() && m.attitude.empty()) return Error{log.name + ": no usable samples"};
  set_suggested_max_gaps(m);
  m.source = "PX4 ULog";
  if (auto sys = log.info_string("sys_name")) m.source += " (" + *sys + ")";
  return m;
}

Result<ImportedMeta> import_ulog(const std::filesystem::path& file) {
  auto log = read_ulog(file);
  if (!log) return log.error();
  return import_ulog(*log);
}

}  // namespace aotrack::capture
