#pragma once
// What the tracker consumes for one frame: the pose at the frame's time and, for every camera,
// its model, the detections of both detectors and (when the flare stage ran) its flare result.
// Time comes in with the frame; the tracker has no clock of its own. Plain values.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/camera.h"
#include "core/detection.h"
#include "core/meta_feed.h"
#include "core/time.h"
#include "flare/flare_result.h"

namespace aotrack::tracking {

struct CameraDetections {
  std::string camera_id;
  core::CameraModel camera;                 // intrinsics and R_CB
  std::vector<core::Detection> detections;  // both detectors, any order
  // The flare stage's result for this camera and frame; null when it did not run (no flare
  // filter, or a camera without flare processing).
  std::shared_ptr<const flare::FlareResult> flare;
};

struct TrackerInput {
  std::int64_t frame_index = 0;
  core::UtcNs utc_ns = 0;  // mid-exposure; frames must come in increasing time
  // Pose at utc_ns. Without a valid attitude the frame's detections cannot be stabilised: the
  // tracks are predicted and no measurement is used. Without nav the ground filter skips it.
  core::FrameMeta meta;
  std::vector<CameraDetections> cameras;
};

}  // namespace aotrack::tracking
