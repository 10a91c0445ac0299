// The detectors scored against the simulator's truth (`aotrack eval detections`): a head-on
// intruder against the sky from 4.6 km to 0.5 km, the low sun ahead with heavy flares, a few
// cumulus (tests/data/scenarios/detection_range_flares.yaml, rendered at 1024x768 in the test).
// It checks the evaluation end to end and the properties the detectors must keep: the intruder
// is found at short range, less often far out, and the flare filter removes detections on
// flares without losing the intruder.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/app/run_command.h"

namespace aotrack {
namespace {

namespace fs = std::filesystem;
using test::run_command;

const std::string kBin = AOTRACK_BINARY;
const fs::path kSrc = AOTRACK_SOURCE_DIR;

double rate(const nlohmann::json& bin, const char* detector) {
  const auto n = bin.at("visible").get<double>();
  return n > 0 ? bin.at(detector).get<double>() / n : 0.0;
}

TEST(DetectionRate, AgainstRangeAndFlaresWithTheFlareFilterOffAndOn) {
  const fs::path dir =
      fs::path(::testing::TempDir()) / ("aotrack_detrate_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const auto sim = run_command(
      kBin + " sim " + (kSrc / "tests/data/scenarios/detection_range_flares.yaml").string() +
      " --out " + (dir / "seq").string() + " --size 1024x768 --camera right --quiet --overwrite");
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const fs::path json = dir / "detections.json";
  const auto ev = run_command(kBin + " eval detections --sequence " + (dir / "seq").string() +
                              " --json " + json.string() + " --quiet");
  ASSERT_EQ(ev.exit_code, 0) << ev.err;
  std::printf("%s\n", ev.out.c_str());
  EXPECT_NE(ev.out.find("| 0–1000 |"), std::string::npos) << ev.out;

  std::ifstream in(json);
  const auto j = nlohmann::json::parse(in);
  ASSERT_EQ(j.size(), 2u);
  const auto& off = j[0];
  const auto& on = j[1];
  ASSERT_FALSE(off.at("lens_flare_filter").get<bool>());
  ASSERT_TRUE(on.at("lens_flare_filter").get<bool>());
  EXPECT_EQ(off.at("camera_frames"), 73);  // 36 s at 2 Hz, both ends
  EXPECT_GT(on.at("ghosts_in_view").get<int>(), 73);

  const auto& bins_on = on.at("range_bins");
  const auto& bins_off = off.at("range_bins");
  ASSERT_EQ(bins_on.size(), bins_off.size());
  // Nearest bin (0-1 km) against the farthest populated one (4-5 km at this resolution).
  EXPECT_GE(rate(bins_on[0], "either"), 0.6);
  EXPECT_LE(rate(bins_on[4], "either"), rate(bins_on[0], "either"));
  int visible = 0;
  for (std::size_t b = 0; b < bins_on.size(); ++b) {
    visible += bins_on[b].at("visible").get<int>();
    // The flare filter must not cost the intruder detections.
    EXPECT_GE(bins_on[b].at("either").get<int>(), bins_off[b].at("either").get<int>()) << b;
  }
  EXPECT_EQ(visible, 73);  // in view of the right camera throughout

  // Detections on the true ghosts: fewer with the flare filter, for both detectors.
  const auto& f_off = off.at("false_detections");
  const auto& f_on = on.at("false_detections");
  EXPECT_GT(f_off.at("morphological").at("on_flare").get<int>() +
                f_off.at("differencing").at("on_flare").get<int>(),
            0);
  EXPECT_LT(f_on.at("morphological").at("on_flare").get<int>(),
            f_off.at("morphological").at("on_flare").get<int>());
  EXPECT_LT(f_on.at("differencing").at("on_flare").get<int>(),
            f_off.at("differencing").at("on_flare").get<int>());
  fs::remove_all(dir);
}

TEST(DetectionRate, ASequenceWithoutVisibilityTruthIsAnErrorNamingIt) {
  const fs::path dir =
      fs::path(::testing::TempDir()) / ("aotrack_detrate_bad_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const auto sim = run_command(
      kBin + " sim " + (kSrc / "tests/data/scenarios/short_headon.yaml").string() + " --out " +
      (dir / "seq").string() + " --size 160x120 --duration 0.5 --camera left --quiet --overwrite");
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  fs::remove(dir / "seq/truth/visibility.csv");
  const auto ev =
      run_command(kBin + " eval detections --sequence " + (dir / "seq").string() + " --quiet");
  EXPECT_EQ(ev.exit_code, 1);
  EXPECT_NE(ev.err.find("visibility"), std::string::npos) << ev.err;
  EXPECT_NE(ev.err.find((dir / "seq").string()), std::string::npos) << ev.err;

  const auto bad = run_command(kBin + " eval detections --sequence " + (dir / "seq").string() +
                               " --range-edges 0,2000,1000");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("range_edges_m"), std::string::npos) << bad.err;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace aotrack
