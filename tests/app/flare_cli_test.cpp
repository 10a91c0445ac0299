// `aotrack flare` run as a user would: on a synthetic frame with a known line (written to a
// temporary PNG), with and without meta, on bad input, and on the real AOT frames.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/angles.h"
#include "tests/app/run_command.h"
#include "tests/flare/synthetic_flare_frame.h"

namespace aotrack {
namespace {

using test::run_command;

const std::string kBin = AOTRACK_BINARY;

// sun_in_frame: the sun's disk 600 px from the centre, else outside the frame (1200 px).
std::string synthetic_png(test::SyntheticScene& s, bool sun_in_frame = false) {
  s.width = 1648;
  s.height = 1236;
  s.alpha_rad = core::deg2rad(57.0);
  s.sun_distance_px = sun_in_frame ? 600 : 1200;
  s.sun_disk_radius_px = sun_in_frame ? 70 : 0;
  s.ghosts = test::ghost_chain(0.6);
  const std::string path = ::testing::TempDir() + "aotrack_flare_cli_synthetic.png";
  EXPECT_TRUE(cv::imwrite(path, test::render_scene(s)));
  return path;
}

// Without meta, ghosts need a light source in the frame: the same chain with the sun outside
// it is not searched (whatever lies on a line there is not taken for a ghost).
TEST(FlareCli, DeclaresNoFlareWithoutMetaWhenTheFrameShowsNoLightSource) {
  test::SyntheticScene s;
  const std::string png = synthetic_png(s, false);
  const auto r = run_command(kBin + " flare --image " + png + " --hfov-deg 60");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("method"), "image");
  EXPECT_FALSE(j.at("searched").get<bool>());
  EXPECT_TRUE(j.at("no_light_source").get<bool>());
  EXPECT_TRUE(j.at("flares").empty());
}

TEST(FlareCli, FindsTheLineOfASyntheticFrameWithoutMeta) {
  test::SyntheticScene s;
  const std::string png = synthetic_png(s, true);
  const std::string mask = ::testing::TempDir() + "aotrack_flare_cli_mask.png";
  const std::string overlay = ::testing::TempDir() + "aotrack_flare_cli_overlay.png";
  std::filesystem::remove(mask);
  std::filesystem::remove(overlay);
  const auto r = run_command(kBin + " flare --image " + png + " --hfov-deg 60 --mask " + mask +
                             " --overlay " + overlay + " --overlay-width 400");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("method"), "sun_in_frame");
  EXPECT_FALSE(j.at("no_light_source").get<bool>());
  EXPECT_NEAR(j.at("alpha_deg").get<double>(), 57.0, 0.5);
  EXPECT_TRUE(j.at("converged").get<bool>());
  EXPECT_GE(j.at("iterations").get<int>(), 1);
  EXPECT_GE(j.at("time_ms").get<double>(), 0.0);
  std::size_t in_image = 0;
  for (const auto& g : s.ghosts) {
    const Eigen::Vector2d p = s.ghost_px(g);
    in_image += p.x() >= 0 && p.y() >= 0 && p.x() < s.width && p.y() < s.height ? 1 : 0;
  }
  ASSERT_GE(in_image, 4u);
  ASSERT_EQ(j.at("flares").size(), in_image);
  for (const auto& f : j.at("flares")) {
    EXPECT_TRUE(f.contains("x") && f.contains("y") && f.contains("radius"));
    EXPECT_GE(f.at("mask_radius").get<double>(), f.at("radius").get<double>());
  }
  const cv::Mat m = cv::imread(mask, cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(m.empty());
  EXPECT_EQ(m.cols, s.width);
  EXPECT_EQ(m.rows, s.height);
  const Eigen::Vector2d g = s.ghost_px(s.ghosts[0]);
  EXPECT_EQ(m.at<std::uint8_t>(static_cast<int>(g.y()), static_cast<int>(g.x())), 255);
  const cv::Mat o = cv::imread(overlay, cv::IMREAD_COLOR);
  ASSERT_FALSE(o.empty());
  EXPECT_EQ(o.cols, 400);
}

TEST(FlareCli, UsesTheSunWhenGivenTheMeta) {
  test::SyntheticScene s;
  const std::string png = synthetic_png(s);
  const std::string meta =
      " --utc 2022-08-25T14:45:00Z --lat 46.95 --lon 7.45 --alt 2286 "
      "--roll 3 --pitch 2 --yaw 245";
  const auto r = run_command(kBin + " flare --image " + png + " --hfov-deg 60" + meta);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("method"), "sun");
  // The initial alpha is the sun command's prediction for the same camera.
  const auto sun = run_command(kBin + " sun --width 1648 --height 1236 --hfov-deg 60" + meta);
  ASSERT_EQ(sun.exit_code, 0) << sun.err;
  const double predicted =
      nlohmann::json::parse(sun.out).at("flare_line").at("alpha_deg").get<double>();
  EXPECT_NEAR(j.at("alpha_initial_deg").get<double>(), predicted, 1e-6);
  EXPECT_NEAR(j.at("sun").at("alpha_predicted_deg").get<double>(), predicted, 1e-6);
}

TEST(FlareCli, BadInputIsAUsageErrorNamingTheArgument) {
  const auto missing = run_command(kBin + " flare --image /nonexistent/frame.png");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("--image"), std::string::npos) << missing.err;
  test::SyntheticScene s;
  const std::string png = synthetic_png(s);
  const auto partial = run_command(kBin + " flare --image " + png + " --utc 2022-08-25T14:45:00Z");
  EXPECT_EQ(partial.exit_code, 2);
  EXPECT_NE(partial.err.find("--roll"), std::string::npos) << partial.err;
  const auto badutc = run_command(kBin + " flare --image " + png +
                                  " --utc yesterday --lat 1 --lon 2 --alt 3 --roll 0 --pitch 0 "
                                  "--yaw 0");
  EXPECT_EQ(badutc.exit_code, 2);
  EXPECT_NE(badutc.err.find("--utc"), std::string::npos) << badutc.err;
  const auto badcam = run_command(kBin + " flare --image " + png + " --camera /nonexistent.yaml");
  EXPECT_EQ(badcam.exit_code, 2);
  EXPECT_NE(badcam.err.find("--camera"), std::string::npos) << badcam.err;
}

// The real AOT frames have no meta: the sun blob gives the line. The expected angles are those
// of the visible ghost chains, measured by hand on the frames (sun_heli_a: the sun at about
// (711, 354) and ghosts toward the lower right; sun_coast: the sun at the top edge and ghosts
// straight down); tolerances allow for the principal point, which is not the image centre.
TEST(FlareCli, FollowsTheGhostChainsOfRealAotFrames) {
  const std::filesystem::path dir = std::filesystem::path(AOTRACK_SHARED_DATA_DIR) / "aot";
  if (!std::filesystem::exists(dir / "sun_heli_a.png")) {
    GTEST_SKIP() << "AOT frames not found in " << dir;
  }
  struct Case {
    const char* name;
    double alpha_deg;
    double tol_deg;
  };
  for (const Case& c : {Case{"sun_heli_a", 126.0, 3.0}, Case{"sun_coast", 95.7, 2.0}}) {
    const auto r =
        run_command(kBin + " flare --image " + (dir / (std::string(c.name) + ".png")).string() +
                    " --hfov-deg 67.8");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j.at("method"), "sun_in_frame") << c.name;
    EXPECT_NEAR(j.at("alpha_deg").get<double>(), c.alpha_deg, c.tol_deg) << c.name;
    EXPECT_GE(j.at("flares").size(), 3u) << c.name;
  }
}

}  // namespace
}  // namespace aotrack
