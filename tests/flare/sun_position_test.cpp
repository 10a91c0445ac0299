#include "flare/sun_position.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <random>

#include "flare/spa_tables.h"

namespace aotrack::flare {
namespace {

// Days from 1970-01-01 of a proleptic Gregorian date (Hinnant). Local, so that this test does not
// depend on core/time.
std::int64_t days_from_civil(std::int64_t y, int m, int d) {
  y -= m <= 2;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const std::int64_t yoe = y - era * 400;
  const std::int64_t doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const std::int64_t doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + doe - 719468;
}

// JD(UTC) by plain arithmetic: 2440587.5 + unix_seconds / 86400.
double jd_utc(std::int64_t y, int mo, int d, int h, int mi, double s) {
  const double unix_s =
      static_cast<double>(days_from_civil(y, mo, d)) * 86400.0 + h * 3600.0 + mi * 60.0 + s;
  return 2440587.5 + unix_s / 86400.0;
}

// Long-term Delta T parabola of Morrison & Stephenson (2004), as in Espenak & Meeus (2006)
// outside -500..2150: -20 + 32 u^2 s, u = (year - 1820) / 100. Only for the far-epoch tests.
double delta_t_long_term(double year) {
  const double u = (year - 1820.0) / 100.0;
  return -20.0 + 32.0 * u * u;
}

constexpr double kDeg = std::numbers::pi / 180.0;

const SunObserver kGolden{39.742476, -105.1786, 1830.14};
const Atmosphere kGoldenAtm{820.0, 11.0, 0.5667};

// The report's worked example: 2003-10-17 12:30:30 at UTC-7 (19:30:30 UTC), Golden, CO.
TEST(SunPosition, ReproducesPublishedExample) {
  const double jd_ut = jd_utc(2003, 10, 17, 19, 30, 30.0);
  EXPECT_NEAR(jd_ut, 2452930.312847222, 1e-9);
  const SunPosition p = compute_sun_position(jd_ut, 0.0, 67.0, kGolden, kGoldenAtm);
  const SpaIntermediate& d = p.detail;

  // Tolerance: half a unit in the last published digit.
  EXPECT_NEAR(d.jd, 2452930.312847, 5e-7);
  EXPECT_NEAR(d.L_deg, 24.0182616917, 5e-11);
  EXPECT_NEAR(d.B_deg, -0.0001011219, 5e-11);
  EXPECT_NEAR(d.R_au, 0.9965422974, 5e-11);
  EXPECT_NEAR(d.H_deg, 11.105902, 5e-7);
  EXPECT_NEAR(d.dpsi_deg, -0.00399840, 5e-9);
  EXPECT_NEAR(d.deps_deg, 0.00166657, 5e-9);
  EXPECT_NEAR(d.eps_deg, 23.440465, 5e-7);
  EXPECT_NEAR(p.zenith_deg, 50.11162, 5e-6);
  EXPECT_NEAR(p.azimuth_deg, 194.34024, 5e-6);
  EXPECT_DOUBLE_EQ(p.julian_day, d.jd);
  EXPECT_DOUBLE_EQ(p.elevation_deg, 90.0 - p.zenith_deg);
  std::printf(
      "SPA example: JD %.7f L %.10f B %.10f R %.10f H %.7f dpsi %.9f deps %.9f eps %.7f "
      "zenith %.7f azimuth %.7f\n",
      d.jd, d.L_deg, d.B_deg, d.R_au, d.H_deg, d.dpsi_deg, d.deps_deg, d.eps_deg, p.zenith_deg,
      p.azimuth_deg);
}

TEST(SunPosition, TablesHaveTheReportsRowCounts) {
  using namespace spa_detail;
  const std::size_t l[] = {64, 34, 20, 7, 3, 1};
  for (std::size_t i = 0; i < kEarthLongitude.size(); ++i)
    EXPECT_EQ(kEarthLongitude[i].size(), l[i]);
  EXPECT_EQ(kEarthLatitude[0].size(), 5u);
  EXPECT_EQ(kEarthLatitude[1].size(), 2u);
  const std::size_t r[] = {40, 10, 6, 2, 1};
  for (std::size_t i = 0; i < kEarthRadius.size(); ++i) EXPECT_EQ(kEarthRadius[i].size(), r[i]);
  EXPECT_EQ(kNutation.size(), 63u);
}

TEST(SunPosition, DeltaUt1ShiftsTheInstantAndDeltaTOnlyTheEphemerisTime) {
  const double jd_ut = jd_utc(2003, 10, 17, 19, 30, 30.0);
  const SunPosition a = compute_sun_position(jd_ut, 0.4, 67.0, kGolden, kGoldenAtm);
  const SunPosition b = compute_sun_position(jd_ut + 0.4 / 86400.0, 0.0, 67.0, kGolden, kGoldenAtm);
  EXPECT_NEAR(a.detail.jd, b.detail.jd, 1e-9);
  EXPECT_NEAR(a.zenith_deg, b.zenith_deg, 1e-7);
  EXPECT_NEAR(a.azimuth_deg, b.azimuth_deg, 1e-7);

  const SunPosition c = compute_sun_position(jd_ut, 0.0, 67.0 + 86400.0, kGolden, kGoldenAtm);
  EXPECT_DOUBLE_EQ(c.detail.jd, jd_ut);
  EXPECT_NEAR(c.detail.jde - c.detail.jd, 1.0 + 67.0 / 86400.0, 1e-9);
  EXPECT_NEAR(c.detail.jme * 365250.0, c.detail.jde - 2451545.0, 1e-6);
}

TEST(SunPosition, FrameSense) {
  // Golden, 2003-06-21: morning sun in the east, afternoon in the west, noon due south-ish.
  const Atmosphere airless{0.0, 15.0, 0.5667};
  const auto at = [&](int utc_hour) {
    return compute_sun_position(jd_utc(2003, 6, 21, utc_hour, 0, 0.0), 0.0, 64.5, kGolden, airless);
  };
  const SunPosition morning = at(15);  // 08:00 local
  const SunPosition noon = at(19);     // 12:00 local, ~ solar noon
  const SunPosition evening = at(23);  // 16:00 local
  EXPECT_GT(morning.azimuth_deg, 45.0);
  EXPECT_LT(morning.azimuth_deg, 135.0);
  EXPECT_GT(evening.azimuth_deg, 225.0);
  EXPECT_LT(evening.azimuth_deg, 315.0);
  EXPECT_NEAR(noon.azimuth_deg, 180.0, 15.0);
  // Near the June solstice the noon sun stands ~ 90 - 39.74 + 23.44 = 73.7 deg high.
  EXPECT_NEAR(noon.elevation_deg, 73.7, 0.5);
  EXPECT_NEAR(noon.detail.delta_deg, 23.44, 0.01);
  const Eigen::Vector3d v = noon.dir_ned();
  EXPECT_LT(v.x(), 0.0);  // toward the south
  EXPECT_LT(v.z(), 0.0);  // up
  EXPECT_NEAR(v.z(), -std::sin(noon.elevation_deg * kDeg), 1e-12);
  EXPECT_GT(morning.dir_ned().y(), 0.0);  // toward the east
}

// Random instants 1950..2100 and places, all with the same checks.
TEST(SunPosition, PropertiesOverRandomInstantsAndPlaces) {
  std::mt19937_64 rng(20031017);
  const double jd0 = jd_utc(1950, 1, 1, 0, 0, 0.0);
  const double jd1 = jd_utc(2100, 1, 1, 0, 0, 0.0);
  std::uniform_real_distribution<double> jd(jd0, jd1), sinlat(-1.0, 1.0), lon(-180.0, 180.0),
      alt(-400.0, 12000.0), dt(29.0, 120.0), dut1(-0.9, 0.9), p(0.0, 1050.0), t(-50.0, 45.0);
  for (int i = 0; i < 2000; ++i) {
    const SunObserver obs{std::asin(sinlat(rng)) / kDeg, lon(rng), alt(rng)};
    const Atmosphere atm{p(rng), t(rng), 0.5667};
    const SunPosition s = compute_sun_position(jd(rng), dut1(rng), dt(rng), obs, atm);
    SCOPED_TRACE(testing::Message() << "sample " << i << " jd " << s.julian_day);
    EXPECT_GE(s.azimuth_deg, 0.0);
    EXPECT_LT(s.azimuth_deg, 360.0);
    EXPECT_GE(s.zenith_deg, 0.0);
    EXPECT_LE(s.zenith_deg, 180.0);
    EXPECT_NEAR(s.dir_ned().norm(), 1.0, 1e-12);
    EXPECT_LE(std::abs(s.detail.delta_deg), 23.45);
    EXPECT_LE(std::abs(s.detail.delta_prime_deg), 23.45 + 0.003);  // + parallax
    EXPECT_NEAR(s.detail.R_au, 1.0, 0.0175);
    // SPA's refraction formula goes slightly negative within 0.11 deg of the zenith.
    const double slack = s.elevation_airless_deg > 89.8 ? 5e-5 : 0.0;
    EXPECT_GE(s.elevation_deg, s.elevation_airless_deg - slack);
    // At most its value at the horizon limit, 1.02' / tan(1.575 deg) = 0.618 deg at 1010 mbar, 10
    // C.
    const double density = atm.pressure_mbar / 1010.0 * 283.0 / (273.0 + atm.temperature_c);
    EXPECT_LE(s.elevation_deg - s.elevation_airless_deg, 0.62 * density);
    EXPECT_NEAR(s.elevation_deg, 90.0 - s.zenith_deg, 1e-12);
  }
}

// Over a sunset at Golden: refraction grows towards the horizon, stops at
// -(0.26667 + refraction_deg) and is exactly zero below.
TEST(SunPosition, RefractionShrinksToZeroBelowTheHorizonLimit) {
  for (const double refraction_deg : {0.5667, 0.0, 1.5}) {
    const Atmosphere atm{1013.25, 10.0, refraction_deg};
    const double limit = -(0.26667 + refraction_deg);
    const double jd_start = jd_utc(2003, 10, 17, 23, 0, 0.0);  // 16:00 local, sun up
    double last_correction = 0.0;
    double last_e0 = 90.0;
    int below = 0;
    int above = 0;
    for (int minute = 0; minute <= 180; ++minute) {  // to 19:00 local, well after sunset
      const SunPosition s =
          compute_sun_position(jd_start + minute / 1440.0, 0.0, 67.0, kGolden, atm);
      const double e0 = s.elevation_airless_deg;
      const double correction = s.elevation_deg - e0;
      ASSERT_LT(e0, last_e0);  // setting
      if (e0 < limit) {
        EXPECT_EQ(correction, 0.0) << "e0 " << e0;
        ++below;
      } else {
        EXPECT_GT(correction, 0.0) << "e0 " << e0;
        EXPECT_GE(correction, last_correction) << "e0 " << e0;
        ++above;
      }
      last_correction = correction;
      last_e0 = e0;
    }
    EXPECT_GT(below, 10);
    EXPECT_GT(above, 10);
  }
  // No air, no refraction.
  const SunPosition s = compute_sun_position(jd_utc(2003, 10, 17, 23, 0, 0.0), 0.0, 67.0, kGolden,
                                             Atmosphere{0.0, 10.0, 0.5667});
  EXPECT_EQ(s.elevation_deg, s.elevation_airless_deg);
}

void ExpectSaneAtEpoch(double jd_ut, double year) {
  SCOPED_TRACE(testing::Message() << "year " << year);
  std::mt19937_64 rng(static_cast<std::uint64_t>(year + 10000));
  std::uniform_real_distribution<double> day(0.0, 365.25), lat(-90.0, 90.0), lon(-180.0, 180.0);
  for (int i = 0; i < 50; ++i) {
    const SunPosition s =
        compute_sun_position(jd_ut + day(rng), 0.0, delta_t_long_term(year),
                             SunObserver{lat(rng), lon(rng), 100.0}, Atmosphere{});
    const SpaIntermediate& d = s.detail;
    for (const double v : {s.zenith_deg, s.azimuth_deg, s.elevation_deg, d.L_deg, d.B_deg, d.R_au,
                           d.dpsi_deg, d.deps_deg, d.eps_deg, d.alpha_deg, d.delta_deg, d.H_deg}) {
      EXPECT_TRUE(std::isfinite(v));
    }
    EXPECT_GE(s.azimuth_deg, 0.0);
    EXPECT_LT(s.azimuth_deg, 360.0);
    EXPECT_GE(s.zenith_deg, 0.0);
    EXPECT_LE(s.zenith_deg, 180.0);
    EXPECT_NEAR(s.dir_ned().norm(), 1.0, 1e-12);
    EXPECT_NEAR(d.R_au, 1.0, 0.02);
    EXPECT_LT(std::abs(d.B_deg), 0.01);
    // The obliquity wanders between about 22.1 and 24.5 deg over the millennia.
    EXPECT_GT(d.eps_deg, 22.0);
    EXPECT_LT(d.eps_deg, 24.6);
    EXPECT_LE(std::abs(d.delta_deg), d.eps_deg + 0.01);
    EXPECT_LT(std::abs(d.dpsi_deg), 0.006);
    EXPECT_LT(std::abs(d.deps_deg), 0.003);
  }
}

TEST(SunPosition, FarPastAndFarFutureStayFiniteAndInRange) {
  ExpectSaneAtEpoch(jd_utc(-2000, 1, 1, 0, 0, 0.0), -2000.0);
  ExpectSaneAtEpoch(jd_utc(5999, 1, 1, 0, 0, 0.0), 6000.0);
}

}  // namespace
}  // namespace aotrack::flare
