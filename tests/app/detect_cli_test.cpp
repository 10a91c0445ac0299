// `aotrack detect` run as a user would: on a synthetic frame (sky over textured ground, one small
// dark aircraft in the sky) with and without the frame's meta, with the real Swiss DEM for the
// sky region, with a previous frame for the differencing detector, and on bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "tests/app/run_command.h"

namespace aotrack {
namespace {

using test::run_command;

const std::string kBin = AOTRACK_BINARY;
const std::string kDem =
    std::string(AOTRACK_SHARED_DATA_DIR) + "/dem/switzerland_elev_1km_robinson.tif";

constexpr int kW = 1024, kH = 768;
// 60° horizontal field of view at 1000 m: the ellipsoid's horizon dips ~1.0°, ~15.5 px below the
// centre row, so the ground is drawn from row 400.
constexpr int kGroundRow = 400;
const std::string kMeta =
    " --hfov-deg 60 --utc 2022-08-25T12:00:00Z --lat 46.68 --lon 7.86 --alt 1000 --roll 0 "
    "--pitch 0 --yaw 180";

// A sky gradient over textured ground, with a 6x3 px dark aircraft at (ax, ay).
std::string write_frame(const std::string& name, double ax, double ay) {
  cv::Mat img(kH, kW, CV_8UC1);
  for (int r = 0; r < kH; ++r) {
    img.row(r).setTo(r < kGroundRow ? 200 - r / 8 : 95);
  }
  cv::RNG rng(7);
  cv::Mat ground = img.rowRange(kGroundRow, kH);
  cv::Mat tex(ground.size(), CV_16SC1);
  rng.fill(tex, cv::RNG::NORMAL, 0, 18);
  cv::Mat g16;
  ground.convertTo(g16, CV_16SC1);
  cv::Mat sum = g16 + tex;
  sum.convertTo(ground, CV_8UC1);
  cv::Mat sky_noise(kGroundRow, kW, CV_16SC1);
  rng.fill(sky_noise, cv::RNG::NORMAL, 0, 1.5);
  cv::Mat s16;
  img.rowRange(0, kGroundRow).convertTo(s16, CV_16SC1);
  cv::Mat s2 = s16 + sky_noise;
  s2.convertTo(img.rowRange(0, kGroundRow), CV_8UC1);
  cv::ellipse(img, cv::Point(static_cast<int>(ax), static_cast<int>(ay)), cv::Size(3, 1), 0, 0, 360,
              cv::Scalar(120), cv::FILLED, cv::LINE_AA);
  const std::string path = ::testing::TempDir() + name;
  EXPECT_TRUE(cv::imwrite(path, img));
  return path;
}

bool has_detection_near(const nlohmann::json& j, double x, double y, const std::string& detector) {
  for (const auto& d : j.at("detections")) {
    if (!detector.empty() && d.at("detector") != detector) continue;
    if (std::hypot(d.at("x").get<double>() - x, d.at("y").get<double>() - y) < 3.0) return true;
  }
  return false;
}

TEST(DetectCli, WithoutMetaUsesTheImageForTheFlareDirectionAndTheSky) {
  const std::string png = write_frame("aotrack_detect_cli_a.png", 600, 200);
  const std::string overlay = ::testing::TempDir() + "aotrack_detect_cli_overlay.png";
  std::filesystem::remove(overlay);
  const auto r = run_command(kBin + " detect --image " + png + " --hfov-deg 60 --overlay " +
                             overlay + " --overlay-width 512");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("flare").at("method"), "image");
  EXPECT_EQ(j.at("horizon").at("method"), "image");
  EXPECT_TRUE(j.at("differencing").is_null());
  EXPECT_TRUE(has_detection_near(j, 600, 200, "morphological")) << r.out;
  // The image-only horizon keeps the textured ground out of the search.
  EXPECT_NEAR(j.at("sky_fraction").get<double>(), static_cast<double>(kGroundRow) / kH, 0.06);
  EXPECT_LE(j.at("detections").size(), 2u) << r.out;
  const cv::Mat o = cv::imread(overlay, cv::IMREAD_COLOR);
  ASSERT_FALSE(o.empty());
  EXPECT_EQ(o.cols, 512);
}

TEST(DetectCli, WithMetaUsesTheSunAndTheEllipsoidHorizon) {
  const std::string png = write_frame("aotrack_detect_cli_b.png", 600, 200);
  const auto r = run_command(kBin + " detect --image " + png + kMeta);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("flare").at("method"), "sun");
  EXPECT_EQ(j.at("horizon").at("method"), "ellipsoid");
  // Sky above the dipped horizon (row ~399.5) less the margin band.
  const double sky = j.at("horizon").at("sky_fraction").get<double>();
  EXPECT_GT(sky, 0.45);
  EXPECT_LT(sky, static_cast<double>(kGroundRow + 2) / kH);
  EXPECT_TRUE(has_detection_near(j, 600, 200, "morphological")) << r.out;
  EXPECT_LE(j.at("detections").size(), 2u) << r.out;
}

TEST(DetectCli, TheDtmRaisesTheHorizonInTheAlps) {
  if (!std::filesystem::exists(kDem)) GTEST_SKIP() << kDem << " not present";
  const std::string png = write_frame("aotrack_detect_cli_c.png", 600, 200);
  const auto flat = run_command(kBin + " detect --image " + png + kMeta);
  const auto alps = run_command(kBin + " detect --image " + png + kMeta + " --dtm " + kDem);
  ASSERT_EQ(flat.exit_code, 0) << flat.err;
  ASSERT_EQ(alps.exit_code, 0) << alps.err;
  const auto jf = nlohmann::json::parse(flat.out);
  const auto ja = nlohmann::json::parse(alps.out);
  EXPECT_EQ(ja.at("horizon").at("method"), "dtm");
  // Looking south from Interlaken at 1000 m, the Jungfrau massif stands several degrees above
  // the ellipsoid's horizon: less sky.
  EXPECT_LT(ja.at("horizon").at("sky_fraction").get<double>(),
            jf.at("horizon").at("sky_fraction").get<double>() - 0.05);
}

TEST(DetectCli, RunsTheDifferencingDetectorWithAPreviousFrame) {
  const std::string prev = write_frame("aotrack_detect_cli_prev.png", 560, 200);
  const std::string cur = write_frame("aotrack_detect_cli_cur.png", 600, 200);
  const auto r = run_command(kBin + " detect --image " + cur + " --previous " + prev + kMeta);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.at("differencing").is_object()) << r.out;
  EXPECT_TRUE(has_detection_near(j, 600, 200, "differencing")) << r.out;
}

TEST(DetectCli, BadInputIsNamed) {
  const std::string png = write_frame("aotrack_detect_cli_d.png", 600, 200);
  auto r = run_command(kBin + " detect --image /nonexistent/frame.png");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/nonexistent/frame.png"), std::string::npos) << r.err;

  r = run_command(kBin + " detect --image " + png + " --utc 2022-08-25T12:00:00Z --lat 46");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("give all or none"), std::string::npos) << r.err;

  r = run_command(kBin + " detect --image " + png + " --dtm " + png);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--dtm needs the frame's meta"), std::string::npos) << r.err;

  const std::string not_a_dem = ::testing::TempDir() + "aotrack_detect_cli_not_a_dem.tif";
  std::ofstream(not_a_dem) << "not a raster\n";
  r = run_command(kBin + " detect --image " + png + kMeta + " --dtm " + not_a_dem);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--dtm"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(not_a_dem), std::string::npos) << r.err;

  cv::Mat small(100, 100, CV_8UC1, cv::Scalar(128));
  const std::string small_png = ::testing::TempDir() + "aotrack_detect_cli_small.png";
  ASSERT_TRUE(cv::imwrite(small_png, small));
  r = run_command(kBin + " detect --image " + png + " --previous " + small_png);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--previous"), std::string::npos) << r.err;

  r = run_command(kBin + " detect --image " + png +
                  " --utc yesterday --lat 46 --lon 7 --alt 0 "
                  "--roll 0 --pitch 0 --yaw 0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--utc"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace aotrack
