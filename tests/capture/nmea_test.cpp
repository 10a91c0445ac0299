#include "capture/nmea.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <string>

#include "core/angles.h"

namespace aotrack::capture {
namespace {

using core::rad2deg;

// Appends the checksum to a sentence body (without '$').
std::string with_checksum(const std::string& body) {
  unsigned sum = 0;
  for (char c : body) sum ^= static_cast<unsigned char>(c);
  char buf[8];
  std::snprintf(buf, sizeof buf, "*%02X", sum);
  return "$" + body + buf;
}

TEST(Nmea, ParsesGga) {
  // A classic example sentence (checksum 47 as published).
  auto r = parse_nmea("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47\r\n");
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->type, NmeaType::kGga);
  EXPECT_EQ(r->time_of_day_ns, (12 * 3600 + 35 * 60 + 19) * core::kNsPerSecond);
  EXPECT_NEAR(rad2deg(r->lat_rad), 48 + 7.038 / 60, 1e-12);
  EXPECT_NEAR(rad2deg(r->lon_rad), 11 + 31.0 / 60, 1e-12);
  EXPECT_DOUBLE_EQ(*r->alt_msl_m, 545.4);
  EXPECT_DOUBLE_EQ(*r->geoid_separation_m, 46.9);
  EXPECT_EQ(*r->satellites, 8);
  const auto nav = nav_sample_from_gga(*r, 42);
  ASSERT_TRUE(nav);
  EXPECT_NEAR(nav->position.alt_m, 545.4 + 46.9, 1e-9);  // ellipsoidal
  EXPECT_EQ(nav->utc_ns, 42);
}

TEST(Nmea, ParsesRmcWithDateAndSouthWest) {
  auto r =
      parse_nmea(with_checksum("GNRMC,235959.50,A,3351.500,S,15112.250,W,120.0,245.5,250822,,,A"));
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->type, NmeaType::kRmc);
  EXPECT_EQ(*r->date_days, core::days_from_civil(2022, 8, 25));
  EXPECT_NEAR(rad2deg(r->lat_rad), -(33 + 51.5 / 60), 1e-12);
  EXPECT_NEAR(rad2deg(r->lon_rad), -(151 + 12.25 / 60), 1e-12);
  EXPECT_NEAR(*r->ground_speed_mps, 120 * 1852.0 / 3600, 1e-9);
  EXPECT_NEAR(rad2deg(*r->course_rad), 245.5, 1e-12);
  EXPECT_EQ(r->time_of_day_ns, 86399 * core::kNsPerSecond + 500'000'000);
}

TEST(Nmea, RmcWithADayTheMonthDoesNotHaveIsRejected) {
  for (const char* date : {"310222", "300222", "310422", "290221"}) {
    auto r = parse_nmea(with_checksum(std::string("GNRMC,120000.00,A,3351.500,S,15112.250,W,1,2,") +
                                      date + ",,,A"));
    ASSERT_FALSE(r) << date;
    EXPECT_NE(r.error().message.find("has no day"), std::string::npos) << r.error().message;
  }
  // 29 February of a leap year is a date.
  EXPECT_TRUE(parse_nmea(with_checksum("GNRMC,120000.00,A,3351.500,S,15112.250,W,1,2,290224,,,A")));
}

TEST(Nmea, InvalidFixIsParsedButNotAPosition) {
  auto r = parse_nmea(with_checksum("GPGGA,000001,,,,,0,00,,,M,,M,,"));
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_FALSE(r->position_valid);
  EXPECT_FALSE(nav_sample_from_gga(*r, 0));
}

TEST(Nmea, RejectsMalformedSentencesWithAReason) {
  const std::string good = "GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,";
  for (const std::string& s : {
           std::string("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*48"),
           std::string("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"),
           std::string("GPGGA,123519*00"),
           with_checksum("GPGGA,123519,9107.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"),
           with_checksum("GPGGA,123519,4807.038,X,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"),
           with_checksum("GPGGA,126019,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"),
           with_checksum("GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,nan,M,46.9,M,,"),
           with_checksum("GPGGA,123519,4807.038,N"),
           with_checksum("GPGSV,3,1,11,03,03,111,00"),
           with_checksum("GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,320394,,"),
           std::string(200, 'x'),
       }) {
    auto r = parse_nmea(s);
    EXPECT_FALSE(r) << s;
    if (!r) {
      EXPECT_EQ(r.error().message.rfind("NMEA: ", 0), 0u) << r.error().message;
    }
  }
  EXPECT_TRUE(parse_nmea(with_checksum(good)));
}

TEST(Nmea, RandomBytesNeverCrash) {
  std::mt19937_64 rng(29);
  std::uniform_int_distribution<int> len(0, 130), byte(0, 255);
  for (int i = 0; i < 20000; ++i) {
    std::string s = "$GPGGA,";
    const int n = len(rng);
    for (int k = 0; k < n; ++k) s.push_back(static_cast<char>(byte(rng)));
    (void)parse_nmea(s);
  }
}

TEST(Nmea, TimeOfDayResolvesAcrossMidnight) {
  const core::UtcNs day = core::days_from_civil(2022, 8, 25) * core::kNsPerDay;
  const std::int64_t late = 86399 * core::kNsPerSecond;
  // Received 2 s after midnight: the fix at 23:59:59 belongs to the previous day.
  EXPECT_EQ(resolve_time_of_day(late, day + 2 * core::kNsPerSecond), day - core::kNsPerSecond);
  EXPECT_EQ(resolve_time_of_day(5 * core::kNsPerSecond, day + 4 * core::kNsPerSecond),
            day + 5 * core::kNsPerSecond);
  EXPECT_EQ(resolve_time_of_day(1 * core::kNsPerSecond, day - core::kNsPerSecond),
            day + core::kNsPerSecond);
}

}  // namespace
}  // namespace aotrack::capture
