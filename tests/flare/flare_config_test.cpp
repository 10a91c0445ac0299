// FlareConfig: defaults are valid, each violated constraint is named, sizes scale with width.
#include "flare/flare_config.h"

#include <gtest/gtest.h>

#include <cmath>

namespace aotrack::flare {
namespace {

bool mentions(const std::vector<std::string>& errors, const std::string& key) {
  for (const auto& e : errors) {
    if (e.rfind(key + ":", 0) == 0) return true;
  }
  return false;
}

TEST(FlareConfig, DefaultsAreValid) { EXPECT_TRUE(FlareConfig{}.validate().empty()); }

TEST(FlareConfig, NamesEveryViolatedKeyWithItsRange) {
  FlareConfig c;
  c.window_width_px = 0.0;
  c.threshold_block_px = 40;
  c.max_iterations = 0;
  c.alpha_threshold_deg = std::nan("");
  c.fine_step_deg = 5.0;
  c.coarse_step_deg = 2.0;
  c.max_area_px = 5.0;
  c.cut_fit_weight = 1.5;
  const auto e = c.validate();
  EXPECT_TRUE(mentions(e, "window_width_px"));
  EXPECT_TRUE(mentions(e, "threshold_block_px"));
  EXPECT_TRUE(mentions(e, "max_iterations"));
  EXPECT_TRUE(mentions(e, "alpha_threshold_deg"));
  EXPECT_TRUE(mentions(e, "fine_step_deg"));
  EXPECT_TRUE(mentions(e, "max_area_px"));
  EXPECT_TRUE(mentions(e, "cut_fit_weight"));
  EXPECT_FALSE(mentions(e, "huber_delta_px"));
  bool has_range = false;
  for (const auto& s : e) has_range |= s.find("outside [4, 2000]") != std::string::npos;
  EXPECT_TRUE(has_range) << "the window error states the allowed range";
}

TEST(FlareConfig, ScalesWithTheImageWidth) {
  const FlareConfig c;
  EXPECT_DOUBLE_EQ(c.scaled(c.window_width_px, 3296), 120.0);
  EXPECT_NEAR(c.scaled(c.window_width_px, 2448), 89.1, 0.1);  // the AOT camera
  EXPECT_DOUBLE_EQ(c.scaled_area(100.0, 1648), 25.0);
  EXPECT_EQ(c.scaled_odd(41, 3296), 41);
  EXPECT_EQ(c.scaled_odd(41, 1648) % 2, 1);
  EXPECT_EQ(c.scaled_odd(3, 200), 3);
  // The image-only path's downsampling: 4 at 3296 px, the nearest power of two elsewhere.
  EXPECT_EQ(c.fallback_factor(3296), 4);
  EXPECT_EQ(c.fallback_factor(2448), 4);  // 2.97: nearer 4 than 2 (geometrically)
  EXPECT_EQ(c.fallback_factor(1648), 2);
  EXPECT_EQ(c.fallback_factor(1024), 1);
  EXPECT_EQ(c.fallback_factor(13184), 8);  // at most 8
}

}  // namespace
}  // namespace aotrack::flare
