#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "capture/log_import.h"
#include "core/angles.h"
#include "core/meta_feed.h"

namespace aotrack::capture {
namespace {

namespace fs = std::filesystem;

const fs::path kLog =
    fs::path(AOTRACK_SHARED_DATA_DIR) / "flight_logs/g1000_sr22t_log_220825_142831_LSZC.csv";

double lat_deg(const core::NavSample& s) { return core::rad2deg(s.position.lat_rad); }
double lon_deg(const core::NavSample& s) { return core::rad2deg(s.position.lon_rad); }

// The real log: figures measured with `aotrack import g1000` (docs/results.md).
TEST(G1000Import, RealFlightFigures) {
  if (!fs::exists(kLog)) GTEST_SKIP() << "real G1000 log not found at " << kLog;
  auto m = import_g1000_csv(kLog);
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_EQ(m->altitude_reference, core::AltitudeReference::kEllipsoid);  // AltGPS "ft wgs"
  EXPECT_EQ(m->rows, 3231);
  EXPECT_EQ(m->nav.size(), 3168u);
  EXPECT_EQ(m->attitude.size(), 3201u);
  EXPECT_EQ(m->rows_without_position, 63);
  EXPECT_EQ(m->rows_without_attitude, 30);
  EXPECT_EQ(m->rows_rejected, 0);
  EXPECT_EQ(m->best_fix, core::kFixDgps);  // "3DDiff"
  // The cut-short last row (line 3235, 7 of 71 fields) is skipped with a warning.
  bool truncated = false;
  for (const auto& w : m->warnings) {
    truncated |= w.line == 3235 && w.message.find("cut short") != std::string::npos;
  }
  EXPECT_TRUE(truncated);

  // Span: first and last fix, UTC (UTCOfst +00:00).
  EXPECT_EQ(core::format_utc(m->nav.front().utc_ns), "2022-08-25T14:28:31Z");
  EXPECT_EQ(core::format_utc(m->nav.back().utc_ns), "2022-08-25T15:26:19Z");
  EXPECT_EQ((m->nav.back().utc_ns - m->nav.front().utc_ns) / core::kNsPerSecond, 3468);
  EXPECT_EQ(core::format_utc(m->attitude.front().utc_ns), "2022-08-25T14:27:58Z");
  // First position at Buochs (LSZC), last at Lausanne (LSGL); AltGPS ft -> m.
  EXPECT_NEAR(lat_deg(m->nav.front()), 46.9718628, 1e-9);
  EXPECT_NEAR(lon_deg(m->nav.front()), 8.4011717, 1e-9);
  EXPECT_NEAR(m->nav.front().position.alt_m, 1572.3 * 0.3048, 1e-6);
  EXPECT_NEAR(lat_deg(m->nav.back()), 46.5423508, 1e-9);
  EXPECT_NEAR(lon_deg(m->nav.back()), 6.6173587, 1e-9);
  EXPECT_NEAR(m->nav.back().position.alt_m, 660.0749, 1e-3);
  double max_alt = 0;
  for (const auto& s : m->nav) max_alt = std::max(max_alt, s.position.alt_m);
  EXPECT_NEAR(max_alt, 2119.58, 0.01);

  // Headings (true = HDG + MagVar): every heading is flown (taxi, climb-out, approach); en route
  // (ground speed > 60 m/s) the aircraft heads WSW, toward the afternoon sun.
  std::vector<double> all, cruise;
  core::MetaFeed feed;
  for (const auto& s : m->attitude) feed.push_attitude(s);
  for (const auto& a : m->attitude) all.push_back(core::wrap_360(core::rad2deg(a.euler().yaw)));
  for (const auto& s : m->nav) {
    if (!s.vel_ned_mps || s.vel_ned_mps->head<2>().norm() <= 60.0) continue;
    const auto fm = feed.at(s.utc_ns);
    if (fm.attitude_valid && fm.attitude_interval_ns == 0) {
      cruise.push_back(core::wrap_360(core::rad2deg(fm.attitude().yaw)));
    }
  }
  ASSERT_FALSE(all.empty());
  EXPECT_NEAR(*std::min_element(all.begin(), all.end()), 0.1, 1e-6);
  EXPECT_NEAR(*std::max_element(all.begin(), all.end()), 359.8, 1e-6);
  ASSERT_EQ(cruise.size(), 1745u);
  std::sort(cruise.begin(), cruise.end());
  EXPECT_NEAR(cruise[cruise.size() * 5 / 100], 231.1, 1e-6);
  EXPECT_NEAR(cruise[cruise.size() / 2], 239.3, 1e-6);
  EXPECT_NEAR(cruise[cruise.size() * 95 / 100], 293.2, 1e-6);
  EXPECT_DOUBLE_EQ(m->nav_max_gap_s, 2.5);  // 1 Hz
}

const char* kHeader =
    "#airframe_info, log_version=\"1.00\"\n"
    "#yyy-mm-dd, hh:mm:ss,   hh:mm,  degrees,      degrees, ft msl, ft wgs, deg, deg, deg, deg, "
    "kt, "
    "deg, fpm, enum\n"
    "  Lcl Date, Lcl Time, UTCOfst,     Latitude,    Longitude,  AltMSL, AltGPS, Pitch, Roll, HDG, "
    "MagVar, GndSpd, TRK, VSpd, GPSfix\n";

TEST(G1000Import, LocalTimeOffsetHeadingUnitsAndMissingPosition) {
  const std::string text =
      std::string(kHeader) +
      "2022-08-25, 16:00:00,  +02:00,             ,             ,        ,       , 1.0, 2.0, 10.0, "
      "3.0,"
      "      ,    ,     , NoSoln\n"
      "2022-08-25, 16:00:01,  +02:00,   46.5,    7.5,  3280.8, 3445.0, 1.0, 2.0, 359.0, 3.0, "
      "100.0, 90.0, 600, 3D\n"
      "2022-08-25, 16:00:02,  +02:00,   46.5,    7.6,  3280.8, 3445.0, 1.0, 2.0, 350.0,    , "
      "100.0, 90.0, 600, 3DDiff\n";
  auto m = parse_g1000_csv(text, "log.csv");
  ASSERT_TRUE(m) << m.error().message;
  ASSERT_EQ(m->nav.size(), 2u);
  EXPECT_EQ(m->rows_without_position, 1);
  EXPECT_EQ(m->rows_without_attitude, 1);  // no MagVar: no true heading
  ASSERT_EQ(m->attitude.size(), 2u);
  // 16:00:01 at +02:00 is 14:00:01 UTC.
  EXPECT_EQ(core::format_utc(m->nav[0].utc_ns), "2022-08-25T14:00:01Z");
  EXPECT_NEAR(m->nav[0].position.alt_m, 3445.0 * 0.3048, 1e-9);  // AltGPS preferred
  EXPECT_EQ(m->altitude_reference, core::AltitudeReference::kEllipsoid);
  // HDG 359 (magnetic) + MagVar 3 (east) = true 2 deg.
  EXPECT_NEAR(core::rad2deg(m->attitude[1].euler().yaw), 2.0, 1e-9);
  EXPECT_NEAR(core::rad2deg(m->attitude[1].euler().roll), 2.0, 1e-9);
  // Velocity: GndSpd 100 kt along magnetic TRK 90 + 3 = true 93; VSpd 600 fpm up.
  ASSERT_TRUE(m->nav[0].vel_ned_mps);
  const double gs = 100 * 1852.0 / 3600.0;
  EXPECT_NEAR(m->nav[0].vel_ned_mps->x(), gs * std::cos(core::deg2rad(93)), 1e-9);
  EXPECT_NEAR(m->nav[0].vel_ned_mps->y(), gs * std::sin(core::deg2rad(93)), 1e-9);
  EXPECT_NEAR(m->nav[0].vel_ned_mps->z(), -600 * 0.3048 / 60, 1e-12);
  EXPECT_EQ(m->nav[0].fix, core::kFix3D);
  EXPECT_EQ(m->nav[1].fix, core::kFixDgps);
}

TEST(G1000Import, MslWhenNoAltGpsColumn) {
  const std::string text =
      "  Lcl Date, Lcl Time, UTCOfst, Latitude, Longitude, AltMSL\n"
      "2022-08-25, 14:00:00, +00:00, 46.5, 7.5, 1000\n";
  auto m = parse_g1000_csv(text, "log.csv");
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_EQ(m->altitude_reference, core::AltitudeReference::kMsl);
  EXPECT_NEAR(m->nav[0].position.alt_m, 304.8, 1e-9);
  EXPECT_TRUE(m->attitude.empty());
}

TEST(G1000Import, MalformedInputsGiveErrorsOrWarningsWithLines) {
  auto missing = parse_g1000_csv("Lcl Date, Lcl Time, Latitude\n", "log.csv");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("log.csv:1:"), std::string::npos);
  EXPECT_NE(missing.error().message.find("'UTCOfst'"), std::string::npos);

  const std::string text =
      std::string(kHeader) +
      "2022-08-25, 14:00:00, +00:00, 46.5, 7.5, 1, 1, 0, 0, 10, 3, 100, 90, 0, 3D\n"
      "2022-08-25, 14:00:01, +00:00, forty, 7.5, 1, 1, 0, 0, 10, 3, 100, 90, 0, 3D\n"
      "2022-08-25, 25:00:02, +00:00, 46.5, 7.5, 1, 1, 0, 0, 10, 3, 100, 90, 0, 3D\n"
      "2022-08-25, 13:59:00, +00:00, 46.5, 7.5, 1, 1, 0, 0, 10, 3, 100, 90, 0, 3D\n"
      "2022-08-25, 14:00:03, +00:00, 46.5, 7.5, 1, 1, nan, 0, 10, 3, 100, 90, 0, 3D\n"
      "2022-08-25, 14:00:04, +00:00, 46.5, 7.5, 1, 1, 0, 0, 10, 3, 100, 90, 0, 3D\n"
      "2022-08-25, 14:00:05, +00:00, 46.5";
  auto m = parse_g1000_csv(text, "log.csv");
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_EQ(m->nav.size(), 3u);  // 14:00:00, 14:00:03 (nav ok, attitude NaN), 14:00:04
  EXPECT_EQ(m->attitude.size(), 2u);
  EXPECT_EQ(m->rows_rejected, 4);
  auto has = [&](int line, const std::string& needle) {
    for (const auto& w : m->warnings) {
      if (w.line == line && w.message.find(needle) != std::string::npos) return true;
    }
    return false;
  };
  EXPECT_TRUE(has(5, "'Latitude'"));
  EXPECT_TRUE(has(6, "bad time"));
  EXPECT_TRUE(has(7, "not after"));
  EXPECT_TRUE(has(8, "'Pitch'"));
  EXPECT_TRUE(has(10, "cut short"));
  EXPECT_FALSE(parse_g1000_csv(std::string(kHeader), "log.csv"));  // no usable rows
  EXPECT_FALSE(parse_g1000_csv("", "log.csv"));
}

}  // namespace
}  // namespace aotrack::capture
