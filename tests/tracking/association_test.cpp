#include "tracking/association.h"

#include <gtest/gtest.h>

#include "core/angles.h"
#include "tracking/bearing.h"
#include "tracking/bearing_filter.h"
#include "tracking/tracking_config.h"

namespace aotrack::tracking {
namespace {

std::vector<GateEntry> gates_from(const Eigen::MatrixXd& d2, double gate) {
  std::vector<GateEntry> g;
  for (int i = 0; i < d2.rows(); ++i) {
    for (int j = 0; j < d2.cols(); ++j) g.push_back({d2(i, j) <= gate, d2(i, j)});
  }
  return g;
}

TEST(Gating, MahalanobisGateAcceptsInsideAndRejectsOutside) {
  const TrackingConfig cfg;
  const double sigma = 1e-3;
  const Eigen::Vector3d z(1, 0, 0);
  const Eigen::Matrix3d cov = sigma * sigma * (Eigen::Matrix3d::Identity() - z * z.transpose());
  BearingFilter f(z, cov, 0.01);
  // S = 2 sigma^2 per axis, so d2 = (k sigma)^2 / (2 sigma^2) = k^2 / 2: the 99.9 % gate (13.82)
  // lies at k = 5.26.
  const Eigen::Matrix3d Q = frame_around(z);
  const auto at = [&](double k) -> Eigen::Vector3d {
    return retract(Q, Eigen::Vector2d(0, k * sigma)).col(2);
  };
  EXPECT_LE(f.innovation(at(5.2), cov).mahalanobis2, cfg.gating.gate_chi2);
  EXPECT_GT(f.innovation(at(5.3), cov).mahalanobis2, cfg.gating.gate_chi2);
}

TEST(Gnn, TakesTheGlobalOptimumNotTheGreedyChoice) {
  // Track 0 is nearest to measurement 0, but giving it measurement 1 lets track 1 have
  // measurement 0: total 2 + 3 beats 1 + (infeasible -> both unassigned).
  Eigen::MatrixXd d2(2, 2);
  d2 << 1.0, 2.0, 3.0, 50.0;
  const auto r = global_nearest_neighbour(gates_from(d2, 13.82), 2, 2, 13.82);
  EXPECT_EQ(r.measurement_of_track[0], 1);
  EXPECT_EQ(r.measurement_of_track[1], 0);
  EXPECT_EQ(r.track_of_measurement[0], 1);
}

TEST(Gnn, NeverAssignsOutsideTheGateAndLeavesExtrasFree) {
  Eigen::MatrixXd d2(2, 3);
  d2 << 20.0, 0.5, 30.0,  // track 0: only measurement 1 is inside
      40.0, 45.0, 50.0;   // track 1: nothing inside
  const auto r = global_nearest_neighbour(gates_from(d2, 13.82), 2, 3, 13.82);
  EXPECT_EQ(r.measurement_of_track[0], 1);
  EXPECT_EQ(r.measurement_of_track[1], -1);
  EXPECT_EQ(r.track_of_measurement[0], -1);
  EXPECT_EQ(r.track_of_measurement[2], -1);
}

TEST(Gnn, ManyTracksRandomFeasibilityIsOneToOneAndInsideTheGate) {
  std::srand(3);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + std::rand() % 8, m = 1 + std::rand() % 8;
    Eigen::MatrixXd d2(n, m);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < m; ++j) d2(i, j) = 30.0 * (std::rand() / double(RAND_MAX));
    }
    const auto r = global_nearest_neighbour(gates_from(d2, 13.82), n, m, 13.82);
    std::vector<int> used(m, 0);
    for (int i = 0; i < n; ++i) {
      const int j = r.measurement_of_track[i];
      if (j < 0) continue;
      EXPECT_LE(d2(i, j), 13.82);
      EXPECT_EQ(used[j]++, 0);
      EXPECT_EQ(r.track_of_measurement[j], i);
    }
  }
}

}  // namespace
}  // namespace aotrack::tracking
