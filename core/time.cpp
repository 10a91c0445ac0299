#include "core/time.h"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>

namespace aotrack::core {
namespace {

bool is_leap(std::int64_t y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; }

int days_in_month(std::int64_t y, int m) {
  static constexpr std::array<int, 12> kDays{31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  return m == 2 && is_leap(y) ? 29 : kDays[static_cast<std::size_t>(m - 1)];
}

// Reads exactly n digits at pos; returns false if they are not all digits.
bool read_digits(std::string_view s, std::size_t& pos, std::size_t n, int& out) {
  if (pos + n > s.size()) return false;
  int v = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const char ch = s[pos + i];
    if (ch < '0' || ch > '9') return false;
    v = v * 10 + (ch - '0');
  }
  out = v;
  pos += n;
  return true;
}

Error bad(std::string_view text, const char* why) {
  return Error{"invalid ISO-8601 time '" + std::string(text) + "': " + why};
}

}  // namespace

std::int64_t days_from_civil(std::int64_t y, unsigned m, unsigned d) {
  y -= m <= 2;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const auto yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<std::int64_t>(doe) - 719468;
}

CivilTime civil_from_utc(UtcNs t) {
  std::int64_t days = t / kNsPerDay;
  std::int64_t rem = t % kNsPerDay;
  if (rem < 0) {
    rem += kNsPerDay;
    --days;
  }
  // Hinnant's civil_from_days.
  const std::int64_t z = days + 719468;
  const std::int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const auto doe = static_cast<unsigned>(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const std::int64_t y = static_cast<std::int64_t>(yoe) + era * 400;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  const unsigned d = doy - (153 * mp + 2) / 5 + 1;
  const unsigned m = mp < 10 ? mp + 3 : mp - 9;
  CivilTime c;
  c.year = static_cast<int>(y + (m <= 2));
  c.month = static_cast<int>(m);
  c.day = static_cast<int>(d);
  const std::int64_t secs = rem / kNsPerSecond;
  c.hour = static_cast<int>(secs / 3600);
  c.minute = static_cast<int>((secs / 60) % 60);
  c.second = static_cast<double>(secs % 60) +
             static_cast<double>(rem % kNsPerSecond) / static_cast<double>(kNsPerSecond);
  return c;
}

Result<UtcNs> utc_from_civil(const CivilTime& c) {
  if (c.month < 1 || c.month > 12) return Error{"month out of range 1..12"};
  if (c.day < 1 || c.day > days_in_month(c.year, c.month)) return Error{"day out of range"};
  if (c.hour < 0 || c.hour > 23 || c.minute < 0 || c.minute > 59 || !(c.second >= 0.0) ||
      c.second >= 61.0) {
    return Error{"time of day out of range"};
  }
  // int64 ns spans about +-292 years around 1970.
  if (c.year < 1678 || c.year > 2261) return Error{"year outside 1678..2261 (int64 ns range)"};
  const std::int64_t days =
      days_from_civil(c.year, static_cast<unsigned>(c.month), static_cast<unsigned>(c.day));
  const double whole = std::floor(c.second);
  const auto frac_ns = static_cast<std::int64_t>(std::llround((c.second - whole) * 1e9));
  return days * kNsPerDay +
         (static_cast<std::int64_t>(c.hour) * 3600 + c.minute * 60 +
          static_cast<std::int64_t>(whole)) *
             kNsPerSecond +
         frac_ns;
}

Result<IsoTimestamp> parse_iso8601(std::string_view text) {
  std::size_t pos = 0;
  IsoTimestamp out;
  CivilTime& c = out.local;
  bool negative_year = false;
  if (pos < text.size() && (text[pos] == '-' || text[pos] == '+')) {
    negative_year = text[pos] == '-';
    ++pos;
  }
  // Year: 4 or more digits.
  std::size_t ystart = pos;
  long long year = 0;
  while (pos < text.size() && text[pos] >= '0' && text[pos] <= '9' && pos - ystart < 6) {
    year = year * 10 + (text[pos] - '0');
    ++pos;
  }
  if (pos - ystart < 4) return bad(text, "expected a year of at least 4 digits");
  c.year = static_cast<int>(negative_year ? -year : year);
  auto expect = [&](char ch) {
    if (pos < text.size() && text[pos] == ch) {
      ++pos;
      return true;
    }
    return false;
  };
  if (!expect('-') || !read_digits(text, pos, 2, c.month) || !expect('-') ||
      !read_digits(text, pos, 2, c.day)) {
    return bad(text, "expected YYYY-MM-DD");
  }
  if (!(expect('T') || expect('t') || expect(' '))) return bad(text, "expected 'T' after date");
  int sec_int = 0;
  if (!read_digits(text, pos, 2, c.hour) || !expect(':') || !read_digits(text, pos, 2, c.minute) ||
      !expect(':') || !read_digits(text, pos, 2, sec_int)) {
    return bad(text, "expected hh:mm:ss");
  }
  c.second = sec_int;
  if (pos < text.size() && (text[pos] == '.' || text[pos] == ',')) {
    ++pos;
    double scale = 0.1;
    std::size_t nfrac = 0;
    while (pos < text.size() && text[pos] >= '0' && text[pos] <= '9') {
      if (nfrac < 15) c.second += (text[pos] - '0') * scale;
      scale *= 0.1;
      ++pos;
      ++nfrac;
    }
    if (nfrac == 0) return bad(text, "empty fractional seconds");
  }
  if (pos >= text.size()) return bad(text, "missing time zone (Z or +hh:mm)");
  if (text[pos] == 'Z' || text[pos] == 'z') {
    ++pos;
  } else if (text[pos] == '+' || text[pos] == '-') {
    const int sign = text[pos] == '-' ? -1 : 1;
    ++pos;
    int oh = 0;
    int om = 0;
    if (!read_digits(text, pos, 2, oh)) return bad(text, "bad UTC offset");
    if (pos < text.size()) {
      expect(':');
      if (!read_digits(text, pos, 2, om)) return bad(text, "bad UTC offset minutes");
    }
    if (oh > 18 || om > 59) return bad(text, "UTC offset out of range");
    out.utc_offset_min = sign * (oh * 60 + om);
  } else {
    return bad(text, "expected Z or a numeric UTC offset");
  }
  if (pos != text.size()) return bad(text, "trailing characters");
  if (c.month < 1 || c.month > 12) return bad(text, "month out of range 01..12");
  if (c.day < 1 || c.day > days_in_month(c.year, c.month)) return bad(text, "day out of range");
  if (c.hour > 23 || c.minute > 59 || c.second >= 61.0) return bad(text, "time out of range");
  return out;
}

Result<UtcNs> parse_utc(std::string_view text) {
  auto iso = parse_iso8601(text);
  if (!iso) return iso.error();
  auto local = utc_from_civil(iso->local);
  if (!local) return Error{"time '" + std::string(text) + "': " + local.error().message};
  const std::int64_t offset_ns = static_cast<std::int64_t>(iso->utc_offset_min) * 60 * kNsPerSecond;
  return *local - offset_ns;
}

std::string format_utc(UtcNs t) {
  const CivilTime c = civil_from_utc(t);
  std::int64_t ns = t % kNsPerSecond;
  if (ns < 0) ns += kNsPerSecond;
  char buf[64];
  const int whole = static_cast<int>(std::floor(c.second));
  int n = std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d", c.year, c.month, c.day,
                        c.hour, c.minute, whole);
  if (ns != 0) {
    if (ns % 1'000'000 == 0) {
      n += std::snprintf(buf + n, sizeof buf - static_cast<std::size_t>(n), ".%03lld",
                         static_cast<long long>(ns / 1'000'000));
    } else {
      n += std::snprintf(buf + n, sizeof buf - static_cast<std::size_t>(n), ".%09lld",
                         static_cast<long long>(ns));
    }
  }
  std::snprintf(buf + n, sizeof buf - static_cast<std::size_t>(n), "Z");
  return buf;
}

double julian_day(const CivilTime& c) {
  double y = c.year;
  double m = c.month;
  const double d = c.day + (c.hour + (c.minute + c.second / 60.0) / 60.0) / 24.0;
  if (m <= 2) {
    y -= 1;
    m += 12;
  }
  // Gregorian from 1582-10-15 on.
  const bool gregorian =
      c.year > 1582 || (c.year == 1582 && (c.month > 10 || (c.month == 10 && c.day >= 15)));
  double b = 0.0;
  if (gregorian) {
    const double a = std::floor(y / 100.0);
    b = 2.0 - a + std::floor(a / 4.0);
  }
  return std::floor(365.25 * (y + 4716.0)) + std::floor(30.6001 * (m + 1.0)) + d + b - 1524.5;
}

double decimal_year(const CivilTime& c) { return c.year + (c.month - 0.5) / 12.0; }

double delta_t_espenak_meeus(double y) {
  auto poly = [](double x, std::initializer_list<double> k) {
    double r = 0.0;
    double p = 1.0;
    for (double ki : k) {
      r += ki * p;
      p *= x;
    }
    return r;
  };
  if (y < -500.0) {
    const double u = (y - 1820.0) / 100.0;
    return -20.0 + 32.0 * u * u;
  }
  if (y < 500.0) {
    return poly(y / 100.0, {10583.6, -1014.41, 33.78311, -5.952053, -0.1798452, 0.022174192,
                            0.0090316521});
  }
  if (y < 1600.0) {
    return poly((y - 1000.0) / 100.0, {1574.2, -556.01, 71.23472, 0.319781, -0.8503463,
                                       -0.005050998, 0.0083572073});
  }
  if (y < 1700.0) return poly(y - 1600.0, {120.0, -0.9808, -0.01532, 1.0 / 7129.0});
  if (y < 1800.0) {
    return poly(y - 1700.0, {8.83, 0.1603, -0.0059285, 0.00013336, -1.0 / 1174000.0});
  }
  if (y < 1860.0) {
    return poly(y - 1800.0, {13.72, -0.332447, 0.0068612, 0.0041116, -0.00037436, 0.0000121272,
                             -0.0000001699, 0.000000000875});
  }
  if (y < 1900.0) {
    return poly(y - 1860.0,
                {7.62, 0.5737, -0.251754, 0.01680668, -0.0004473624, 1.0 / 233174.0});
  }
  if (y < 1920.0) return poly(y - 1900.0, {-2.79, 1.494119, -0.0598939, 0.0061966, -0.000197});
  if (y < 1941.0) return poly(y - 1920.0, {21.20, 0.84493, -0.076100, 0.0020936});
  if (y < 1961.0) return poly(y - 1950.0, {29.07, 0.407, -1.0 / 233.0, 1.0 / 2547.0});
  if (y < 1986.0) return poly(y - 1975.0, {45.45, 1.067, -1.0 / 260.0, -1.0 / 718.0});
  if (y < 2005.0) {
    return poly(y - 2000.0,
                {63.86, 0.3345, -0.060374, 0.0017275, 0.000651814, 0.00002373599});
  }
  if (y < 2050.0) return poly(y - 2000.0, {62.92, 0.32217, 0.005589});
  if (y < 2150.0) {
    const double u = (y - 1820.0) / 100.0;
    return -20.0 + 32.0 * u * u - 0.5628 * (2150.0 - y);
  }
  const double u = (y - 1820.0) / 100.0;
  return -20.0 + 32.0 * u * u;
}

}  // namespace aotrack::core
