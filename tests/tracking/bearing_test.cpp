#include "tracking/bearing.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <random>

#include "core/angles.h"

namespace aotrack::tracking {
namespace {

Eigen::Vector3d random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0, 1);
  return Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
}

TEST(Bearing, FrameAroundIsARotationWithUAsThirdColumnEverywhereIncludingPoles) {
  std::mt19937_64 rng(1);
  std::vector<Eigen::Vector3d> us = {{0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {0, 1, 0}};
  for (int i = 0; i < 1000; ++i) us.push_back(random_unit(rng));
  for (const auto& u : us) {
    const Eigen::Matrix3d Q = frame_around(u);
    EXPECT_LT((Q.transpose() * Q - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(Q.determinant(), 1.0, 1e-12);
    EXPECT_LT((Q.col(2) - u).norm(), 1e-12);
  }
}

TEST(Bearing, LogMapInvertsRetractionForSmallAndLargeSteps) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> step(-1.5, 1.5);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Matrix3d Q = frame_around(random_unit(rng));
    const Eigen::Vector2d t(step(rng), step(rng) * (i % 2 ? 1e-6 : 1.0));
    const Eigen::Matrix3d Q2 = retract(Q, t);
    EXPECT_NEAR(angle_between(Q.col(2), Q2.col(2)), t.norm(), 1e-10);
    EXPECT_LT((log_map(Q, Q2.col(2)) - t).norm(), 1e-9);
    EXPECT_LT((Q2.transpose() * Q2 - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  }
}

TEST(Bearing, RetractionTransportsTheFrameAlongTheGeodesic) {
  // Moving along e1 by 90 deg from the north-pointing bearing: the new bearing is e1 and the new
  // e1 is minus the old bearing (parallel transport), e2 unchanged.
  const Eigen::Matrix3d Q = frame_around(Eigen::Vector3d::UnitX());
  const Eigen::Matrix3d Q2 = retract(Q, Eigen::Vector2d(core::kPi / 2, 0));
  EXPECT_LT((Q2.col(2) - Q.col(0)).norm(), 1e-12);
  EXPECT_LT((Q2.col(0) + Q.col(2)).norm(), 1e-12);
  EXPECT_LT((Q2.col(1) - Q.col(1)).norm(), 1e-12);
}

TEST(Bearing, AzimuthElevationRoundTripAndRates) {
  for (double az : {0.0, 45.0, 179.0, 181.0, 359.0}) {
    for (double el : {-80.0, -10.0, 0.0, 30.0, 89.0}) {
      const Eigen::Vector3d u = ned_from_azel(core::deg2rad(az), core::deg2rad(el));
      const AzEl ae = azel_from_ned(u);
      EXPECT_NEAR(core::rad2deg(ae.azimuth_rad), az, 1e-9);
      EXPECT_NEAR(core::rad2deg(ae.elevation_rad), el, 1e-9);
      // Numerical rates of a motion of +0.1 deg/s in azimuth and -0.2 deg/s in elevation.
      const double h = 1e-4;
      const Eigen::Vector3d u2 =
          ned_from_azel(core::deg2rad(az + 0.1 * h), core::deg2rad(el - 0.2 * h));
      const AzElRates r = azel_rates(u, (u2 - u) / h);
      ASSERT_TRUE(r.azimuth_rate_rps.has_value());
      EXPECT_NEAR(core::rad2deg(*r.azimuth_rate_rps), 0.1, 1e-5);
      EXPECT_NEAR(core::rad2deg(r.elevation_rate_rps), -0.2, 1e-5);
    }
  }
  EXPECT_FALSE(azel_rates({0, 0, -1}, {0.01, 0, 0}).azimuth_rate_rps.has_value());
}

}  // namespace
}  // namespace aotrack::tracking
