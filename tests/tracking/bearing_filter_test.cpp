#include "tracking/bearing_filter.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "tracking/bearing.h"

namespace aotrack::tracking {
namespace {

Eigen::Matrix3d isotropic_cov(const Eigen::Vector3d& z, double sigma) {
  return sigma * sigma * (Eigen::Matrix3d::Identity() - z * z.transpose());
}

Eigen::Vector3d noisy(const Eigen::Vector3d& u, double sigma, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0, sigma);
  return retract(frame_around(u), Eigen::Vector2d(n(rng), n(rng))).col(2);
}

// A target moving at `rate` rad/s on the great circle through u0 about `axis`.
Eigen::Vector3d truth_at(const Eigen::Vector3d& u0, const Eigen::Vector3d& axis, double rate,
                         double t) {
  return rotation_from_vector(axis.normalized() * rate * t) * u0;
}

TEST(BearingFilter, PredictionFollowsTheGreatCircle) {
  const Eigen::Vector3d z(1, 0, 0);
  BearingFilter f(z, isotropic_cov(z, 1e-3), 0.01);
  // Teach it a rate of 0.02 rad/s toward east by two exact updates 1 s apart.
  for (int k = 1; k <= 40; ++k) {
    f.predict(0.1, 1e-8);
    f.update(truth_at(z, Eigen::Vector3d(0, 0, 1), 0.02, 0.1 * k), isotropic_cov(z, 1e-5));
  }
  EXPECT_NEAR(f.bearing_rate().norm(), 0.02, 1e-4);
  const Eigen::Vector3d ahead = f.predicted_bearing(10.0);
  EXPECT_NEAR(angle_between(ahead, truth_at(z, Eigen::Vector3d(0, 0, 1), 0.02, 14.0)), 0.0, 1e-3);
}

// The error state is consistent: the normalised estimation error squared (bearing part, 2 dof)
// averages about its dimension over many runs, for a target passing straight overhead (the
// zenith, where azimuth/elevation filters break), and the rate is recovered.
TEST(BearingFilter, ConsistentThroughTheZenith) {
  const double sigma = 5e-4;                           // measurement noise [rad]
  const double rate = 0.05;                            // [rad/s]
  const Eigen::Vector3d axis(0, 1, 0);                 // rotating north -> up -> south
  const Eigen::Vector3d u0 = ned_from_azel(0.0, 1.2);  // 69 deg elevation toward north
  std::mt19937_64 rng(7);
  double nees_sum = 0;
  int nees_n = 0;
  double worst_rate_error = 0;
  bool passed_zenith = false;
  for (int run = 0; run < 40; ++run) {
    BearingFilter f(noisy(u0, sigma, rng), isotropic_cov(u0, sigma), 0.1);
    for (int k = 1; k <= 200; ++k) {
      const double t = 0.1 * k;
      const Eigen::Vector3d truth = truth_at(u0, axis, rate, t);
      if (truth.z() < -0.9999) passed_zenith = true;
      f.predict(0.1, 1e-8);
      f.update(noisy(truth, sigma, rng), isotropic_cov(truth, sigma));
      if (k < 30) continue;  // converged
      const Eigen::Vector2d e = log_map(f.frame(), truth);
      nees_sum += e.dot(f.covariance().topLeftCorner<2, 2>().ldlt().solve(e));
      ++nees_n;
      const Eigen::Vector3d true_rate = (axis.normalized() * rate).cross(truth);
      worst_rate_error = std::max(worst_rate_error, (f.bearing_rate() - true_rate).norm());
      ASSERT_TRUE(f.bearing().allFinite());
    }
  }
  EXPECT_TRUE(passed_zenith);
  const double nees = nees_sum / nees_n;
  EXPECT_GT(nees, 1.0);
  EXPECT_LT(nees, 3.0);
  EXPECT_LT(worst_rate_error, 0.004);
}

TEST(BearingFilter, MahalanobisDistanceOfAnOffsetMeasurement) {
  const Eigen::Vector3d z(0, 0, -1);  // straight up
  const double sigma = 1e-3;
  BearingFilter f(z, isotropic_cov(z, sigma), 0.01);
  // Innovation covariance = 2 sigma^2 per axis: a 4-sigma offset gives d2 = 16 / 2.
  const Eigen::Vector3d off = retract(frame_around(z), Eigen::Vector2d(4 * sigma, 0)).col(2);
  EXPECT_NEAR(f.innovation(off, isotropic_cov(off, sigma)).mahalanobis2, 8.0, 1e-3);
  // The update moves halfway and shrinks the covariance by half.
  f.update(off, isotropic_cov(off, sigma));
  EXPECT_NEAR(angle_between(f.bearing(), z), 2 * sigma, 1e-6);
  EXPECT_NEAR(f.covariance()(0, 0), 0.5 * sigma * sigma, 1e-10);
}

TEST(BearingFilter, CovarianceGrowsWhenPredictingWithoutMeasurements) {
  const Eigen::Vector3d z(0, 1, 0);
  BearingFilter f(z, isotropic_cov(z, 1e-3), 0.01);
  const double before = f.bearing_sigma_max_rad();
  f.predict(1.0, 1e-6);
  // sqrt(1e-6 + 1e-4 * 1 + 1e-6 / 3) ~ 1.0e-2
  EXPECT_GT(f.bearing_sigma_max_rad(), 9 * before);
  EXPECT_NEAR(f.bearing_sigma_max_rad(), std::sqrt(1e-6 + 1e-4 + 1e-6 / 3), 1e-6);
}

}  // namespace
}  // namespace aotrack::tracking
