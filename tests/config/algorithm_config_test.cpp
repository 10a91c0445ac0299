#include "config/algorithm_config.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "config/daemon_config.h"

namespace aotrack::config {
namespace {

const std::filesystem::path kSource(AOTRACK_SOURCE_DIR);

core::Result<AlgorithmConfig> parse(const std::string& yaml) {
  return parse_algorithm_config(yaml, "cfg.yaml");
}

std::string emitted(const AlgorithmConfig& c) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  emit_algorithm_sections(e, c);
  e << YAML::EndMap;
  return e.c_str();
}

TEST(AlgorithmConfig, AnEmptyFileGivesEveryDefault) {
  auto c = parse("");
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(emitted(*c), emitted(AlgorithmConfig{}));
  auto sections = parse("flare: {}\ndetectors: {}\nfusion: {}\ntracking: {}\n");
  ASSERT_TRUE(sections) << sections.error().message;
  EXPECT_EQ(emitted(*sections), emitted(AlgorithmConfig{}));
}

TEST(AlgorithmConfig, SetsNestedKeysOfEverySection) {
  auto c = parse(
      "flare:\n"
      "  window_width_px: 90\n"
      "  declare_unverified: true\n"
      "detectors:\n"
      "  morphological:\n"
      "    close_element: {shape: rect, width_px: 21, height_px: 9}\n"
      "    noise: {k_sigma: 7.5}\n"
      "  differencing:\n"
      "    registration: {method: gauss_newton, max_iterations: 30}\n"
      "    tolerance_px: 2\n"
      "fusion:\n"
      "  cluster_radius_px: 6\n"
      "tracking:\n"
      "  lifecycle: {confirm_m: 4, confirm_n: 6}\n"
      "  ground_filter: {enabled: false}\n");
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_DOUBLE_EQ(c->flare.window_width_px, 90.0);
  EXPECT_TRUE(c->flare.declare_unverified);
  const auto& m = c->detectors.morphological;
  EXPECT_EQ(m.close_element.shape, detectors::ElementShape::kRect);
  EXPECT_EQ(m.close_element.width_px, 21);
  EXPECT_EQ(m.close_element.height_px, 9);
  EXPECT_EQ(m.open_element.shape, detectors::ElementShape::kLinePair);  // untouched
  EXPECT_DOUBLE_EQ(m.noise.k_sigma, 7.5);
  EXPECT_EQ(m.noise.tile_px, detectors::TileNoiseParams{}.tile_px);
  EXPECT_EQ(c->detectors.differencing.registration.method, detectors::RefineMethod::kGaussNewton);
  EXPECT_EQ(c->detectors.differencing.registration.max_iterations, 30);
  EXPECT_EQ(c->detectors.differencing.tolerance_px, 2);
  EXPECT_DOUBLE_EQ(c->tracking.fusion.cluster_radius_px, 6.0);
  EXPECT_EQ(c->tracking.lifecycle.confirm_m, 4);
  EXPECT_EQ(c->tracking.lifecycle.confirm_n, 6);
  EXPECT_FALSE(c->tracking.ground_filter.enabled);
  EXPECT_TRUE(c->tracking.static_filter.enabled);
}

TEST(AlgorithmConfig, TheEffectiveConfigurationReadsBackToTheSameValues) {
  auto c = parse(
      "detectors: {morphological: {open_element: {shape: ellipse, width_px: 11, height_px: 11}}}\n"
      "tracking: {gating: {gate_chi2: 9.21}, history_hits: 40}\n"
      "flare: {cut_fit_weight: 0.3}\n");
  ASSERT_TRUE(c) << c.error().message;
  const std::string once = emitted(*c);
  EXPECT_NE(once.find("shape: ellipse"), std::string::npos) << once;
  EXPECT_NE(once.find("gate_chi2: 9.21"), std::string::npos) << once;
  auto again = parse(once);
  ASSERT_TRUE(again) << again.error().message << "\n" << once;
  EXPECT_EQ(emitted(*again), once);
}

TEST(AlgorithmConfig, ErrorsNameTheFileTheLineAndTheKey) {
  struct Case {
    std::string yaml;
    std::vector<std::string> must_contain;
  };
  const Case cases[] = {
      // a typo: unknown keys are errors, listing the allowed ones
      {"tracking:\n  lifecycle:\n    confirm_mm: 3\n",
       {"cfg.yaml:3", "tracking.lifecycle.confirm_mm", "confirm_m"}},
      {"flare:\n  windw_width_px: 3\n", {"cfg.yaml:2", "flare.windw_width_px"}},
      {"detectors:\n  morphologic: {}\n", {"cfg.yaml:2", "detectors.morphologic"}},
      // out of range (validate()), at the key's line
      {"flare:\n  threshold_offset: 2\n  window_width_px: 5000\n",
       {"cfg.yaml:3", "flare.window_width_px", "5000 outside [4, 2000]"}},
      {"fusion:\n  cluster_radius_px: -1\n", {"cfg.yaml:2", "fusion.cluster_radius_px"}},
      {"detectors:\n  morphological:\n    close_element: {width_px: 14}\n",
       {"cfg.yaml:3", "detectors.morphological.close_element"}},
      // a constraint between keys: the line of the key the message names
      {"tracking:\n  lifecycle:\n    confirm_n: 7\n    confirm_m: 9\n",
       {"cfg.yaml:4", "tracking.lifecycle.confirm_m", "must not exceed"}},
      // wrong types
      {"detectors:\n  differencing:\n    tolerance_px: wide\n",
       {"cfg.yaml:3", "detectors.differencing.tolerance_px", "expected an integer, got 'wide'"}},
      {"flare:\n  window_width_px: [1, 2]\n", {"cfg.yaml:2", "expected a number, got a list"}},
      {"tracking:\n  static_filter: {enabled: maybe}\n", {"tracking.static_filter.enabled"}},
      {"detectors:\n  differencing:\n    registration: {method: magic}\n",
       {"cfg.yaml:3", "detectors.differencing.registration.method", "phase_then_gauss_newton"}},
      {"tracking: 3\n", {"cfg.yaml:1", "tracking", "expected a mapping"}},
      // a key without a value is not silently the default
      {"flare:\n  window_width_px:\n  max_iterations: ~\n",
       {"cfg.yaml:2", "flare.window_width_px", "no value"}},
      {"detectors:\n  differencing:\n    tolerance_px: 3000000000\n",
       {"cfg.yaml:3", "expected an integer in [-2147483648, 2147483647]"}},
      {"something: 1\n", {"cfg.yaml:1", "something"}},
  };
  for (const Case& k : cases) {
    auto c = parse(k.yaml);
    ASSERT_FALSE(c) << k.yaml;
    for (const std::string& s : k.must_contain) {
      EXPECT_NE(c.error().message.find(s), std::string::npos)
          << "'" << s << "' not in: " << c.error().message << "\nfor:\n"
          << k.yaml;
    }
  }
}

TEST(AlgorithmConfig, TheDaemonConfigurationTakesTheSectionsAndPrintsThem) {
  const std::string yaml = "cameras:\n  - id: nose\n    file: " +
                           (kSource / "config/cameras/nose_pod_8mp.yaml").string() +
                           "\ntracking:\n  lifecycle: {confirm_m: 3, confirm_n: 4}\n"
                           "detectors:\n  morphological:\n    close_element: {width_px: 19}\n";
  auto d = parse_daemon_config(yaml, "d.yaml", kSource / "config");
  ASSERT_TRUE(d) << d.error().message;
  EXPECT_EQ(d->algorithms.tracking.lifecycle.confirm_m, 3);
  EXPECT_EQ(d->algorithms.detectors.morphological.close_element.width_px, 19);
  const std::string effective = daemon_config_yaml(*d);
  EXPECT_NE(effective.find("confirm_m: 3"), std::string::npos) << effective;
  EXPECT_NE(effective.find("width_px: 19"), std::string::npos) << effective;
  EXPECT_NE(effective.find("window_width_px: 120"), std::string::npos) << effective;

  auto bad = parse_daemon_config(yaml + "fusion:\n  cross_camera_radius_mrad: 0\n", "d.yaml",
                                 kSource / "config");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("d.yaml:10: key 'fusion.cross_camera_radius_mrad'"),
            std::string::npos)
      << bad.error().message;
}

TEST(AlgorithmConfig, LoadsAShippedDaemonConfigurationForItsAlgorithms) {
  auto c = load_algorithm_config(kSource / "config/aotrack.yaml");
  ASSERT_TRUE(c) << c.error().message;
  auto missing = load_algorithm_config(kSource / "config/no_such_file.yaml");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("no_such_file.yaml"), std::string::npos);
}

TEST(AlgorithmConfig, TheReferencePageListsEveryKeyAndMatchesTheCode) {
  const std::vector<ParameterRow> rows = algorithm_parameter_rows();
  EXPECT_GT(rows.size(), 140u);
  const std::string page = configuration_reference_markdown();
  for (const ParameterRow& r : rows) {
    EXPECT_NE(page.find("| `" + r.key + "` |"), std::string::npos) << r.key;
  }
  std::ifstream in(kSource / "docs/configuration.md");
  ASSERT_TRUE(in) << "docs/configuration.md is missing";
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), page) << "docs/configuration.md differs from the code: regenerate it with "
                               "`build/bin/aotrack config reference > docs/configuration.md`";
}

}  // namespace
}  // namespace aotrack::config
