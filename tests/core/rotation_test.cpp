#include "core/rotation.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "core/angles.h"

namespace aotrack::core {
namespace {

TEST(Rotation, HeadingEastMapsEastToForward) {
  const Eigen::Matrix3d R_BN = R_BN_from_euler(EulerZYX::from_deg(0, 0, 90));
  EXPECT_TRUE((R_BN * Eigen::Vector3d(0, 1, 0)).isApprox(Eigen::Vector3d(1, 0, 0), 1e-12));
  // Nose up 10 deg: a point straight ahead on the horizon appears below the nose (+z body).
  const Eigen::Matrix3d R_up = R_BN_from_euler(EulerZYX::from_deg(0, 10, 0));
  EXPECT_GT((R_up * Eigen::Vector3d(1, 0, 0)).z(), 0.17);
  // Right wing down 20 deg: the horizon to the right appears above the wing (-z body).
  const Eigen::Matrix3d R_roll = R_BN_from_euler(EulerZYX::from_deg(20, 0, 0));
  EXPECT_LT((R_roll * Eigen::Vector3d(0, 1, 0)).z(), -0.3);
}

TEST(Rotation, EulerMatrixQuaternionRoundTrip) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> r(-kPi, kPi), p(-kPi / 2 + 1e-3, kPi / 2 - 1e-3);
  for (int i = 0; i < 20000; ++i) {
    const EulerZYX e{r(rng), p(rng), r(rng)};
    const Eigen::Matrix3d R = R_BN_from_euler(e);
    ASSERT_NEAR((R * R.transpose() - Eigen::Matrix3d::Identity()).norm(), 0, 1e-12);
    ASSERT_NEAR(R.determinant(), 1, 1e-12);
    const EulerZYX back = euler_from_R_child_parent(R);
    EXPECT_NEAR(wrap_pi(back.roll - e.roll), 0, 1e-9);
    EXPECT_NEAR(back.pitch - e.pitch, 0, 1e-9);
    EXPECT_NEAR(wrap_pi(back.yaw - e.yaw), 0, 1e-9);
    const Eigen::Quaterniond q = q_BN_from_euler(e);
    EXPECT_NEAR((q.toRotationMatrix() - R).norm(), 0, 1e-12);
    const EulerZYX qe = euler_from_q_BN(q);
    EXPECT_NEAR(wrap_pi(qe.yaw - e.yaw), 0, 1e-9);
  }
}

TEST(Rotation, GimbalLockKeepsTheRotation) {
  const EulerZYX e{0.3, kPi / 2, 0.5};
  const Eigen::Matrix3d R = R_BN_from_euler(e);
  const EulerZYX back = euler_from_R_child_parent(R);
  EXPECT_NEAR((R_BN_from_euler(back) - R).norm(), 0, 1e-6);
}

TEST(Rotation, SlerpAcrossTheYawWrap) {
  const Eigen::Quaterniond a = q_BN_from_euler(EulerZYX::from_deg(0, 0, 179));
  const Eigen::Quaterniond b = q_BN_from_euler(EulerZYX::from_deg(0, 0, -179));
  const EulerZYX mid = euler_from_q_BN(slerp(a, b, 0.5));
  EXPECT_NEAR(std::abs(rad2deg(mid.yaw)), 180.0, 1e-9);
  const EulerZYX quarter = euler_from_q_BN(slerp(a, b, 0.25));
  EXPECT_NEAR(rad2deg(quarter.yaw), 179.5, 1e-9);
  // Sign-flipped quaternion (same rotation) must not take the long way.
  Eigen::Quaterniond bneg(-b.w(), -b.x(), -b.y(), -b.z());
  EXPECT_NEAR(std::abs(rad2deg(euler_from_q_BN(slerp(a, bneg, 0.5)).yaw)), 180.0, 1e-9);
}

TEST(Rotation, CameraMount) {
  // Forward camera: body forward is the optical axis, body right is image x, body down image y.
  const Eigen::Matrix3d R0 = R_CB_from_mount({});
  EXPECT_TRUE((R0 * Eigen::Vector3d(1, 0, 0)).isApprox(Eigen::Vector3d(0, 0, 1)));
  EXPECT_TRUE((R0 * Eigen::Vector3d(0, 1, 0)).isApprox(Eigen::Vector3d(1, 0, 0)));
  EXPECT_TRUE((R0 * Eigen::Vector3d(0, 0, 1)).isApprox(Eigen::Vector3d(0, 1, 0)));
  // Yawed right 30 deg: the body direction 30 deg right of the nose is the optical axis.
  const Eigen::Matrix3d Ry = R_CB_from_mount(EulerZYX::from_deg(0, 0, 30));
  const Eigen::Vector3d dir(std::cos(deg2rad(30)), std::sin(deg2rad(30)), 0);
  EXPECT_TRUE((Ry * dir).isApprox(Eigen::Vector3d(0, 0, 1), 1e-12));
  // Pitched up 10 deg: the optical axis points above the nose (-z body).
  const Eigen::Matrix3d Rp = R_CB_from_mount(EulerZYX::from_deg(0, 10, 0));
  EXPECT_LT((Rp.transpose() * Eigen::Vector3d(0, 0, 1)).z(), -0.17);
}

TEST(Angles, Wrapping) {
  EXPECT_NEAR(wrap_pi(3 * kPi), -kPi, 1e-12);
  EXPECT_NEAR(wrap_two_pi(-0.5), kTwoPi - 0.5, 1e-12);
  EXPECT_NEAR(wrap_360(-30), 330, 1e-12);
  EXPECT_NEAR(wrap_180(190), -170, 1e-12);
  EXPECT_NEAR(wrap_line_angle(deg2rad(190)), deg2rad(10), 1e-12);
  EXPECT_NEAR(line_angle_diff(deg2rad(179), deg2rad(1)), deg2rad(2), 1e-12);
  EXPECT_NEAR(line_angle_diff(deg2rad(90), deg2rad(0)), deg2rad(90), 1e-12);
}

}  // namespace
}  // namespace aotrack::core
