#include "tracking/image_attitude.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "scene.h"

namespace aotrack::tracking {
namespace {

using test::make_camera;

CameraDetections camera_with(const core::CameraModel& cam, std::int64_t previous,
                             const Eigen::Matrix3d& R_cp, double sigma_rad) {
  CameraDetections c;
  c.camera_id = "cam";
  c.camera = cam;
  ImageRotation ir;
  ir.previous_frame_index = previous;
  ir.R_current_previous = R_cp;
  ir.cov = sigma_rad * sigma_rad * Eigen::Matrix3d::Identity();
  c.image_rotation = ir;
  return c;
}

double angle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a * b.transpose()).angle();
}

TEST(ImageAttitude, StartsAtIdentityAndIntegratesTheCamerasRotationInBodyAxes) {
  // A camera mounted 30 deg to the right: its measured rotation is turned into body axes.
  const core::CameraModel cam = make_camera(30.0);
  ImageAttitudeConfig cfg;
  cfg.registration_floor_mrad = 0.0;
  ImageAttitude a(cfg);
  const auto e0 = a.update(0, {});
  EXPECT_FALSE(e0.measured);
  EXPECT_LT(angle(e0.R_BS, Eigen::Matrix3d::Identity()), 1e-12);
  // The body yaws by 1 deg per frame: D = Rz(1 deg) in body axes (z down).
  const Eigen::Matrix3d D = Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d R_cp = cam.R_CB() * D * cam.R_CB().transpose();
  Eigen::Matrix3d expect = Eigen::Matrix3d::Identity();
  for (int k = 1; k <= 5; ++k) {
    const auto e = a.update(k, {camera_with(cam, k - 1, R_cp, 1e-4)});
    expect = D * expect;
    EXPECT_TRUE(e.measured);
    EXPECT_EQ(e.cameras_used, 1);
    EXPECT_LT(angle(e.R_BS, expect), 1e-9) << "frame " << k;
    EXPECT_NEAR(e.cov(0, 0), 1e-8, 1e-12);
  }
}

TEST(ImageAttitude, AFrameNobodyMeasuredHoldsStillWithTheUnmeasuredSigma) {
  const core::CameraModel cam = make_camera();
  ImageAttitudeConfig cfg;
  cfg.unmeasured_sigma_mrad = 3.0;
  ImageAttitude a(cfg);
  a.update(10, {});
  const Eigen::Matrix3d R_cp = Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const auto e1 = a.update(11, {camera_with(cam, 10, R_cp, 1e-4)});
  ASSERT_TRUE(e1.measured);
  // A rotation measured from another frame than the last one is not this frame's increment.
  const auto e2 = a.update(12, {camera_with(cam, 7, R_cp, 1e-4)});
  EXPECT_FALSE(e2.measured);
  EXPECT_LT(angle(e2.R_BS, e1.R_BS), 1e-12);
  EXPECT_NEAR(std::sqrt(e2.cov(1, 1)), 3e-3, 1e-12);
  // A rotation without a usable covariance is not used either.
  CameraDetections bad = camera_with(cam, 12, R_cp, 0.0);
  bad.image_rotation->cov(0, 0) = std::nan("");
  EXPECT_FALSE(a.update(13, {bad}).measured);
  // reset(): a new stabilised frame.
  a.reset();
  EXPECT_LT(angle(a.update(14, {}).R_BS, Eigen::Matrix3d::Identity()), 1e-12);
}

TEST(ImageAttitude, TwoCamerasAreAveragedByTheirInformation) {
  const core::CameraModel left = make_camera(-30.0), right = make_camera(30.0);
  ImageAttitudeConfig cfg;
  cfg.registration_floor_mrad = 0.0;
  ImageAttitude a(cfg);
  a.update(0, {});
  auto in_camera = [](const core::CameraModel& c, double yaw) {
    const Eigen::Matrix3d D = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return Eigen::Matrix3d(c.R_CB() * D * c.R_CB().transpose());
  };
  // 10 mrad and 20 mrad of yaw, the second with four times the variance: mean 12 mrad.
  const auto e = a.update(1, {camera_with(left, 0, in_camera(left, 0.010), 1e-3),
                              camera_with(right, 0, in_camera(right, 0.020), 2e-3)});
  EXPECT_EQ(e.cameras_used, 2);
  const Eigen::AngleAxisd aa(e.R_BS);
  EXPECT_NEAR(aa.angle() * aa.axis().z(), 0.012, 1e-6);
}

}  // namespace
}  // namespace aotrack::tracking
