// Garmin G1000 CSV logs -> nav and attitude samples.
//
// Facts of the format (checked on the real log in ../shared/data/flight_logs): two '#' rows,
// then the header; columns padded with spaces; local date and time plus UTCOfst ("+00:00");
// Latitude/Longitude in degrees, empty until the GPS has a position; AltGPS in feet above the
// WGS84 ellipsoid ("ft wgs"), AltMSL in feet MSL; HDG is magnetic and so is TRK (TRK minus the
// track computed from the positions is -2.8 deg median in that log, with MagVar +2.9: east
// positive, true = magnetic + MagVar); GndSpd in knots, VSpd in ft/min; GPSfix NoSoln, 2D,
// 3D, 3DDiff. The last row may be cut short.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>

#include "capture/log_import.h"
#include "core/angles.h"
#include "core/csv.h"
#include "sequence/sequence_csv.h"

namespace aotrack::capture {

using core::Error;
using core::Result;

namespace {

constexpr double kFtToM = 0.3048;
constexpr double kKtToMps = 1852.0 / 3600.0;
constexpr double kFpmToMps = 0.3048 / 60.0;
constexpr std::int64_t kMaxRowWarnings = 20;

std::optional<int> fix_from_text(const std::string& s) {
  if (s == "NoSoln" || s == "None" || s == "NONE") return core::kFixNone;
  if (s == "2D") return core::kFix2D;
  if (s == "3D") return core::kFix3D;
  if (s == "3DDiff" || s == "3D Diff" || s == "3DDIFF") return core::kFixDgps;
  return std::nullopt;
}

}  // namespace

Result<ImportedMeta> parse_g1000_csv(std::string text, std::string name) {
  ImportedMeta m;
  auto reader = core::CsvReader::from_string(std::move(text), name);
  // Comment rows start with '#', which the reader skips; the first other row is the header.
  auto header_row = reader.next();
  if (!header_row) return Error{name + ": no header row (expected the G1000 column names)"};
  const core::CsvHeader header(*header_row);
  auto col = [&](const char* c) { return header.find(c); };
  const auto c_date = col("Lcl Date"), c_time = col("Lcl Time"), c_ofs = col("UTCOfst");
  const auto c_lat = col("Latitude"), c_lon = col("Longitude");
  const auto c_altgps = col("AltGPS"), c_altmsl = col("AltMSL");
  const auto c_pitch = col("Pitch"), c_roll = col("Roll"), c_hdg = col("HDG");
  const auto c_magvar = col("MagVar"), c_gs = col("GndSpd"), c_trk = col("TRK");
  const auto c_vs = col("VSpd"), c_fix = col("GPSfix");
  std::string missing;
  for (auto [c, n] :
       {std::pair{c_date, "Lcl Date"}, std::pair{c_time, "Lcl Time"}, std::pair{c_ofs, "UTCOfst"},
        std::pair{c_lat, "Latitude"}, std::pair{c_lon, "Longitude"}}) {
    if (!c) missing += std::string(missing.empty() ? "'" : ", '") + n + "'";
  }
  if (!c_altgps && !c_altmsl)
    missing += std::string(missing.empty() ? "" : ", ") + "'AltGPS' or 'AltMSL'";
  if (!missing.empty()) {
    return Error{core::located(name, header.line(), "missing G1000 columns " + missing)};
  }
  m.altitude_reference =
      c_altgps ? core::AltitudeReference::kEllipsoid : core::AltitudeReference::kMsl;
  const bool have_attitude = c_pitch && c_roll && c_hdg && c_magvar;
  if (!have_attitude) {
    m.warnings.push_back({core::Severity::kWarning, name, header.line(),
                          "no attitude columns (Pitch, Roll, HDG, MagVar): nav only"});
  }
  const bool have_vel = c_gs && c_trk && c_vs && c_magvar;

  auto field = [](const core::CsvRow& r, std::optional<std::size_t> c) -> std::string {
    if (!c || *c >= r.fields.size()) return {};
    return r.fields[*c];
  };
  auto reject = [&](int line, const std::string& msg) {
    ++m.rows_rejected;
    if (m.rows_rejected <= kMaxRowWarnings) {
      m.warnings.push_back({core::Severity::kWarning, name, line, msg + ", row skipped"});
    }
  };
  std::int64_t unknown_fix = 0;
  std::optional<core::UtcNs> prev_t;
  while (auto row = reader.next()) {
    const bool last = reader.at_end();
    if (row->fields.size() < header.size()) {
      if (last) {
        m.warnings.push_back({core::Severity::kWarning, name, row->line,
                              "last row cut short (" + std::to_string(row->fields.size()) + " of " +
                                  std::to_string(header.size()) + " fields), skipped"});
        break;
      }
      reject(row->line, "row has " + std::to_string(row->fields.size()) + " fields, header has " +
                            std::to_string(header.size()));
      continue;
    }
    ++m.rows;
    const std::string iso = field(*row, c_date) + "T" + field(*row, c_time) + field(*row, c_ofs);
    auto t = core::parse_utc(iso);
    if (!t) {
      reject(row->line, "columns 'Lcl Date', 'Lcl Time', 'UTCOfst': bad time '" +
                            iso.substr(0, 40) + "' (" + t.error().message + ")");
      continue;
    }
    if (prev_t && *t <= *prev_t) {
      reject(row->line, "time " + core::format_utc(*t) + " not after the previous row's");
      continue;
    }
    prev_t = *t;

    // Nav.
    const std::string lat_s = field(*row, c_lat), lon_s = field(*row, c_lon);
    const std::string alt_s = field(*row, c_altgps ? c_altgps : c_altmsl);
    if (lat_s.empty() || lon_s.empty() || alt_s.empty()) {
      ++m.rows_without_position;
    } else {
      auto lat = core::parse_csv_double(lat_s, "Latitude");
      auto lon = core::parse_csv_double(lon_s, "Longitude");
      auto alt = core::parse_csv_double(alt_s, c_altgps ? "AltGPS" : "AltMSL");
      if (!lat || !lon || !alt) {
        reject(row->line, (!lat ? lat.error() : !lon ? lon.error() : alt.error()).message);
        continue;
      }
      if (std::abs(*lat) > 90.0 || std::abs(*lon) > 180.0) {
        reject(row->line, "Latitude/Longitude out of range");
        continue;
      }
      core::NavSample s;
      s.utc_ns = *t;
      s.position = core::Geodetic::from_deg(*lat, *lon, *alt * kFtToM);
      if (c_fix) {
        const std::string f = field(*row, c_fix);
        if (auto fx = fix_from_text(f)) {
          s.fix = *fx;
          m.best_fix = std::max(m.best_fix, *fx);
        } else if (!f.empty()) {
          ++unknown_fix;
        }
      }
      if (have_vel) {
        const std::string gs_s = field(*row, c_gs), trk_s = field(*row, c_trk);
        const std::string vs_s = field(*row, c_vs), mv_s = field(*row, c_magvar);
        if (!gs_s.empty() && !trk_s.empty() && !vs_s.empty() && !mv_s.empty()) {
          auto gs = core::parse_csv_double(gs_s, "GndSpd");
          auto trk = core::parse_csv_double(trk_s, "TRK");
          auto vs = core::parse_csv_double(vs_s, "VSpd");
          auto mv = core::parse_csv_double(mv_s, "MagVar");
          if (gs && trk && vs && mv) {
            const double trk_true = core::deg2rad(*trk + *mv);
            s.vel_ned_mps = Eigen::Vector3d(*gs * kKtToMps * std::cos(trk_true),
                                            *gs * kKtToMps * std::sin(trk_true), -*vs * kFpmToMps);
          }
        }
      }
      if (const std::string bad = sequence::nav_sample_problem(s); !bad.empty()) {
        reject(row->line, "position " + bad);
        continue;
      }
      m.nav.push_back(s);
    }

    // Attitude.
    if (have_attitude) {
      const std::string p_s = field(*row, c_pitch), r_s = field(*row, c_roll);
      const std::string h_s = field(*row, c_hdg), mv_s = field(*row, c_magvar);
      if (p_s.empty() || r_s.empty() || h_s.empty() || mv_s.empty()) {
        ++m.rows_without_attitude;
      } else {
        auto pitch = core::parse_csv_double(p_s, "Pitch");
        auto roll = core::parse_csv_double(r_s, "Roll");
        auto hdg = core::parse_csv_double(h_s, "HDG");
        auto mv = core::parse_csv_double(mv_s, "MagVar");
        if (!pitch || !roll || !hdg || !mv) {
          reject(row->line, (!pitch  ? pitch.error()
                             : !roll ? roll.error()
                             : !hdg  ? hdg.error()
                                     : mv.error())
                                .message);
          continue;
        }
        if (std::abs(*pitch) > 90.0 || std::abs(*roll) > 180.0) {
          reject(row->line, "Pitch/Roll out of range");
          continue;
        }
        const double yaw_deg = core::wrap_180(*hdg + *mv);
        const auto a =
            core::AttitudeSample::from_euler(*t, core::EulerZYX::from_deg(*roll, *pitch, yaw_deg));
        if (const std::string bad = sequence::attitude_sample_problem(a); !bad.empty()) {
          reject(row->line, bad);
          continue;
        }
        m.attitude.push_back(a);
      }
    }
  }
  if (m.rows_rejected > kMaxRowWarnings) {
    m.warnings.push_back({core::Severity::kWarning, name, 0,
                          std::to_string(m.rows_rejected) + " rows skipped in all (first " +
                              std::to_string(kMaxRowWarnings) + " listed)"});
  }
  if (unknown_fix > 0) {
    m.warnings.push_back({core::Severity::kWarning, name, 0,
                          std::to_string(unknown_fix) + " rows with an unknown GPSfix value"});
  }
  if (m.nav.empty() && m.attitude.empty()) {
    return Error{name + ": no usable rows (no position and no attitude in any row)"};
  }
  set_suggested_max_gaps(m);
  m.source = "Garmin G1000 CSV log";
  return m;
}

Result<ImportedMeta> import_g1000_csv(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return Error{file.string() + ": cannot open for reading"};
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return parse_g1000_csv(std::move(text), file.string());
}

}  // namespace aotrack::capture
