// Robust weighted line fit through the principal point.
#include "flare/line_fit.h"

#include <gtest/gtest.h>

#include <random>

#include "core/angles.h"

namespace aotrack::flare {
namespace {

using core::deg2rad;
using core::rad2deg;

std::vector<WeightedPoint> points_on_line(double alpha, const Eigen::Vector2d& c,
                                          std::initializer_list<double> ts, double noise,
                                          std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, noise);
  const Eigen::Vector2d d(std::cos(alpha), -std::sin(alpha));
  const Eigen::Vector2d perp(std::sin(alpha), std::cos(alpha));
  std::vector<WeightedPoint> pts;
  for (double t : ts) pts.push_back({c + t * d + n(rng) * perp, 1.0});
  return pts;
}

TEST(LineFit, RecoversTheLineAtEveryAngle) {
  std::mt19937_64 rng(5);
  const Eigen::Vector2d c(1647.5, 1235.5);
  for (double deg = 0.0; deg < 180.0; deg += 3.7) {
    const auto pts = points_on_line(deg2rad(deg), c, {-900, -400, 250, 700, 1200}, 0.0, rng);
    const auto fit = fit_line_through_point(pts, c, deg2rad(deg + 5.0), 10.0);
    ASSERT_TRUE(fit.ok);
    EXPECT_LT(rad2deg(core::line_angle_diff(fit.alpha_rad, deg2rad(deg))), 1e-9) << deg;
    EXPECT_NEAR(fit.rms_px, 0.0, 1e-6);
    EXPECT_EQ(fit.inliers, 5);
  }
}

TEST(LineFit, HuberLimitsTheInfluenceOfAnOutlier) {
  std::mt19937_64 rng(9);
  const Eigen::Vector2d c(1000, 800);
  const double alpha = deg2rad(62.0);
  auto pts = points_on_line(alpha, c, {-800, -500, -300, 300, 600, 900}, 1.0, rng);
  // A bright blob 120 px off the line, 700 px from c.
  const Eigen::Vector2d d(std::cos(alpha), -std::sin(alpha));
  const Eigen::Vector2d perp(std::sin(alpha), std::cos(alpha));
  pts.push_back({c + 700.0 * d + 120.0 * perp, 1.0});
  const auto robust = fit_line_through_point(pts, c, alpha, 10.0);
  const auto plain = fit_line_through_point(pts, c, alpha, 1e6);  // least squares
  ASSERT_TRUE(robust.ok && plain.ok);
  const double e_robust = rad2deg(core::line_angle_diff(robust.alpha_rad, alpha));
  const double e_plain = rad2deg(core::line_angle_diff(plain.alpha_rad, alpha));
  EXPECT_LT(e_robust, 0.6);
  EXPECT_GT(e_plain, 2.0 * e_robust);
  EXPECT_EQ(robust.inliers, 6);
}

TEST(LineFit, WeightsPullTowardHeavyPoints) {
  const Eigen::Vector2d c(0, 0);
  // Two points 10 deg apart as seen from c; the heavier one wins.
  std::vector<WeightedPoint> pts = {
      {{1000.0 * std::cos(0.0), 0.0}, 1.0},
      {{1000.0 * std::cos(deg2rad(10)), -1000.0 * std::sin(deg2rad(10))}, 9.0}};
  const auto fit = fit_line_through_point(pts, c, deg2rad(5), 1e6);
  ASSERT_TRUE(fit.ok);
  EXPECT_GT(rad2deg(fit.alpha_rad), 8.5);
  EXPECT_LT(rad2deg(fit.alpha_rad), 10.0);
}

TEST(LineFit, NeedsTwoPointsAwayFromTheCentre) {
  const Eigen::Vector2d c(10, 10);
  EXPECT_FALSE(fit_line_through_point({}, c, 0.3, 5.0).ok);
  EXPECT_FALSE(fit_line_through_point({{{50, 10}, 1.0}}, c, 0.3, 5.0).ok);
  EXPECT_FALSE(fit_line_through_point({{{50, 10}, 1.0}, {c, 1.0}}, c, 0.3, 5.0).ok);
  // Two points at right angles with equal weight: no preferred direction.
  EXPECT_FALSE(fit_line_through_point({{{20, 10}, 1.0}, {{10, 20}, 1.0}}, c, 0.3, 1e6).ok);
}

}  // namespace
}  // namespace aotrack::flare
