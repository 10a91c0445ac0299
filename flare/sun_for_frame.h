#pragma once
// The sun in a camera for one frame: SPA position at the frame's UTC instant and place, rotated
// by the frame's attitude and the camera mount (paper Section II-A.2). Delta T comes from the
// Espenak-Meeus polynomial and the atmosphere is the SPA default unless given.

#include <Eigen/Core>

#include "core/camera.h"
#include "core/time.h"
#include "flare/sun_in_camera.h"
#include "flare/sun_position.h"

namespace aotrack::flare {

// obs: geodetic position (lat/lon [deg], elevation [m]); R_BN: attitude (NED -> body).
SunInCamera sun_for_frame(core::UtcNs t, const SunObserver& obs, const Eigen::Matrix3d& R_BN,
                          const core::CameraModel& camera, double delta_ut1_s = 0.0,
                          const Atmosphere& atm = Atmosphere{});

}  // namespace aotrack::flare
