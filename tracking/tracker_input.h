#pragma once
// What the tracker consumes for one frame: the pose at the frame's time and, for every camera,
// its model, the detections of both detectors and (when the flare stage ran) its flare line and
// mask.
// Time comes in with the frame; the tracker has no clock of its own. Plain values.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/camera.h"
#include "core/detection.h"
#include "core/flare_observation.h"
#include "core/meta_feed.h"
#include "core/time.h"
#include "tracking/measurement.h"

namespace aotrack::tracking {

// The rotation of one camera between its previous frame and this one, measured from the images
// (the differencing detector's registration). It lets the tracker take the frame-to-frame
// jitter out of the attitude source (tracking/attitude_aiding.h).
struct ImageRotation {
  std::int64_t previous_frame_index = -1;  // the frame it was measured from
  // Previous camera axes -> current camera axes.
  Eigen::Matrix3d R_current_previous = Eigen::Matrix3d::Identity();
  // Of its small-angle error about the camera axes [rad^2].
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
};

struct CameraDetections {
  std::string camera_id;
  core::CameraModel camera;                 // intrinsics and R_CB
  std::vector<core::Detection> detections;  // both detectors, any order
  // The flare stage's line and mask for this camera and frame; null when it did not run (no
  // flare filter, or a camera without flare processing).
  std::shared_ptr<const core::FlareObservation> flare;
  // The camera's rotation since its previous frame from the images; empty when not measured
  // (first frame, differencing off, too little texture).
  std::optional<ImageRotation> image_rotation;
};

struct TrackerInput {
  std::int64_t frame_index = 0;
  core::UtcNs utc_ns = 0;  // mid-exposure; frames must come in increasing time
  // Pose at utc_ns. Without a valid attitude the frame's detections cannot be stabilised: the
  // tracks are predicted and no measurement is used. Without nav the ground filter skips it.
  core::FrameMeta meta;
  std::vector<CameraDetections> cameras;
  // The fusion stage's objects of these cameras' detections (tracking/fusion.h,
  // cluster_detections); empty: the tracker clusters the detections itself.
  std::optional<std::vector<CameraObject>> objects;
};

}  // namespace aotrack::tracking
