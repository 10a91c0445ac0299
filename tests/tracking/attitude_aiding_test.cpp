// The image-aided frame attitude: a noisy attitude source and the frame-to-frame rotations the
// images measured, on a scripted manoeuvre.
#include "tracking/attitude_aiding.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <random>

#include "scene.h"
#include "tracking/measurement_noise.h"

namespace aotrack::tracking {
namespace {

constexpr double kSourceSigmaDeg = 0.1;

// A weaving, climbing turn: roll, pitch and yaw all change from frame to frame.
Eigen::Matrix3d true_R_BN(int k) {
  const double t = 0.1 * k;
  return core::R_BN_from_euler(core::EulerZYX::from_deg(15.0 * std::sin(0.4 * t),
                                                        3.0 + 2.0 * std::sin(0.25 * t),
                                                        10.0 * t + 5.0 * std::sin(0.3 * t)));
}

double angle_deg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return core::rad2deg(Eigen::AngleAxisd(a * b.transpose()).angle());
}

Eigen::Matrix3d small_rotation_deg(const Eigen::Vector3d& w_deg) {
  const Eigen::Vector3d w = w_deg * core::deg2rad(1.0);
  const double a = w.norm();
  return a > 0 ? Eigen::AngleAxisd(a, w / a).toRotationMatrix() : Eigen::Matrix3d::Identity();
}

NoiseConfig source_noise() {
  NoiseConfig n;
  n.roll_sigma_deg = n.pitch_sigma_deg = n.yaw_sigma_deg = kSourceSigmaDeg;
  return n;
}

// One camera (mounted 30 deg to the right) whose image rotation since frame k-1 is the true one
// turned by `error` (camera axes).
CameraDetections camera_with_rotation(int k,
                                      const Eigen::Matrix3d& error = Eigen::Matrix3d::Identity(),
                                      double mount_yaw_deg = 30.0) {
  CameraDetections c;
  c.camera_id = "cam";
  c.camera = test::make_camera(mount_yaw_deg);
  const Eigen::Matrix3d R_CB = c.camera.R_CB();
  ImageRotation ir;
  ir.previous_frame_index = k - 1;
  ir.R_current_previous =
      error * R_CB * true_R_BN(k) * true_R_BN(k - 1).transpose() * R_CB.transpose();
  const double s = 0.05 / c.camera.K()(0, 0);  // 0.05 px of noise-only standard error
  ir.cov = s * s * Eigen::Matrix3d::Identity();
  c.image_rotation = ir;
  return c;
}

struct RunErrors {
  double source_rms_deg = 0;
  double aided_rms_deg = 0;
  double max_aided_deg = 0;
  double reported_sigma_deg = 0;  // mean of the largest axis sigma
  double mean_error_deg = 0;      // norm of the mean signed error (a bias), after settling
  double final_bias_deg = 0;      // norm of the estimated registration bias at the end
  int aided_frames = 0;
  int gate_failures = 0;
};

// Frames 0..n-1 with a noisy source; `error_at(k)` the image rotation's error at frame k.
template <typename ErrorAt>
RunErrors run(int n, ErrorAt error_at, unsigned seed = 7,
              const AttitudeAidingConfig& config = AttitudeAidingConfig{}, int settle = 30) {
  AttitudeAiding aiding(config, attitude_covariance(source_noise()));
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, kSourceSigmaDeg);
  RunErrors e;
  double s2 = 0, a2 = 0, sig = 0;
  Eigen::Vector3d signed_sum = Eigen::Vector3d::Zero();
  int counted = 0;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d w(noise(rng), noise(rng), noise(rng));
    const Eigen::Matrix3d source = small_rotation_deg(w) * true_R_BN(k);
    std::vector<CameraDetections> cams;
    if (k > 0) cams.push_back(camera_with_rotation(k, error_at(k)));
    const AidedAttitude a = aiding.update(k, source, cams);
    e.final_bias_deg = core::rad2deg(a.bias.norm());
    e.aided_frames += a.aided;
    e.gate_failures += a.gate_failed;
    if (k < settle) continue;
    const double es = angle_deg(source, true_R_BN(k));
    const double ea = angle_deg(a.R_BN, true_R_BN(k));
    s2 += es * es;
    a2 += ea * ea;
    sig += core::rad2deg(std::sqrt(a.cov.diagonal().maxCoeff()));
    e.max_aided_deg = std::max(e.max_aided_deg, ea);
    const Eigen::AngleAxisd d(a.R_BN * true_R_BN(k).transpose());
    signed_sum += core::rad2deg(d.angle()) * d.axis();
    ++counted;
  }
  e.source_rms_deg = std::sqrt(s2 / counted);
  e.aided_rms_deg = std::sqrt(a2 / counted);
  e.reported_sigma_deg = sig / counted;
  e.mean_error_deg = (signed_sum / counted).norm();
  return e;
}

TEST(AttitudeAiding, WithoutImageRotationsTheSourceIsUsedWithItsNoise) {
  AttitudeAiding aiding(AttitudeAidingConfig{}, attitude_covariance(source_noise()));
  for (int k = 0; k < 5; ++k) {
    const Eigen::Matrix3d source = small_rotation_deg({0.1 * k, 0, 0}) * true_R_BN(k);
    const AidedAttitude a = aiding.update(k, source, {});
    EXPECT_FALSE(a.aided);
    EXPECT_LT(angle_deg(a.R_BN, source), 1e-12);
    EXPECT_TRUE(a.cov.isApprox(attitude_covariance(source_noise())));
  }
}

TEST(AttitudeAiding, ImageRotationsTakeOutTheSourceJitter) {
  const RunErrors e = run(400, [](int) { return Eigen::Matrix3d::Identity(); });
  std::printf("source rms %.4f deg, aided rms %.4f deg (max %.4f), reported sigma %.4f deg\n",
              e.source_rms_deg, e.aided_rms_deg, e.max_aided_deg, e.reported_sigma_deg);
  EXPECT_EQ(e.aided_frames, 399);
  EXPECT_EQ(e.gate_failures, 0);
  EXPECT_LT(e.aided_rms_deg, 0.4 * e.source_rms_deg);
  // The reported covariance is honest: the per-axis sigma against the error's rms per axis.
  const double per_axis_rms = e.aided_rms_deg / std::sqrt(3.0);
  EXPECT_GT(e.reported_sigma_deg, 0.6 * per_axis_rms);
  EXPECT_LT(e.reported_sigma_deg, 2.5 * per_axis_rms);
}

// Over terrain the images' rotation carries the translation's parallax, the same few tenths of
// a mrad every frame (here 0.01 deg about the camera's x axis, a pitch). Without the bias state
// the estimate follows it to a steady error of ~bias / gain; with it the source pulls the bias
// out and the error is the jitter's again.
TEST(AttitudeAiding, ASteadyRegistrationBiasIsEstimatedNotFollowed) {
  const auto biased = [](int) { return small_rotation_deg({0.01, 0, 0}); };
  AttitudeAidingConfig no_bias;
  no_bias.bias_initial_sigma_mrad = 0.0;
  no_bias.bias_walk_mrad = 0.0;
  const RunErrors with = run(600, biased, 7, AttitudeAidingConfig{}, 200);
  const RunErrors without = run(600, biased, 7, no_bias, 200);
  const RunErrors unbiased = run(
      600, [](int) { return Eigen::Matrix3d::Identity(); }, 7, AttitudeAidingConfig{}, 200);
  std::printf(
      "mean error: bias estimated %.4f deg, not estimated %.4f deg, no bias %.4f deg; "
      "rms %.4f / %.4f / %.4f deg\n",
      with.mean_error_deg, without.mean_error_deg, unbiased.mean_error_deg, with.aided_rms_deg,
      without.aided_rms_deg, unbiased.aided_rms_deg);
  EXPECT_EQ(without.gate_failures, 0);  // a bias the gate does not see
  EXPECT_GT(without.mean_error_deg, 0.03);
  EXPECT_LT(with.mean_error_deg, 0.3 * without.mean_error_deg);
  EXPECT_NEAR(with.final_bias_deg, 0.01, 0.004);  // the bias itself, estimated
  EXPECT_EQ(without.final_bias_deg, 0.0);
  EXPECT_LT(with.aided_rms_deg, without.aided_rms_deg);
  EXPECT_LT(with.aided_rms_deg, 0.5 * with.source_rms_deg);
}

TEST(AttitudeAiding, TheAidingIsOffWhenDisabled) {
  AttitudeAidingConfig off;
  off.enabled = false;
  AttitudeAiding aiding(off, attitude_covariance(source_noise()));
  aiding.update(0, true_R_BN(0), {});
  const Eigen::Matrix3d source = small_rotation_deg({0, 0.2, 0}) * true_R_BN(1);
  const AidedAttitude a = aiding.update(1, source, {camera_with_rotation(1)});
  EXPECT_FALSE(a.aided);
  EXPECT_LT(angle_deg(a.R_BN, source), 1e-12);
}

TEST(AttitudeAiding, ARotationFromAnotherFrameIsNotUsed) {
  AttitudeAiding aiding(AttitudeAidingConfig{}, attitude_covariance(source_noise()));
  aiding.update(0, true_R_BN(0), {});
  aiding.update(1, true_R_BN(1), {});
  // Frame 2 never reached the aiding: a rotation measured since frame 2 does not connect to
  // its last update (frame 1).
  CameraDetections c = camera_with_rotation(3);  // previous_frame_index 2
  const AidedAttitude a = aiding.update(3, true_R_BN(3), {c});
  EXPECT_FALSE(a.aided);
  EXPECT_EQ(a.cameras_used, 0);
}

TEST(AttitudeAiding, ARotationWithoutAUsableCovarianceIsNotUsed) {
  AttitudeAidingConfig no_floor;
  no_floor.registration_floor_mrad = 0.0;
  AttitudeAiding aiding(no_floor, attitude_covariance(source_noise()));
  aiding.update(0, true_R_BN(0), {});
  CameraDetections c = camera_with_rotation(1);
  c.image_rotation->cov.setZero();
  const AidedAttitude a = aiding.update(1, true_R_BN(1), {c});
  EXPECT_FALSE(a.aided);
  EXPECT_FALSE(a.gate_failed);  // skipped as unusable, not a NaN through the gate
  EXPECT_TRUE(a.R_BN.allFinite());
  CameraDetections n = camera_with_rotation(2);
  n.image_rotation->cov(0, 0) = std::numeric_limits<double>::quiet_NaN();
  const AidedAttitude b = aiding.update(2, true_R_BN(2), {n});
  EXPECT_FALSE(b.aided);
  EXPECT_FALSE(b.gate_failed);
  EXPECT_TRUE(aiding.update(3, true_R_BN(3), {camera_with_rotation(3)}).aided);
}

TEST(AttitudeAiding, ABiasedRegistrationFailsTheGateAndTheSourceBoundsTheError) {
  // From frame 100 on the images' rotation is off by 0.2 deg per frame about the optical axis
  // (a registration locked onto drifting clouds): the prediction runs away from the source, the
  // gate restarts the estimate from the source, so the error stays near the source's.
  const RunErrors e = run(300, [](int k) {
    return k >= 100 ? small_rotation_deg({0, 0, 0.2}) : Eigen::Matrix3d::Identity();
  });
  std::printf("biased: source rms %.4f, aided rms %.4f, max %.4f deg, %d gate failures\n",
              e.source_rms_deg, e.aided_rms_deg, e.max_aided_deg, e.gate_failures);
  EXPECT_GT(e.gate_failures, 10);
  EXPECT_LT(e.max_aided_deg, 1.0);
  EXPECT_LT(e.aided_rms_deg, 2.0 * e.source_rms_deg);
}

TEST(AttitudeAiding, CamerasThatDisagreeFailTheGate) {
  AttitudeAiding aiding(AttitudeAidingConfig{}, attitude_covariance(source_noise()));
  aiding.update(0, true_R_BN(0), {});
  CameraDetections left = camera_with_rotation(1, Eigen::Matrix3d::Identity(), -30.0);
  CameraDetections right = camera_with_rotation(1, small_rotation_deg({0.3, 0, 0}), 30.0);
  right.camera_id = "right";
  const AidedAttitude a = aiding.update(1, true_R_BN(1), {left, right});
  EXPECT_TRUE(a.gate_failed);
  EXPECT_FALSE(a.aided);
  // Agreeing cameras are both used.
  const AidedAttitude b = aiding.update(
      2, true_R_BN(2),
      {camera_with_rotation(2, Eigen::Matrix3d::Identity(), -30.0), camera_with_rotation(2)});
  EXPECT_TRUE(b.aided);
  EXPECT_EQ(b.cameras_used, 2);
  EXPECT_LT(angle_deg(b.R_BN, true_R_BN(2)), 0.01);
}

}  // namespace
}  // namespace aotrack::tracking
