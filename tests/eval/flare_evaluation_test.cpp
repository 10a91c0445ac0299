// The lens flare evaluation end to end on a tiny simulated flight (6 frames, 640x480, sun in the
// right camera), and its statistics.
#include "eval/flare_evaluation.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "sim/scenario_yaml.h"
#include "sim/simulation.h"

namespace aotrack::eval {
namespace {

namespace fs = std::filesystem;

TEST(FlareEvaluation, QuantilesInterpolateBetweenOrderStatistics) {
  const ErrorStats s = error_stats({4, 0, 2, 1, 3});
  EXPECT_EQ(s.n, 5);
  EXPECT_DOUBLE_EQ(s.median, 2.0);
  EXPECT_DOUBLE_EQ(s.q25, 1.0);
  EXPECT_DOUBLE_EQ(s.q75, 3.0);
  EXPECT_DOUBLE_EQ(s.q95, 3.8);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
  EXPECT_EQ(error_stats({}).n, 0);
}

TEST(FlareEvaluation, ValidatesItsOptions) {
  FlareEvalOptions o;
  EXPECT_FALSE(o.validate().empty());  // no sequence, no output folder
  o.sequences = {"x"};
  o.out_dir = "y";
  EXPECT_TRUE(o.validate().empty());
  o.widths_px = {1.0};
  EXPECT_FALSE(o.validate().empty());
}

TEST(FlareEvaluation, RunsOnASimulatedFlightAndWritesTheFigures) {
  const std::string yaml = R"(name: flare_eval_tiny
seed: 7
duration_s: 3
frame_rate_hz: 2
start_utc: 2022-08-25T17:05:00Z
start: {lat_deg: 46.95, lon_deg: 7.70, alt_m: 2300}
ownship: {speed_mps: 60, heading_deg: 248}
environment:
  ground_alt_m: 450
  clouds: {cover: 0.0, base_alt_m: 3500}
  flare: {strength: 2.0}
)";
  auto scenario = sim::parse_scenario_yaml(yaml, "tiny.yaml", fs::current_path());
  ASSERT_TRUE(scenario.ok()) << scenario.error().message;
  const fs::path root = fs::path(::testing::TempDir()) / "aotrack_flare_eval_test";
  fs::remove_all(root);
  sim::SimOptions so;
  so.width = 640;
  so.height = 480;
  so.camera = "right";
  auto sim = sim::run_simulation(*scenario, root / "seq", so, {});
  ASSERT_TRUE(sim.ok()) << sim.error().message;

  FlareEvalOptions o;
  o.sequences = {root / "seq"};
  o.out_dir = root / "out";
  o.min_ghosts = 1;
  o.max_frames = 0;
  o.widths_px = {60, 120};
  o.time_offsets_min = {0, 30};
  o.date_offsets_days = {0};
  o.position_offsets_km = {0};
  o.altitude_offsets_m = {0};
  o.attitude_offsets_deg = {-6, 0, 6};
  auto r = run_flare_evaluation(o);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_GT(r->frames, 0);
  EXPECT_EQ(r->sun.n, r->frames);
  EXPECT_EQ(r->image.n, r->frames);
  ASSERT_EQ(r->sweeps.size(), 9u);
  // A 6 deg roll error moves the prediction by degrees; no offset leaves it where the measured
  // meta puts it.
  for (const auto& s : r->sweeps) {
    if (s.name != "roll") continue;
    ASSERT_EQ(s.points.size(), 3u);
    EXPECT_GT(s.points[0].initial.median, s.points[1].initial.median + 2.0);
    EXPECT_GT(s.points[2].initial.median, s.points[1].initial.median + 2.0);
  }
  EXPECT_GE(r->sequential_frames, r->frames);  // every frame of the one camera
  for (const char* f : {"flare_eval.md", "flare_eval.json", "fig8_width.png", "fig9_methods.png",
                        "fig10_time.png", "fig11_roll.png", "fig11_yaw.png"}) {
    EXPECT_TRUE(fs::exists(root / "out" / f)) << f;
  }
  EXPECT_NE(r->markdown.find("## Targets"), std::string::npos);
}

}  // namespace
}  // namespace aotrack::eval
