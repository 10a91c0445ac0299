#pragma once
// UTC time: int64 nanoseconds since the Unix epoch end to end; calendar dates, ISO-8601,
// Julian day and century, and Delta T (TT - UT).

#include <cstdint>
#include <string>
#include <string_view>

#include "core/result.h"

namespace aotrack::core {

// UTC instant, nanoseconds since 1970-01-01T00:00:00Z (leap seconds not counted, as POSIX).
// Representable range: 1677-09-21 .. 2262-04-11.
using UtcNs = std::int64_t;

constexpr std::int64_t kNsPerSecond = 1'000'000'000;
constexpr std::int64_t kNsPerDay = 86'400 * kNsPerSecond;
constexpr double kJulianDayUnixEpoch = 2440587.5;  // JD of 1970-01-01T00:00:00 UT

// A calendar date and time of day. Years use astronomical numbering (year 0 = 1 BC,
// -1000 = 1001 BC). Dates before 1582-10-15 are in the Julian calendar, later ones Gregorian,
// as in Meeus ch. 7. This covers the SPA's validity range (-2000 .. 6000), which UtcNs cannot.
struct CivilTime {
  int year = 1970;
  int month = 1;  // 1..12
  int day = 1;    // 1..31
  int hour = 0;
  int minute = 0;
  double second = 0.0;  // [0, 61)
};

// An ISO-8601 timestamp as written: its civil fields and the UTC offset it declared.
struct IsoTimestamp {
  CivilTime local;         // the fields as written
  int utc_offset_min = 0;  // local = UTC + offset
};

// Parses "YYYY-MM-DDThh:mm:ss[.fff...](Z|+hh:mm|-hh:mm|+hhmm|+hh)". A space may replace 'T'.
// The zone designator is required: a flight recording with an ambiguous local time is an error.
Result<IsoTimestamp> parse_iso8601(std::string_view text);

// Parses and converts to UtcNs; fails also when the instant is outside UtcNs' range.
Result<UtcNs> parse_utc(std::string_view text);

// Formats as "YYYY-MM-DDThh:mm:ss.fffffffffZ" (nanoseconds kept; trailing zero groups trimmed
// to milliseconds or whole seconds when they are zero).
std::string format_utc(UtcNs t);

// Civil <-> UtcNs (Gregorian calendar; the UtcNs range is entirely Gregorian).
CivilTime civil_from_utc(UtcNs t);
Result<UtcNs> utc_from_civil(const CivilTime& c);

// Days from 1970-01-01 of a proleptic Gregorian date (Hinnant's algorithm).
std::int64_t days_from_civil(std::int64_t y, unsigned m, unsigned d);

// Julian day (Meeus ch. 7), valid for any date including negative years. The time scale is that
// of the input (UT in, JD(UT) out).
double julian_day(const CivilTime& c);
inline double julian_day(UtcNs t) {
  // Split to keep precision: days and fraction separately.
  const std::int64_t days = t >= 0 ? t / kNsPerDay : -((-t + kNsPerDay - 1) / kNsPerDay);
  const std::int64_t rem = t - days * kNsPerDay;
  return kJulianDayUnixEpoch + static_cast<double>(days) +
         static_cast<double>(rem) / static_cast<double>(kNsPerDay);
}
// Julian centuries since J2000.0 of a Julian day.
inline double julian_century(double jd) { return (jd - 2451545.0) / 36525.0; }

// The decimal year of a civil date, as used by the Delta T polynomials: year + (month - 0.5)/12.
double decimal_year(const CivilTime& c);

// Delta T = TT - UT1 in seconds from the Espenak & Meeus (2006) polynomials
// (NASA "Five Millennium Canon of Solar Eclipses", section "Polynomial expressions for Delta T").
// They are fits: about 1 s off in recent decades and extrapolations after 2050, so callers that
// know the IERS value (about 69.2 s in 2026) should pass it instead.
double delta_t_espenak_meeus(double decimal_year);

}  // namespace aotrack::core
