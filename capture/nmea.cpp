#include "capture/nmea.h"

#include <charconv>
#include <cmath>
#include <vector>

#include "core/angles.h"

namespace aotrack::capture {
namespace {

using core::Error;

Error bad(std::string_view what) { return Error{"NMEA: " + std::string(what)}; }

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

std::vector<std::string_view> split(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= s.size(); ++i) {
    if (i == s.size() || s[i] == ',') {
      out.push_back(s.substr(start, i - start));
      start = i + 1;
    }
  }
  return out;
}

bool to_double(std::string_view f, double& v) {
  if (f.empty()) return false;
  const char* end = f.data() + f.size();
  auto [p, ec] = std::from_chars(f.data(), end, v);
  return ec == std::errc() && p == end && std::isfinite(v);
}

bool to_int(std::string_view f, int& v) {
  if (f.empty()) return false;
  const char* end = f.data() + f.size();
  auto [p, ec] = std::from_chars(f.data(), end, v);
  return ec == std::errc() && p == end;
}

bool two_digits(std::string_view f, std::size_t at, int& v) {
  if (at + 2 > f.size() || hex_digit(f[at]) < 0 || hex_digit(f[at]) > 9 ||
      hex_digit(f[at + 1]) < 0 || hex_digit(f[at + 1]) > 9) {
    return false;
  }
  v = (f[at] - '0') * 10 + (f[at + 1] - '0');
  return true;
}

// hhmmss[.sss]
bool parse_time(std::string_view f, std::int64_t& tod_ns) {
  int h = 0, m = 0, s = 0;
  if (f.size() < 6 || !two_digits(f, 0, h) || !two_digits(f, 2, m) || !two_digits(f, 4, s)) {
    return false;
  }
  if (h > 23 || m > 59 || s > 60) return false;
  double frac = 0.0;
  if (f.size() > 6) {
    if (f[6] != '.' || f.size() == 7) return false;
    std::string tmp = "0" + std::string(f.substr(6));
    if (!to_double(tmp, frac) || frac < 0 || frac >= 1) return false;
  }
  tod_ns = (static_cast<std::int64_t>(h) * 3600 + m * 60 + s) * core::kNsPerSecond +
           std::llround(frac * 1e9);
  return true;
}

// (d)ddmm.mmmm + hemisphere -> radians.
bool parse_angle(std::string_view f, std::string_view hemi, int deg_digits, char pos, char neg,
                 double max_deg, double& rad) {
  if (f.size() < static_cast<std::size_t>(deg_digits) + 2 || hemi.size() != 1) return false;
  int deg = 0;
  if (!to_int(f.substr(0, static_cast<std::size_t>(deg_digits)), deg)) return false;
  double minutes = 0;
  if (!to_double(f.substr(static_cast<std::size_t>(deg_digits)), minutes)) return false;
  if (deg < 0 || minutes < 0 || minutes >= 60) return false;
  double d = deg + minutes / 60.0;
  if (d > max_deg) return false;
  if (hemi[0] == neg) {
    d = -d;
  } else if (hemi[0] != pos) {
    return false;
  }
  rad = core::deg2rad(d);
  return true;
}

}  // namespace

core::Result<NmeaFix> parse_nmea(std::string_view s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == '\n')) s.remove_suffix(1);
  if (s.size() < 9 || s.size() > 120) return bad("sentence length outside 9..120");
  if (s[0] != '$') return bad("sentence does not start with '$'");
  const std::size_t star = s.rfind('*');
  if (star == std::string_view::npos || star + 3 != s.size()) return bad("missing *hh checksum");
  const int h1 = hex_digit(s[star + 1]);
  const int h2 = hex_digit(s[star + 2]);
  if (h1 < 0 || h2 < 0) return bad("checksum is not hexadecimal");
  unsigned sum = 0;
  for (std::size_t i = 1; i < star; ++i) sum ^= static_cast<unsigned char>(s[i]);
  if (sum != static_cast<unsigned>(h1 * 16 + h2)) return bad("checksum mismatch");
  const std::vector<std::string_view> f = split(s.substr(1, star - 1));
  if (f[0].size() != 5) return bad("bad address field '" + std::string(f[0]) + "'");
  const std::string_view type = f[0].substr(2);
  NmeaFix fix;
  if (type == "GGA") {
    // time, lat, N/S, lon, E/W, quality, sats, hdop, alt, M, geoid sep, M, [age, station]
    if (f.size() < 15) return bad("GGA: expected 14 fields");
    fix.type = NmeaType::kGga;
    if (!parse_time(f[1], fix.time_of_day_ns)) return bad("GGA: bad time field");
    int q = 0;
    if (!to_int(f[6], q) || q < 0 || q > 9) return bad("GGA: bad fix quality");
    fix.gga_quality = q;
    int sats = 0;
    if (!f[7].empty()) {
      if (!to_int(f[7], sats) || sats < 0 || sats > 99) return bad("GGA: bad satellite count");
      fix.satellites = sats;
    }
    if (q > 0) {
      if (!parse_angle(f[2], f[3], 2, 'N', 'S', 90.0, fix.lat_rad)) return bad("GGA: bad latitude");
      if (!parse_angle(f[4], f[5], 3, 'E', 'W', 180.0, fix.lon_rad)) {
        return bad("GGA: bad longitude");
      }
      double alt = 0;
      if (!to_double(f[9], alt) || alt < -1000 || alt > 100000 || f[10] != "M") {
        return bad("GGA: bad altitude");
      }
      fix.alt_msl_m = alt;
      if (!f[11].empty()) {
        double sep = 0;
        if (!to_double(f[11], sep) || std::abs(sep) > 200 || f[12] != "M") {
          return bad("GGA: bad geoid separation");
        }
        fix.geoid_separation_m = sep;
      }
      fix.position_valid = true;
    }
    return fix;
  }
  if (type == "RMC") {
    // time, status, lat, N/S, lon, E/W, speed kn, course, ddmmyy, magvar, E/W, [mode, [nav]]
    if (f.size() < 12) return bad("RMC: expected at least 11 fields");
    fix.type = NmeaType::kRmc;
    if (!parse_time(f[1], fix.time_of_day_ns)) return bad("RMC: bad time field");
    if (f[2] != "A" && f[2] != "V") return bad("RMC: bad status");
    int dd = 0, mm = 0, yy = 0;
    if (f[9].size() != 6 || !two_digits(f[9], 0, dd) || !two_digits(f[9], 2, mm) ||
        !two_digits(f[9], 4, yy) || dd < 1 || mm < 1 || mm > 12) {
      return bad("RMC: bad date field");
    }
    // Two-digit years: 80..99 -> 19xx, else 20xx (GNSS receivers roll over the same way).
    const int year = yy >= 80 ? 1900 + yy : 2000 + yy;
    const bool leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
    static constexpr int kDays[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
    if (dd > kDays[mm - 1] + (mm == 2 && leap ? 1 : 0)) {
      return bad("RMC: date " + std::string(f[9]) + " has no day " + std::to_string(dd) +
                 " in month " + std::to_string(mm));
    }
    fix.date_days =
        core::days_from_civil(year, static_cast<unsigned>(mm), static_cast<unsigned>(dd));
    if (f[2] == "A") {
      if (!parse_angle(f[3], f[4], 2, 'N', 'S', 90.0, fix.lat_rad)) return bad("RMC: bad latitude");
      if (!parse_angle(f[5], f[6], 3, 'E', 'W', 180.0, fix.lon_rad)) {
        return bad("RMC: bad longitude");
      }
      double kn = 0;
      if (!f[7].empty()) {
        if (!to_double(f[7], kn) || kn < 0 || kn > 2000) return bad("RMC: bad speed");
        fix.ground_speed_mps = kn * 1852.0 / 3600.0;
      }
      double course = 0;
      if (!f[8].empty()) {
        if (!to_double(f[8], course) || course < 0 || course > 360) return bad("RMC: bad course");
        fix.course_rad = core::deg2rad(course);
      }
      fix.position_valid = true;
    }
    return fix;
  }
  return bad("unsupported sentence type '" + std::string(type) + "'");
}

core::UtcNs resolve_time_of_day(std::int64_t tod_ns, core::UtcNs reference) {
  std::int64_t day = reference / core::kNsPerDay;
  if (reference % core::kNsPerDay < 0) --day;
  core::UtcNs best = day * core::kNsPerDay + tod_ns;
  for (std::int64_t d : {day - 1, day + 1}) {
    const core::UtcNs c = d * core::kNsPerDay + tod_ns;
    if (std::llabs(c - reference) < std::llabs(best - reference)) best = c;
  }
  return best;
}

std::optional<core::NavSample> nav_sample_from_gga(const NmeaFix& gga, core::UtcNs utc) {
  if (gga.type != NmeaType::kGga || !gga.position_valid || !gga.alt_msl_m) return std::nullopt;
  core::NavSample n;
  n.utc_ns = utc;
  n.position.lat_rad = gga.lat_rad;
  n.position.lon_rad = gga.lon_rad;
  n.position.alt_m = *gga.alt_msl_m + gga.geoid_separation_m.value_or(0.0);
  const int q = gga.gga_quality.value_or(0);
  n.fix = q == 4   ? core::kFixRtkFixed
          : q == 5 ? core::kFixRtkFloat
          : q == 2 ? core::kFixDgps
                   : core::kFix3D;
  return n;
}

}  // namespace aotrack::capture
