#include "flare/sun_in_camera.h"

#include <algorithm>
#include <cmath>

namespace aotrack::flare {

SunInCamera sun_in_camera(const Eigen::Vector3d& sun_ned, const Eigen::Matrix3d& R_BN,
                          const core::CameraModel& camera) {
  SunInCamera s;
  s.dir_cam = (camera.R_CB() * (R_BN * sun_ned)).normalized();
  s.image = camera.project(s.dir_cam);
  s.line = camera.flare_line(s.dir_cam);
  s.off_axis_rad = std::acos(std::clamp(s.dir_cam.z(), -1.0, 1.0));
  return s;
}

}  // namespace aotrack::flare
