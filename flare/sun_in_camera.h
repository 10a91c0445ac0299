#pragma once
// The sun (or any far source) seen from a camera: its direction in the camera frame, its image,
// and the flare line alpha it predicts (the paper's Section II-A.2).

#include <Eigen/Core>

#include "core/camera.h"

namespace aotrack::flare {

struct SunInCamera {
  Eigen::Vector3d dir_cam{0, 0, 1};  // unit vector toward the sun, camera frame
  core::Projection image;            // its pixel (distorted), behind / in-image flags
  core::FlareLine line;              // predicted flare line through the principal point
  double off_axis_rad = 0.0;         // angle between the sun and the optical axis
};

// sun_ned: unit vector toward the sun in NED. R_BN: attitude (NED -> body). The camera carries
// R_CB (body -> camera).
SunInCamera sun_in_camera(const Eigen::Vector3d& sun_ned, const Eigen::Matrix3d& R_BN,
                          const core::CameraModel& camera);

}  // namespace aotrack::flare
