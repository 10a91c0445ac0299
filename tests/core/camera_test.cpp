#include "core/camera.h"

#include <gtest/gtest.h>

#include <random>

#include "core/angles.h"

namespace aotrack::core {
namespace {

Intrinsics distorted_8mp() {
  Intrinsics k;
  k.width = 3296;
  k.height = 2472;
  k.fx = 2850.0;
  k.fy = 2852.5;
  k.cx = 1660.3;
  k.cy = 1228.9;
  k.distortion = {-0.21, 0.09, 0.0007, -0.0004, -0.015};
  return k;
}

TEST(Camera, PixelRayRoundTripWithDistortionUnder001px) {
  const CameraModel cam(distorted_8mp(), Eigen::Matrix3d::Identity());
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-0.5, 3295.5), v(-0.5, 2471.5);
  double worst = 0;
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector2d px(u(rng), v(rng));
    const auto ray = cam.pixel_to_ray(px);
    ASSERT_TRUE(ray.has_value()) << px.transpose();
    EXPECT_NEAR(ray->norm(), 1.0, 1e-12);
    const Projection p = cam.project(*ray);
    ASSERT_FALSE(p.behind);
    EXPECT_TRUE(p.in_image);
    worst = std::max(worst, (p.pixel - px).norm());
  }
  EXPECT_LT(worst, 0.01);
}

TEST(Camera, ProjectionFlags) {
  const CameraModel cam(Intrinsics::from_hfov(640, 480, deg2rad(60)), Eigen::Matrix3d::Identity());
  EXPECT_TRUE(cam.project({0, 0, -1}).behind);
  EXPECT_FALSE(cam.project({0, 0, 1}).behind);
  EXPECT_TRUE(cam.project({0, 0, 1}).in_image);
  EXPECT_FALSE(cam.project({1, 0, 1}).in_image);  // 45 deg right, outside a 60 deg HFOV
  const Projection centre = cam.project({0, 0, 1});
  EXPECT_NEAR(centre.pixel.x(), 319.5, 1e-12);
  EXPECT_NEAR(centre.pixel.y(), 239.5, 1e-12);
  // Edge of the field: 30 deg right lands on the right image edge.
  const Projection edge = cam.project({std::tan(deg2rad(30)), 0, 1});
  EXPECT_NEAR(edge.pixel.x(), 639.5, 1e-9);
}

TEST(Camera, AlphaConvention) {
  const CameraModel cam(Intrinsics::from_hfov(640, 480, deg2rad(60)), Eigen::Matrix3d::Identity());
  auto alpha_deg = [&](Eigen::Vector3d d) { return rad2deg(cam.flare_line(d).alpha_rad); };
  // Right of centre: horizontal line, alpha 0, positive side.
  EXPECT_NEAR(alpha_deg({0.2, 0, 1}), 0, 1e-9);
  EXPECT_EQ(cam.flare_line({0.2, 0, 1}).side, LineSide::kPositive);
  // Left of centre: the same line, the other side.
  EXPECT_NEAR(alpha_deg({-0.2, 0, 1}), 0, 1e-9);
  EXPECT_EQ(cam.flare_line({-0.2, 0, 1}).side, LineSide::kNegative);
  // Up on screen (camera -y): vertical line, 90 deg.
  EXPECT_NEAR(alpha_deg({0, -0.2, 1}), 90, 1e-9);
  EXPECT_EQ(cam.flare_line({0, -0.2, 1}).side, LineSide::kPositive);
  // Up and to the right: a line rising to the right has a small positive alpha.
  EXPECT_NEAR(alpha_deg({0.2, -0.02, 1}), rad2deg(std::atan2(0.02, 0.2)), 1e-9);
  // Up-left at 45 deg on screen: 135 deg.
  EXPECT_NEAR(alpha_deg({-0.1, -0.1, 1}), 135, 1e-9);
  // Behind the camera, up-left components: still the line toward (-x, -y), 135 deg.
  EXPECT_NEAR(alpha_deg({-0.1, -0.1, -1}), 135, 1e-9);
  EXPECT_TRUE(cam.flare_line({-0.1, -0.1, -1}).behind);
  // Straight ahead: no line.
  EXPECT_EQ(cam.flare_line({0, 0, 1}).side, LineSide::kCentre);
  // Non-square pixels: alpha comes from pixels, not from the direction.
  Intrinsics k = Intrinsics::from_hfov(640, 480, deg2rad(60));
  k.fy = 2 * k.fx;
  const CameraModel tall(k, Eigen::Matrix3d::Identity());
  EXPECT_NEAR(rad2deg(tall.flare_line({0.1, -0.1, 1}).alpha_rad), rad2deg(std::atan(2.0)), 1e-9);
}

TEST(Camera, AlphaMatchesPixelFormulaProperty) {
  const CameraModel cam(distorted_8mp(), Eigen::Matrix3d::Identity());
  std::mt19937_64 rng(19);
  std::uniform_real_distribution<double> u(0, 3295), v(0, 2471);
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Vector2d px(u(rng), v(rng));
    const auto ray = cam.pixel_to_ray(px);
    ASSERT_TRUE(ray);
    const double expected = wrap_line_angle(std::atan2(-(px.y() - 1228.9), px.x() - 1660.3));
    if ((px - Eigen::Vector2d(1660.3, 1228.9)).norm() < 2.0) continue;
    EXPECT_LT(line_angle_diff(cam.flare_line(*ray).alpha_rad, expected), 1e-5);
    EXPECT_NEAR(alpha_of_pixel(px, 1660.3, 1228.9), expected, 1e-12);
  }
}

TEST(Camera, AngleOutsideTheFieldOfView) {
  // 90 deg horizontal field of view, 640 x 480: the right border is 45 deg off the axis.
  const CameraModel cam(Intrinsics::from_hfov(640, 480, deg2rad(90.0)), Eigen::Matrix3d::Identity());
  const double half_h = std::atan((cam.intrinsics().width * 0.5) / cam.intrinsics().fx);
  const double half_v = std::atan((cam.intrinsics().height * 0.5) / cam.intrinsics().fy);
  EXPECT_NEAR(cam.angle_outside_fov({0, 0, 1}), -half_h, 1e-3);  // azimuth 0: toward +x
  EXPECT_NEAR(cam.angle_outside_fov({std::tan(half_h), 0, 1}), 0.0, 1e-9);
  EXPECT_NEAR(cam.angle_outside_fov({1, 0, 0}), deg2rad(90.0) - half_h, 1e-9);
  EXPECT_NEAR(cam.angle_outside_fov({0, -1, 1}), deg2rad(45.0) - half_v, 1e-9);  // up
  EXPECT_NEAR(cam.angle_outside_fov({0, 0, -1}), deg2rad(180.0) - half_h, 1e-3);  // behind
  EXPECT_GT(cam.angle_outside_fov({-0.3, 0.2, -1}), deg2rad(90.0));
}

TEST(Camera, Validation) {
  Intrinsics k;
  EXPECT_NE(k.validate().find("width"), std::string::npos);
  EXPECT_TRUE(Intrinsics::from_hfov(640, 480, 1.0).validate().empty());
  k = distorted_8mp();
  k.fx = -1;
  EXPECT_NE(k.validate().find("fx"), std::string::npos);
}

}  // namespace
}  // namespace aotrack::core
