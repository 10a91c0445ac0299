#pragma once
// Synthetic scenes for the tracking tests: a camera, an ownship flying north with a scripted
// attitude, and detections placed where a world direction, a lens spot, a ground point or a
// flare ghost would be imaged.

#include <Eigen/Geometry>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "core/angles.h"
#include "core/camera.h"
#include "core/detection.h"
#include "core/geodesy.h"
#include "core/meta_feed.h"
#include "core/rotation.h"
#include "tracking/tracker_input.h"

namespace aotrack::tracking::test {

constexpr core::UtcNs kT0 = 1'700'000'000LL * core::kNsPerSecond;
constexpr core::UtcNs kFrameNs = 100'000'000;  // 10 Hz

inline core::CameraModel make_camera(double mount_yaw_deg = 0.0, int width = 1280, int height = 960,
                                     double hfov_deg = 60.0) {
  const core::Intrinsics k = core::Intrinsics::from_hfov(width, height, core::deg2rad(hfov_deg));
  return core::CameraModel(k, core::R_CB_from_mount(core::EulerZYX::from_deg(0, 0, mount_yaw_deg)));
}

inline core::Detection detection_at(const core::CameraModel& cam, const Eigen::Vector2d& px,
                                    double score = 10.0,
                                    core::DetectorId det = core::DetectorId::kMorphological) {
  core::Detection d;
  d.pixel = px.array().round().cast<int>();
  d.centroid_px = px;
  d.ray_cam = *cam.pixel_to_ray(px);
  d.size_px = 3;
  d.area_px = 6;
  d.contrast = 20;
  d.noise_sigma = 2;
  d.score = score;
  d.detector = det;
  return d;
}

// Ownship 2000 m above the ellipsoid at 47 N 8 E flying north at `speed_mps`.
inline core::Geodetic ownship_at(double t_s, double speed_mps = 60.0) {
  const core::LocalNed ned(core::Geodetic::from_deg(47.0, 8.0, 2000.0));
  return ned.geodetic_from_ned(Eigen::Vector3d(speed_mps * t_s, 0, 0));
}

inline core::FrameMeta meta_at(core::UtcNs t, const core::EulerZYX& att,
                               const core::Geodetic& pos) {
  core::FrameMeta m;
  m.utc_ns = t;
  m.nav_valid = true;
  m.attitude_valid = true;
  m.position = pos;
  m.q_BN = core::q_BN_from_euler(att);
  return m;
}

inline Eigen::Matrix3d R_CN(const core::CameraModel& cam, const core::FrameMeta& m) {
  return cam.R_CB() * m.q_BN.toRotationMatrix();
}

// Pixel of an NED direction.
inline Eigen::Vector2d pixel_of(const core::CameraModel& cam, const core::FrameMeta& m,
                                const Eigen::Vector3d& d_ned) {
  return cam.project(R_CN(cam, m) * d_ned).pixel;
}

inline TrackerInput frame_input(std::int64_t index, const core::FrameMeta& meta,
                                const core::CameraModel& cam,
                                std::vector<core::Detection> detections,
                                std::shared_ptr<const core::FlareObservation> flare = nullptr,
                                const std::string& camera_id = "cam0") {
  TrackerInput in;
  in.frame_index = index;
  in.utc_ns = meta.utc_ns;
  in.meta = meta;
  CameraDetections c;
  c.camera_id = camera_id;
  c.camera = cam;
  c.detections = std::move(detections);
  c.flare = std::move(flare);
  in.cameras.push_back(std::move(c));
  return in;
}

}  // namespace aotrack::tracking::test
