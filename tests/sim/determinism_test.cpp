// A short, small-resolution scenario rendered end to end: the sequence is complete, and the same
// scenario and seed give byte-identical files whatever the thread count; another seed differs.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "sim/scenario_yaml.h"
#include "sim/simulation.h"

namespace aotrack::sim {
namespace {

namespace fs = std::filesystem;

const char* kScenario = R"(name: tiny
seed: 5
duration_s: 0.3
frame_rate_hz: 10
start_utc: 2022-08-25T16:45:00Z
start: {lat_deg: 47.0, lon_deg: 7.8, alt_m: 2300}
ownship:
  speed_mps: 60
  heading_deg: 243
  manoeuvres:
    - {type: heading_change, at_s: 0.1, delta_deg: 4}
intruders:
  - {id: A, geometry: crossing, bearing_deg: 30, elevation_deg: 1, t_cpa_s: 10, miss_distance_m: 50}
environment:
  clouds: {cover: 0.4, base_alt_m: 3000}
  flare: {strength: 1.5}
sensor_errors:
  imu: {attitude_noise_deg: 0.2, delay_s: 0.02}
output: {sky_mask: true}
)";

std::map<std::string, std::string> read_tree(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    std::ifstream f(e.path(), std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    files[fs::relative(e.path(), dir).string()] = ss.str();
  }
  return files;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path p = fs::path(::testing::TempDir()) / ("aotrack_sim_" + name);
  fs::remove_all(p);
  return p;
}

SimOptions small() {
  SimOptions o;
  o.width = 160;
  o.height = 120;
  return o;
}

TEST(Simulation, WritesACompleteSequence) {
  auto s = parse_scenario_yaml(kScenario, "tiny.yaml", ".");
  ASSERT_TRUE(s.ok()) << s.error().message;
  const fs::path out = fresh_dir("complete");
  auto r = run_simulation(*s, out, small(), nullptr);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->frames, 4);
  EXPECT_EQ(r->cameras, 2);
  for (const char* f : {"sequence.yaml", "nav.csv", "attitude.csv", "truth/ownship.csv",
                        "truth/intruders.csv", "truth/flare.csv", "truth/flare_ghosts.csv",
                        "truth/visibility.csv", "frames/left/000000.png", "frames/right/000003.png",
                        "frames/left/timestamps.csv", "truth/sky_mask/right/000002.png"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
}

TEST(Simulation, SameSeedSameBytesAnyThreadCount) {
  auto s = parse_scenario_yaml(kScenario, "tiny.yaml", ".");
  ASSERT_TRUE(s.ok()) << s.error().message;
  const fs::path a = fresh_dir("det_a");
  const fs::path b = fresh_dir("det_b");
  ASSERT_TRUE(run_simulation(*s, a, small(), nullptr).ok());
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    ASSERT_TRUE(run_simulation(*s, b, small(), nullptr).ok());
  }
  const auto fa = read_tree(a);
  const auto fb = read_tree(b);
  ASSERT_EQ(fa.size(), fb.size());
  ASSERT_GT(fa.size(), 20u);
  for (const auto& [name, bytes] : fa) {
    ASSERT_TRUE(fb.count(name)) << name;
    EXPECT_TRUE(bytes == fb.at(name)) << name << " differs";
  }
}

TEST(Simulation, OtherSeedOtherNoise) {
  auto s = parse_scenario_yaml(kScenario, "tiny.yaml", ".");
  ASSERT_TRUE(s.ok()) << s.error().message;
  const fs::path a = fresh_dir("seed_a");
  const fs::path b = fresh_dir("seed_b");
  SimOptions o = small();
  o.duration_s = 0.05;
  ASSERT_TRUE(run_simulation(*s, a, o, nullptr).ok());
  o.seed = 6;
  ASSERT_TRUE(run_simulation(*s, b, o, nullptr).ok());
  EXPECT_NE(read_tree(a).at("frames/left/000000.png"), read_tree(b).at("frames/left/000000.png"));
  EXPECT_NE(read_tree(a).at("attitude.csv"), read_tree(b).at("attitude.csv"));
}

TEST(Simulation, OptionsAreChecked) {
  auto s = parse_scenario_yaml(kScenario, "tiny.yaml", ".");
  ASSERT_TRUE(s.ok());
  SimOptions o = small();
  o.camera = "nose";
  auto r = run_simulation(*s, fresh_dir("badcam"), o, nullptr);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("left"), std::string::npos) << r.error().message;
  o.camera = "right";
  auto ok = run_simulation(*s, fresh_dir("onecam"), o, nullptr);
  ASSERT_TRUE(ok.ok()) << ok.error().message;
  EXPECT_EQ(ok->cameras, 1);
}

}  // namespace
}  // namespace aotrack::sim
