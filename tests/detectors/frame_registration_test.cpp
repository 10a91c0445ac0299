// The registration of a frame pair from a noisy IMU rotation (detectors/frame_registration.h):
// refined from the images on clouds and terrain, a phase-correlated start on a wide lens, and a
// featureless sky where the IMU is kept.
#include "detectors/frame_registration.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdio>

#include "detectors/infinite_homography.h"
#include "tests/detectors/rotating_scene.h"

namespace aotrack::detectors {
namespace {

using test::RotatingScene;
using test::SceneSpec;

double max_corner_error(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b, int w, int h) {
  double e = 0;
  for (double x : {0.0, w - 1.0}) {
    for (double y : {0.0, h - 1.0}) {
      e = std::max(e, (apply_homography(a, {x, y}) - apply_homography(b, {x, y})).norm());
    }
  }
  return e;
}

// Rotation between the frames (0.1 s at a few deg/s) and an IMU error on top of it.
const Eigen::Matrix3d kTrueR = test::small_rotation(0.004, -0.006, 0.003);
const Eigen::Matrix3d kImuError = test::small_rotation(0.0012, 0.0015, 0.0004);

TEST(FrameRegistration, RefinesANoisyImuRotationFromTheImages) {
  SceneSpec s;
  s.clouds = true;
  s.terrain = true;
  s.seed = 21;
  const RotatingScene scene(s);
  cv::Mat a, b, sky_a, sky_b;
  scene.view(Eigen::Matrix3d::Identity(), 0.0, a, sky_a);
  scene.view(kTrueR, 0.0, b, sky_b);
  const cv::Mat prev = test::finish_frame(a, 2.0, 1);
  const cv::Mat cur = test::finish_frame(b, 2.0, 2);
  const Eigen::Matrix3d H_true = infinite_homography(scene.camera, kTrueR);
  const Eigen::Matrix3d R_imu = kImuError * kTrueR;

  FrameRegistration reg;
  RegistrationParams p;
  const RegistrationResult r =
      reg.refine({cur, 2, prev, 1, cv::Mat(), cv::Mat(), cv::Mat()},
                 infinite_homography(scene.camera, R_imu), scene.camera.K(), p);
  const double before = max_corner_error(r.H_imu, H_true, s.width, s.height);
  const double after = max_corner_error(r.H, H_true, s.width, s.height);
  std::printf(
      "registration: IMU error %.2f px, refined %.3f px (%s%s%s), correlation %.3f, "
      "standard error %.3f px\n",
      before, after, r.method.c_str(), r.note.empty() ? "" : "; ", r.note.c_str(), r.correlation,
      r.uncertainty_px);
  EXPECT_GT(before, 3.0);
  EXPECT_LT(after, 0.3);
  EXPECT_NE(r.method.find("gn"), std::string::npos);
  // The measured rotation (what the tracker's attitude aiding uses) and its covariance.
  ASSERT_TRUE(r.aligned);
  const auto R = rotation_from_infinite_homography(scene.camera, r.H);
  ASSERT_TRUE(R);
  // H is a rotation's homography (the phase correlation's shift is applied as a rotation too).
  EXPECT_LT(max_corner_error(infinite_homography(scene.camera, *R), r.H, s.width, s.height), 1e-6);
  const double rotation_err_px =
      max_corner_error(infinite_homography(scene.camera, *R), H_true, s.width, s.height);
  const double f = scene.camera.K()(0, 0);
  const Eigen::Vector3d sigma_px = r.rotation_cov.diagonal().cwiseSqrt() * f;
  std::printf(
      "rotation error %.3f px at the corners, noise-only sigma %.3f %.3f %.3f px at the "
      "focal length\n",
      rotation_err_px, sigma_px.x(), sigma_px.y(), sigma_px.z());
  EXPECT_LT(rotation_err_px, 0.3);
  EXPECT_TRUE(r.rotation_cov.allFinite());
  EXPECT_GT(r.rotation_cov.diagonal().minCoeff(), 0.0);
  EXPECT_LT(sigma_px.head<2>().maxCoeff(), 0.3);  // pan and tilt (the roll moves corners less)
  // The IMU's homography gives back the IMU's rotation.
  const auto R_imu_back = rotation_from_infinite_homography(scene.camera, r.H_imu);
  ASSERT_TRUE(R_imu_back);
  EXPECT_LT(Eigen::AngleAxisd(*R_imu_back * R_imu.transpose()).angle(), 1e-9);
  EXPECT_FALSE(rotation_from_infinite_homography(scene.camera, Eigen::Matrix3d::Zero()));

  // Without refinement the IMU error stays.
  p.method = RefineMethod::kNone;
  const RegistrationResult r0 =
      reg.refine({cur, 2, prev, 1, cv::Mat(), cv::Mat(), cv::Mat()},
                 infinite_homography(scene.camera, R_imu), scene.camera.K(), p);
  EXPECT_EQ(r0.method, "imu");
  EXPECT_FALSE(r0.aligned);
  EXPECT_NEAR(max_corner_error(r0.H, H_true, s.width, s.height), before, 1e-9);
}

// A wide lens and an IMU error of 5-6 px, which the phase correlation takes out first: its shift
// must enter H as a rotation (at 0.5 focal lengths off the axis a rotation moves pixels 1.25
// times as far as at the centre, so a shift applied as a translation would leave ~1.5 px there).
TEST(FrameRegistration, APhaseCorrelatedShiftOnAWideLensIsRefinedAsARotation) {
  SceneSpec s;
  s.clouds = true;
  s.terrain = true;
  s.seed = 22;
  RotatingScene scene(s);
  core::Intrinsics k = scene.camera.intrinsics();
  k.fx = k.fy = 600.0;  // 56 deg wide
  scene.camera = core::CameraModel(k, Eigen::Matrix3d::Identity());
  cv::Mat a, b, sky_a, sky_b;
  scene.view(Eigen::Matrix3d::Identity(), 0.0, a, sky_a);
  scene.view(kTrueR, 0.0, b, sky_b);
  const Eigen::Matrix3d H_true = infinite_homography(scene.camera, kTrueR);
  const Eigen::Matrix3d R_imu = test::small_rotation(-0.006, 0.008, 0.0) * kTrueR;
  FrameRegistration reg;
  const RegistrationResult r =
      reg.refine({test::finish_frame(b, 2.0, 2), 2, test::finish_frame(a, 2.0, 1), 1, cv::Mat(),
                  cv::Mat(), cv::Mat()},
                 infinite_homography(scene.camera, R_imu), scene.camera.K(), RegistrationParams{});
  const double before = max_corner_error(r.H_imu, H_true, s.width, s.height);
  const double after = max_corner_error(r.H, H_true, s.width, s.height);
  std::printf("wide lens: IMU error %.2f px, refined %.3f px (%s), phase shift %.2f %.2f px\n",
              before, after, r.method.c_str(), r.phase_shift_px.x(), r.phase_shift_px.y());
  EXPECT_GT(before, 5.0);
  EXPECT_NE(r.method.find("phase"), std::string::npos);
  EXPECT_LT(after, 0.3);
}

TEST(FrameRegistration, RejectsARefinementOnAFeaturelessSky) {
  SceneSpec s;
  s.seed = 4;
  const RotatingScene scene(s);
  cv::Mat a, b, sa, sb;
  scene.view(Eigen::Matrix3d::Identity(), 0.0, a, sa);
  scene.view(kTrueR, 0.0, b, sb);
  // Only noise and a smooth gradient: nothing to align on, the IMU is kept.
  FrameRegistration reg;
  const Eigen::Matrix3d H_imu = infinite_homography(scene.camera, kImuError * kTrueR);
  const RegistrationResult r =
      reg.refine({test::finish_frame(b, 2.0, 2), -1, test::finish_frame(a, 2.0, 1), -1, cv::Mat(),
                  cv::Mat(), cv::Mat()},
                 H_imu, scene.camera.K(), RegistrationParams{});
  std::printf("featureless sky: %s; %s\n", r.method.c_str(), r.note.c_str());
  EXPECT_LT(max_corner_error(r.H, H_imu, s.width, s.height), 1.0);
  EXPECT_FALSE(r.note.empty());
  EXPECT_FALSE(r.aligned);
}

}  // namespace
}  // namespace aotrack::detectors
