// Scenario files: the shipped library loads; errors name file, line, key and range; unknown keys
// are rejected.
#include "sim/scenario_yaml.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/angles.h"

namespace aotrack::sim {
namespace {

const char* kMinimal = R"(name: t
start_utc: 2022-08-25T16:45:00Z
start: {lat_deg: 47, lon_deg: 8, alt_m: 1500}
)";

TEST(ScenarioYaml, MinimalGetsDefaults) {
  auto s = parse_scenario_yaml(kMinimal, "t.yaml", ".");
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s->name, "t");
  ASSERT_EQ(s->cameras.size(), 2u);  // the nose pod
  EXPECT_EQ(s->cameras[0].intrinsics.width, 3296);
  EXPECT_EQ(s->cameras[0].intrinsics.height, 2472);
  EXPECT_NEAR(core::rad2deg(s->cameras[1].mount.yaw), 25.0, 1e-12);
  EXPECT_NEAR(core::rad2deg(s->start.lat_rad), 47.0, 1e-12);
}

TEST(ScenarioYaml, FullIntruderAndManoeuvres) {
  const std::string text = std::string(kMinimal) + R"(ownship:
  speed_mps: 55
  heading_deg: 90
  manoeuvres:
    - {type: heading_change, at_s: 3, delta_deg: -5}
    - {type: turn, at_s: 5, rate_deg_s: 3, duration_s: 10}
    - {type: climb, at_s: 6, vs_mps: 2, duration_s: 4}
intruders:
  - {id: X, geometry: crossing, bearing_deg: 40, t_cpa_s: 20, miss_distance_m: 50, shape: glider, appearance: bright}
environment:
  flare:
    ghosts:
      - {magnification: -0.4, radius_frac: 0.01, blades: 6, intensity: 0.1}
sensor: {bits: 16}
)";
  auto s = parse_scenario_yaml(text, "t.yaml", ".");
  ASSERT_TRUE(s.ok()) << s.error().message;
  ASSERT_EQ(s->ownship.manoeuvres.size(), 3u);
  EXPECT_EQ(s->ownship.manoeuvres[1].kind, Manoeuvre::Kind::kTurn);
  EXPECT_NEAR(s->ownship.manoeuvres[0].delta_rad, core::deg2rad(-5), 1e-12);
  ASSERT_EQ(s->intruders.size(), 1u);
  EXPECT_EQ(s->intruders[0].geometry, Intruder::Geometry::kCrossing);
  EXPECT_EQ(s->intruders[0].shape, Intruder::Shape::kGlider);
  EXPECT_EQ(s->intruders[0].appearance, Intruder::Appearance::kBright);
  ASSERT_EQ(s->environment.flare.ghosts.size(), 1u);
  EXPECT_EQ(s->sensor.bits, 16);
}

TEST(ScenarioYaml, UnknownKeyIsRejectedWithLine) {
  const std::string text = std::string(kMinimal) + "environment:\n  hazee: 3\n";
  auto s = parse_scenario_yaml(text, "bad.yaml", ".");
  ASSERT_FALSE(s.ok());
  const std::string& m = s.error().message;
  EXPECT_NE(m.find("bad.yaml:"), std::string::npos) << m;
  EXPECT_NE(m.find("hazee"), std::string::npos) << m;
}

TEST(ScenarioYaml, OutOfRangeNamesKeyLineAndRange) {
  const std::string text = std::string(kMinimal) + "ownship:\n  speed_mps: 5000\n";
  auto s = parse_scenario_yaml(text, "bad.yaml", ".");
  ASSERT_FALSE(s.ok());
  const std::string& m = s.error().message;
  EXPECT_NE(m.find("bad.yaml:5"), std::string::npos) << m;
  EXPECT_NE(m.find("ownship.speed_mps"), std::string::npos) << m;
  EXPECT_NE(m.find("400"), std::string::npos) << m;
}

TEST(ScenarioYaml, BadChoiceListsAllowed) {
  const std::string text = std::string(kMinimal) + "intruders:\n  - {id: A, geometry: sideways}\n";
  auto s = parse_scenario_yaml(text, "bad.yaml", ".");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("head_on"), std::string::npos) << s.error().message;
  EXPECT_NE(s.error().message.find("intruders[0].geometry"), std::string::npos);
}

TEST(ScenarioYaml, MissingStartIsAnError) {
  auto s = parse_scenario_yaml("name: x\nstart_utc: 2022-08-25T16:45:00Z\n", "x.yaml", ".");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("start"), std::string::npos);
}

TEST(ScenarioYaml, EveryShippedScenarioLoads) {
  const std::filesystem::path dir = std::filesystem::path(AOTRACK_SOURCE_DIR) / "config/scenarios";
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".yaml") continue;
    auto s = load_scenario_yaml(e.path());
    EXPECT_TRUE(s.ok()) << e.path() << ": " << (s.ok() ? "" : s.error().message);
    ++n;
  }
  EXPECT_GE(n, 12);  // A-K (no J, as in the paper), L, M and the G1000 flight
}

}  // namespace
}  // namespace aotrack::sim
