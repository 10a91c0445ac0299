#pragma once
// A fused measurement: one object seen in one frame, after the detections of both detectors (and
// of cameras with overlapping fields of view) were merged. Its bearing is a unit ray in NED.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/detection.h"

namespace aotrack::tracking {

// Bit of Measurement::detectors for a detector.
constexpr std::uint8_t detector_bit(core::DetectorId d) {
  return static_cast<std::uint8_t>(1u << static_cast<unsigned>(d));
}

// Where the object was seen in one camera.
struct MeasurementView {
  int camera = 0;               // index into TrackerInput::cameras
  Eigen::Vector2d pixel{0, 0};  // fused centroid [px]
  // The view's box (half its size about its centroid) reaches into a disc of its camera's flare
  // mask: the detectors do not look under the mask, so the part of a ghost larger than its disc
  // that lies outside is detected there. Such a view updates no track and starts none.
  bool in_flare_mask = false;
  // Its centroid lies inside a disc: the evidence the flare-mask rejection counts (a real
  // aircraft passing a disc only grazes it for a frame or two longer than it covers it).
  bool centre_in_flare_mask = false;
};

struct Measurement {
  Eigen::Vector3d ray_ned{1, 0, 0};                   // unit bearing, NED
  Eigen::Matrix3d cov_ned = Eigen::Matrix3d::Zero();  // bearing covariance (rank 2) [rad^2]
  std::vector<MeasurementView> views;                 // views[0] is the primary (strongest) view
  double size_px = 0.0;                               // largest detection size [px]
  double extent_px = 0.0;  // largest measured extent (core::Detection::extent_px); 0: none
  double contrast = 0.0;   // largest contrast [DN]
  core::Polarity polarity = core::Polarity::kDark;  // of the strongest detection
  // Combined score: the strongest detection's score of each detector, added in quadrature
  // (independent evidence); dimensionless.
  double score = 0.0;
  std::uint8_t detectors = 0;  // detector_bit() of every detector that contributed
  int detection_count = 0;     // detections merged

  const MeasurementView& primary() const { return views.front(); }
  // True when any view is in its camera's flare mask (MeasurementView::in_flare_mask).
  bool in_flare_mask() const;
  // True when any view's centroid lies inside a disc of its camera's mask.
  bool centre_in_flare_mask() const;
};

// One object in one camera, before the frame's attitude puts it into NED: the fusion stage's
// merge of both detectors' detections (and fragments of one blob) within cluster_radius_px
// (tracking/fusion.h), with its camera ray and that ray's covariance from the pixel noise.
// `m` holds the attributes; its ray_ned, cov_ned and views are set with the attitude.
struct CameraObject {
  int camera = 0;  // index into TrackerInput::cameras
  Eigen::Vector2d pixel{0, 0};
  Eigen::Vector3d ray_cam{0, 0, 1};
  Eigen::Matrix3d cov_cam = Eigen::Matrix3d::Zero();  // of ray_cam [rad^2]
  Measurement m;
};

}  // namespace aotrack::tracking
