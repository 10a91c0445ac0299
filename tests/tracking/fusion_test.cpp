#include "tracking/fusion.h"

#include <gtest/gtest.h>

#include "core/flare_observation.h"
#include "scene.h"
#include "tracking/bearing.h"
#include "tracking/measurement_noise.h"

namespace aotrack::tracking {
namespace {

using test::detection_at;
using test::make_camera;

TEST(Fusion, MergesBothDetectorsOnOneObjectAndKeepsSeparateObjectsApart) {
  const core::CameraModel cam = make_camera();
  CameraDetections c;
  c.camera_id = "cam0";
  c.camera = cam;
  c.detections = {
      detection_at(cam, {400.0, 300.0}, 8.0, core::DetectorId::kMorphological),
      detection_at(cam, {401.5, 300.5}, 6.0, core::DetectorId::kDifferencing),
      detection_at(cam, {420.0, 300.0}, 5.0, core::DetectorId::kDifferencing),
  };
  const FusionConfig fc;
  const NoiseConfig nc;
  FusionStats st;
  const auto m =
      fuse_detections({c}, Eigen::Matrix3d::Identity(), fc, nc, attitude_covariance(nc), &st);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(st.detections, 3);
  const Measurement& both = m[0].detection_count == 2 ? m[0] : m[1];
  EXPECT_EQ(both.detectors, detector_bit(core::DetectorId::kMorphological) |
                                detector_bit(core::DetectorId::kDifferencing));
  EXPECT_NEAR(both.score, std::hypot(8.0, 6.0), 1e-12);
  // Score-weighted centroid.
  EXPECT_NEAR(both.primary().pixel.x(), (8 * 400.0 + 6 * 401.5) / 14, 1e-9);
  const Eigen::Vector3d ray_cam = *cam.pixel_to_ray(both.primary().pixel);
  EXPECT_LT(angle_between(both.ray_ned, cam.R_CB().transpose() * ray_cam), 1e-6);
}

TEST(Fusion, MergesOneObjectSeenByTwoOverlappingCameras) {
  const core::CameraModel left = make_camera(-20.0), right = make_camera(20.0);
  const Eigen::Vector3d d_ned = ned_from_azel(core::deg2rad(2.0), core::deg2rad(1.0));
  const core::FrameMeta meta =
      test::meta_at(test::kT0, core::EulerZYX::from_deg(3, 1, 0), test::ownship_at(0));
  const Eigen::Matrix3d R_BN = meta.q_BN.toRotationMatrix();
  std::vector<CameraDetections> cams(2);
  cams[0].camera_id = "left";
  cams[0].camera = left;
  cams[0].detections = {detection_at(left, test::pixel_of(left, meta, d_ned), 9.0)};
  cams[1].camera_id = "right";
  cams[1].camera = right;
  cams[1].detections = {detection_at(right, test::pixel_of(right, meta, d_ned), 7.0)};
  FusionStats st;
  const auto m = fuse_detections(cams, R_BN, FusionConfig{}, NoiseConfig{},
                                 attitude_covariance(NoiseConfig{}), &st);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(st.cross_camera_merges, 1);
  ASSERT_EQ(m[0].views.size(), 2u);
  EXPECT_EQ(m[0].primary().camera, 0);  // the stronger view
  EXPECT_LT(angle_between(m[0].ray_ned, d_ned), 1e-6);
}

TEST(Fusion, ADetectionWhoseBoxReachesAFlareDiscIsMaskedOnlyItsCentreCountsAsInside) {
  const core::CameraModel cam = make_camera();
  CameraDetections c;
  c.camera_id = "cam0";
  c.camera = cam;
  auto flare = std::make_shared<core::FlareObservation>();
  flare->mask.width = cam.intrinsics().width;
  flare->mask.height = cam.intrinsics().height;
  flare->mask.discs = {{Eigen::Vector2d(400.0, 300.0), 7.0}};
  c.flare = flare;
  auto sized = [&](Eigen::Vector2d px, double size) {
    core::Detection d = detection_at(cam, px);
    d.size_px = size;
    return d;
  };
  c.detections = {
      sized({404.0, 300.0}, 3.0),  // centre inside the disc
      sized({409.0, 360.0}, 3.0),  // far away
      sized({409.0, 300.0}, 6.0),  // centre 9 px out, box (3 px half size) reaches the disc
      sized({409.0, 240.0}, 3.0),  // far away
  };
  FusionConfig fc;
  fc.cluster_radius_px = 2.0;
  const NoiseConfig nc;
  const auto m = fuse_detections({c}, Eigen::Matrix3d::Identity(), fc, nc, attitude_covariance(nc));
  ASSERT_EQ(m.size(), 4u);
  int masked = 0, centre_inside = 0;
  for (const Measurement& x : m) {
    const Eigen::Vector2d p = x.primary().pixel;
    masked += x.in_flare_mask();
    centre_inside += x.centre_in_flare_mask();
    if ((p - Eigen::Vector2d(404, 300)).norm() < 1) {
      EXPECT_TRUE(x.in_flare_mask() && x.centre_in_flare_mask());
    }
    if ((p - Eigen::Vector2d(409, 300)).norm() < 1) {
      EXPECT_TRUE(x.in_flare_mask());
      EXPECT_FALSE(x.centre_in_flare_mask());
    }
  }
  EXPECT_EQ(masked, 2);
  EXPECT_EQ(centre_inside, 1);
}

TEST(Fusion, MeasurementCovarianceIsPixelNoisePlusAttitude) {
  const core::CameraModel cam = make_camera();
  const double f = cam.intrinsics().fx;
  const Eigen::Vector2d centre(cam.intrinsics().cx, cam.intrinsics().cy);
  NoiseConfig nc;
  nc.pixel_sigma_px = 1.0;
  nc.roll_sigma_deg = nc.pitch_sigma_deg = nc.yaw_sigma_deg = 0.0;
  const auto cov_cam = pixel_ray_covariance(cam, centre, nc.pixel_sigma_px);
  ASSERT_TRUE(cov_cam);
  const Eigen::Vector3d ray = *cam.pixel_to_ray(centre);
  const Eigen::Matrix3d R_BN = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d c = bearing_covariance_ned(*cov_cam, ray, cam, R_BN, attitude_covariance(nc));
  const Eigen::Vector3d fwd(1, 0, 0);  // the optical axis in NED at zero attitude
  Eigen::Matrix2d t = project_covariance(frame_around(fwd), c);
  EXPECT_NEAR(t(0, 0), 1.0 / (f * f), 1e-3 / (f * f));
  EXPECT_NEAR(t(1, 1), 1.0 / (f * f), 1e-3 / (f * f));
  // Looking forward, pitch and yaw errors move the ray; roll does not.
  nc.pixel_sigma_px = 1e-9;
  nc.yaw_sigma_deg = 0.1;
  c = bearing_covariance_ned(*pixel_ray_covariance(cam, centre, 1e-9), ray, cam, R_BN,
                             attitude_covariance(nc));
  t = project_covariance(frame_around(fwd), c);
  EXPECT_NEAR(t.trace(), std::pow(core::deg2rad(0.1), 2), 1e-12);
  nc.yaw_sigma_deg = 0.0;
  nc.roll_sigma_deg = 0.1;
  c = bearing_covariance_ned(*pixel_ray_covariance(cam, centre, 1e-9), ray, cam, R_BN,
                             attitude_covariance(nc));
  EXPECT_LT(project_covariance(frame_around(fwd), c).trace(), 1e-12);
}

}  // namespace
}  // namespace aotrack::tracking
