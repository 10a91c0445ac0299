#include "core/time.h"

#include <gtest/gtest.h>

#include <random>

namespace aotrack::core {
namespace {

CivilTime civil(int y, int m, double d) {
  CivilTime c;
  c.year = y;
  c.month = m;
  c.day = static_cast<int>(d);
  const double frac_h = (d - c.day) * 24.0;
  c.hour = static_cast<int>(frac_h);
  c.minute = 0;
  c.second = (frac_h - c.hour) * 3600.0;
  return c;
}

TEST(JulianDay, MeeusChapter7Vectors) {
  // Meeus, Astronomical Algorithms, 2nd ed., p. 62 (table of examples).
  struct V {
    int y, m;
    double d, jd;
  };
  const V vectors[] = {
      {2000, 1, 1.5, 2451545.0},  {1999, 1, 1.0, 2451179.5},  {1987, 1, 27.0, 2446822.5},
      {1987, 6, 19.5, 2446966.0}, {1988, 1, 27.0, 2447187.5}, {1988, 6, 19.5, 2447332.0},
      {1900, 1, 1.0, 2415020.5},  {1600, 1, 1.0, 2305447.5},  {1600, 12, 31.0, 2305812.5},
      {837, 4, 10.3, 2026871.8},  {-123, 12, 31.0, 1676496.5}, {-122, 1, 1.0, 1676497.5},
      {-1000, 7, 12.5, 1356001.0}, {-1000, 2, 29.0, 1355866.5}, {-1001, 8, 17.9, 1355671.4},
      {-4712, 1, 1.5, 0.0},       {1957, 10, 4.81, 2436116.31}, {333, 1, 27.5, 1842713.0},
  };
  for (const V& v : vectors) {
    EXPECT_NEAR(julian_day(civil(v.y, v.m, v.d)), v.jd, 1e-6) << v.y << "-" << v.m << "-" << v.d;
  }
}

TEST(JulianDay, GregorianReformGap) {
  // 1582-10-04 (Julian) is followed by 1582-10-15 (Gregorian).
  EXPECT_NEAR(julian_day(civil(1582, 10, 15.0)) - julian_day(civil(1582, 10, 4.0)), 1.0, 1e-9);
}

TEST(JulianDay, FromUtcNsMatchesCivil) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<std::int64_t> dist(-4'000'000'000LL * kNsPerSecond,
                                                   8'000'000'000LL * kNsPerSecond);
  for (int i = 0; i < 2000; ++i) {
    const UtcNs t = dist(rng);
    EXPECT_NEAR(julian_day(t), julian_day(civil_from_utc(t)), 2e-9);  // ~0.2 ms
  }
  EXPECT_DOUBLE_EQ(julian_day(UtcNs{0}), kJulianDayUnixEpoch);
  EXPECT_NEAR(julian_century(2451545.0 + 36525.0), 1.0, 1e-15);
}

TEST(Iso8601, ParsesZoneAndFraction) {
  auto t = parse_utc("2003-10-17T19:30:30Z");
  ASSERT_TRUE(t) << t.error().message;
  EXPECT_EQ(format_utc(*t), "2003-10-17T19:30:30Z");
  auto local = parse_utc("2003-10-17T12:30:30-07:00");
  ASSERT_TRUE(local);
  EXPECT_EQ(*local, *t);
  auto compact = parse_utc("2003-10-18T01:00:30+0530");
  ASSERT_TRUE(compact);
  EXPECT_EQ(*compact, *t);
  auto frac = parse_utc("2022-08-25T14:28:31.123456789Z");
  ASSERT_TRUE(frac);
  EXPECT_EQ(*frac % kNsPerSecond, 123456789);
  EXPECT_EQ(format_utc(*frac), "2022-08-25T14:28:31.123456789Z");
  EXPECT_EQ(format_utc(*parse_utc("1969-12-31T23:59:59.5Z")), "1969-12-31T23:59:59.500Z");
  EXPECT_EQ(*parse_utc("1970-01-01 00:00:01Z"), kNsPerSecond);
}

TEST(Iso8601, RejectsBadInputWithReason) {
  for (const char* bad : {"", "2003-10-17", "2003-10-17T19:30:30", "2003-13-01T00:00:00Z",
                          "2003-02-29T00:00:00Z", "2003-10-17T25:00:00Z", "2003-10-17T19:30:30Q",
                          "2003-10-17T19:30:30Z junk", "03-10-17T19:30:30Z", "2003-10-17T19:30Z",
                          "2003-10-17T19:30:30.Z", "2003-10-17T19:30:30+25:00",
                          "abcd-ef-ghTij:kl:mnZ"}) {
    auto r = parse_utc(bad);
    EXPECT_FALSE(r) << bad;
    if (!r) {
      EXPECT_NE(r.error().message.find("ISO-8601"), std::string::npos) << r.error().message;
    }
  }
  // Valid ISO but outside int64 ns.
  auto far = parse_utc("2500-01-01T00:00:00Z");
  ASSERT_FALSE(far);
  EXPECT_NE(far.error().message.find("int64"), std::string::npos);
  // The civil parse itself handles the SPA's range.
  auto ancient = parse_iso8601("-2000-01-01T12:00:00Z");
  ASSERT_TRUE(ancient);
  EXPECT_EQ(ancient->local.year, -2000);
}

TEST(Iso8601, RoundTripProperty) {
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<std::int64_t> dist(-5'000'000'000LL * kNsPerSecond,
                                                   9'000'000'000LL * kNsPerSecond);
  for (int i = 0; i < 5000; ++i) {
    const UtcNs t = dist(rng);
    const std::string s = format_utc(t);
    auto back = parse_utc(s);
    ASSERT_TRUE(back) << s;
    EXPECT_EQ(*back, t) << s;
  }
}

TEST(DeltaT, PolynomialKnownValues) {
  // Values of the Espenak-Meeus polynomials at their reference points.
  EXPECT_NEAR(delta_t_espenak_meeus(2000.0), 63.86, 1e-9);
  EXPECT_NEAR(delta_t_espenak_meeus(1900.0), -2.79, 1e-9);
  EXPECT_NEAR(delta_t_espenak_meeus(1950.0), 29.07, 1e-9);
  EXPECT_NEAR(delta_t_espenak_meeus(1975.0), 45.45, 1e-9);
  // Close to measured values (IERS): 1990 56.9 s, 2003.8 64.6 s.
  EXPECT_NEAR(delta_t_espenak_meeus(1990.0), 56.9, 0.6);
  EXPECT_NEAR(delta_t_espenak_meeus(2003.8), 64.6, 0.5);
  // The long-term parabola far away: -20 + 32 u^2.
  EXPECT_NEAR(delta_t_espenak_meeus(-1980.0), -20 + 32 * 38.0 * 38.0, 1e-6);
}

TEST(DeltaT, NearlyContinuousAtSegmentBoundaries) {
  for (double y : {-500.0, 500.0, 1600.0, 1700.0, 1800.0, 1860.0, 1900.0, 1920.0, 1941.0, 1961.0,
                   1986.0, 2005.0, 2050.0, 2150.0}) {
    EXPECT_NEAR(delta_t_espenak_meeus(y - 1e-6), delta_t_espenak_meeus(y + 1e-6), 6.0) << y;
  }
}

}  // namespace
}  // namespace aotrack::core
