#pragma once
// NMEA 0183 position input (GGA and RMC sentences from any GNSS talker: GP, GN, GL, GA, GB, BD),
// as received over UDP or a serial line. Parsing is strict: the checksum is required and every
// field is range-checked, because the input is untrusted (network).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "core/meta_samples.h"
#include "core/result.h"
#include "core/time.h"

namespace aotrack::capture {

enum class NmeaType { kGga, kRmc };

struct NmeaFix {
  NmeaType type = NmeaType::kGga;
  std::int64_t time_of_day_ns = 0;  // UTC time of day of the fix
  // RMC only: the UTC date as days since 1970-01-01.
  std::optional<std::int64_t> date_days;
  bool position_valid = false;  // GGA quality > 0, RMC status 'A'
  double lat_rad = 0.0;
  double lon_rad = 0.0;
  // GGA only: altitude above mean sea level and the geoid's height above the WGS84 ellipsoid.
  std::optional<double> alt_msl_m;
  std::optional<double> geoid_separation_m;
  std::optional<int> gga_quality;  // 0 invalid, 1 GPS, 2 DGPS, 4 RTK fixed, 5 RTK float, ...
  std::optional<int> satellites;
  // RMC only: speed over ground and true course.
  std::optional<double> ground_speed_mps;
  std::optional<double> course_rad;
};

// Parses one sentence ("$GNGGA,...*hh", optional trailing CR/LF). Other sentence types give an
// error naming the type, so the caller can count and ignore them.
core::Result<NmeaFix> parse_nmea(std::string_view sentence);

// The UTC instant with the given time of day nearest to `reference` (e.g. the receive time):
// GGA carries no date, and a fix received just after midnight belongs to the previous day.
core::UtcNs resolve_time_of_day(std::int64_t time_of_day_ns, core::UtcNs reference);

// Turns a GGA fix into a nav sample at `utc`, with the altitude above the ellipsoid
// (MSL + geoid separation) when the sentence gives the separation, else MSL (the caller's declared
// altitude reference must then be MSL). Velocity is left unset: NMEA has no vertical speed.
// nullopt when the fix is not valid.
std::optional<core::NavSample> nav_sample_from_gga(const NmeaFix& gga, core::UtcNs utc);

}  // namespace aotrack::capture
