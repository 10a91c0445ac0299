#include "flare/sun_in_camera.h"

#include <gtest/gtest.h>

#include <random>

#include "core/angles.h"
#include "core/rotation.h"

namespace aotrack::flare {
namespace {

using core::deg2rad;
using core::rad2deg;

Eigen::Vector3d ned_dir(double az_deg, double el_deg) {
  const double a = deg2rad(az_deg);
  const double e = deg2rad(el_deg);
  return {std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), -std::sin(e)};
}

core::CameraModel forward_camera() {
  return core::CameraModel(core::Intrinsics::from_hfov(1024, 768, deg2rad(60)),
                           core::R_CB_from_mount({}));
}

TEST(SunInCamera, SunAheadIsAtThePrincipalPoint) {
  const auto s = sun_in_camera(
      ned_dir(90, 0), core::R_BN_from_euler(core::EulerZYX::from_deg(0, 0, 90)), forward_camera());
  EXPECT_TRUE(s.image.in_image);
  EXPECT_NEAR(s.image.pixel.x(), 511.5, 1e-9);
  EXPECT_NEAR(s.image.pixel.y(), 383.5, 1e-9);
  EXPECT_NEAR(s.off_axis_rad, 0.0, 1e-9);
}

TEST(SunInCamera, AlphaOfAHorizonSunEqualsTheRollAngle) {
  // A sun on the horizon beta off the nose, with the aircraft rolled by phi: alpha = phi exactly
  // (the horizon tilts by the roll angle in the image).
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> roll(-60, 60), beta(5, 25);
  for (int i = 0; i < 500; ++i) {
    const double phi = roll(rng);
    const double b = beta(rng);
    const auto s =
        sun_in_camera(ned_dir(b, 0), core::R_BN_from_euler(core::EulerZYX::from_deg(phi, 0, 0)),
                      forward_camera());
    EXPECT_NEAR(rad2deg(core::line_angle_diff(s.line.alpha_rad, deg2rad(phi))), 0, 1e-9);
    // The positive side points along (cos alpha, -sin alpha), i.e. into the upper half of the
    // image: a sun to the right is on it when the right wing is down (alpha = phi >= 0).
    EXPECT_EQ(s.line.side, phi >= 0 ? core::LineSide::kPositive : core::LineSide::kNegative);
  }
}

TEST(SunInCamera, SunBehindTheCameraStillGivesALine) {
  // Sun behind and above: camera sees the line vertical, source behind.
  const auto s = sun_in_camera(ned_dir(180, 30), core::R_BN_from_euler({}), forward_camera());
  EXPECT_TRUE(s.line.behind);
  EXPECT_FALSE(s.image.in_image);
  EXPECT_NEAR(rad2deg(s.line.alpha_rad), 90, 1e-9);
  EXPECT_NEAR(rad2deg(s.off_axis_rad), 150, 1e-9);
}

TEST(SunInCamera, CameraMountIsApplied) {
  // A camera yawed 30 deg right sees a sun at azimuth 30 straight ahead.
  const core::CameraModel right(core::Intrinsics::from_hfov(1024, 768, deg2rad(60)),
                                core::R_CB_from_mount(core::EulerZYX::from_deg(0, 0, 30)));
  const auto s = sun_in_camera(ned_dir(30, 0), core::R_BN_from_euler({}), right);
  EXPECT_NEAR(s.off_axis_rad, 0, 1e-9);
}

}  // namespace
}  // namespace aotrack::flare
