// `aotrack horizon` and `aotrack skymask` run as a user would: output against the library,
// the ellipsoid fallback, and errors for missing, corrupt or bad input (exit 1 / 2, no crash).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "sequence/frame_image.h"
#include "tests/app/run_command.h"
#include "tests/terrain/dem_fixtures.h"

namespace aotrack {
namespace {

using test::run_command;

const std::string kBin = AOTRACK_BINARY;

std::string flat_dem(const std::string& name) {
  const auto dir = test::temp_dir(name);
  const std::string path = (dir / "flat.tif").string();
  test::write_geographic_dem(path, 45.0, 46.0, 7.0, 8.0, 0.005,
                             [](double lat, double) { return lat > 45.7 ? 2000.0 : 0.0; });
  return path;
}

TEST(HorizonCli, PrintsOneEntryPerAzimuth) {
  const std::string dem = flat_dem("h");
  const auto r = run_command(kBin + " horizon --dtm " + dem +
                             " --lat 45.3 --lon 7.5 --alt 500 --step-deg 10 --max-range-km 60");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.size(), 36u);
  EXPECT_DOUBLE_EQ(j[9].at("azimuth_deg").get<double>(), 90.0);
  // North: the 2000 m plateau from 45.7 N, 44 km away: elevation atan((2000 - 500) / 44 km)
  // minus the earth's curvature, about 1.76 deg.
  EXPECT_NEAR(j[0].at("elevation_deg").get<double>(), 1.76, 0.1);
  EXPECT_GT(j[0].at("distance_m").get<double>(), 40e3);
  // South: the DEM ends 33 km away; the sea-level plain there lies below the horizontal.
  EXPECT_LT(j[18].at("elevation_deg").get<double>(), 0.0);
  EXPECT_EQ(j[18].at("coverage").get<std::string>(), "outside");
  EXPECT_EQ(j[0].at("coverage").get<std::string>(), "inside");
}

TEST(HorizonCli, ErrorsAreReportedNotCrashed) {
  auto r = run_command(kBin + " horizon --dtm /nonexistent.tif --lat 45 --lon 7 --alt 100");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--dtm"), std::string::npos) << r.err;
  const auto dir = test::temp_dir("corrupt");
  {
    std::ofstream f(dir / "x.dt1");
    f << "definitely not DTED";
  }
  r = run_command(kBin + " horizon --dtm " + (dir / "x.dt1").string() +
                  " --lat 45 --lon 7 --alt 100");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("x.dt1"), std::string::npos) << r.err;
  r = run_command(kBin + " horizon --dtm " + flat_dem("e") + " --lat 95 --lon 7 --alt 100");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--lat"), std::string::npos) << r.err;
  // Out of coverage is not an error: every entry says so.
  r = run_command(kBin + " horizon --dtm " + flat_dem("o") +
                  " --lat 10 --lon 7 --alt 100 --step-deg 45");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const auto& e : nlohmann::json::parse(r.out)) {
    EXPECT_TRUE(e.at("elevation_deg").is_null());
    EXPECT_EQ(e.at("coverage").get<std::string>(), "outside");
  }
}

TEST(SkyMaskCli, WritesTheMaskFromAPinholeOrACameraFile) {
  const std::string dem = flat_dem("m");
  const auto dir = test::temp_dir("mask");
  const std::string out = (dir / "mask.png").string();
  auto r = run_command(kBin + " skymask --dtm " + dem +
                       " --hfov-deg 60 --width 320 --height 240 --lat 45.3 --lon 7.5 --alt 500 "
                       "--roll 0 --pitch 0 --yaw 0 --out " +
                       out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("horizon_source").get<std::string>(), "dtm");
  auto m = sequence::read_frame_image(out);
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_EQ(m->cols, 320);
  EXPECT_EQ(m->rows, 240);
  // Looking north at the plateau (1.76 deg up): the top row is sky, the bottom terrain.
  EXPECT_EQ(m->at<std::uint8_t>(0, 160), 255);
  EXPECT_EQ(m->at<std::uint8_t>(239, 160), 0);
  EXPECT_NEAR(j.at("sky_fraction").get<double>() + j.at("margin_fraction").get<double>() +
                  j.at("terrain_fraction").get<double>(),
              1.0, 1e-9);

  // Without a DTM: the ellipsoid's horizon, and the output says so.
  r = run_command(kBin +
                  " skymask --hfov-deg 60 --width 320 --height 240 --lat 45.3 --lon 7.5 "
                  "--alt 500 --roll 0 --pitch 0 --yaw 0 --out " +
                  out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out).at("horizon_source").get<std::string>(), "ellipsoid");

  // The shipped 8 MP camera file.
  const std::string cam = std::string(AOTRACK_SOURCE_DIR) + "/config/cameras/nose_pod_8mp.yaml";
  r = run_command(kBin + " skymask --dtm " + dem + " --camera " + cam +
                  " --lat 45.3 --lon 7.5 --alt 500 --roll 10 --pitch 2 --yaw 20 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("width").get<int>(), 3296);
  EXPECT_EQ(j.at("height").get<int>(), 2472);
}

TEST(SkyMaskCli, UsageErrorsNameTheArgument) {
  auto r = run_command(kBin +
                       " skymask --lat 45 --lon 7 --alt 100 --roll 0 --pitch 0 --yaw 0 "
                       "--out /tmp/x.png");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--camera"), std::string::npos) << r.err;
  r = run_command(kBin +
                  " skymask --hfov-deg 60 --lat 45 --lon 7 --alt 100 --roll 0 --pitch 0 "
                  "--yaw 0 --out /tmp/x.png");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--width"), std::string::npos) << r.err;
  const auto dir = test::temp_dir("badcam");
  {
    std::ofstream f(dir / "cam.yaml");
    f << "id: x\nintrinsics: {width: -3}\n";
  }
  r = run_command(kBin + " skymask --camera " + (dir / "cam.yaml").string() +
                  " --lat 45 --lon 7 --alt 100 --roll 0 --pitch 0 --yaw 0 --out /tmp/x.png");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("cam.yaml"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace aotrack
