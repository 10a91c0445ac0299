#pragma once
// Where the lens-flare ghosts of a camera lie for a given sun direction: each ghost k is centred
// at c + m_k (s - c) + (1 - m_k) delta, with s the sun's image point, c the principal point and
// delta the lens decentring (a fixed offset of the ghosts' optical axis, the same for every
// ghost of a camera, sized so that no ghost is farther than FlareModel::decentring_px from the
// ideal line through s and c). Ghost intensity scales with the sun's off-axis angle and fades
// out when the sun is more than FlareModel::outside_fov_rad outside the field of view.
//
// Pixels follow core/camera.h. Pure functions; thread-safe.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/camera.h"
#include "sim/scenario.h"

namespace aotrack::sim {

struct GhostInstance {
  int index = 0;  // into the ghost list of the model
  Eigen::Vector2d centre_px{0, 0};
  double radius_px = 0.0;
  double magnification = 0.0;
  double intensity = 0.0;  // peak added radiance [full scale]
  int blades = 0;
  double rotation_rad = 0.0;
  double rim = 0.0;
};

struct FlareLayout {
  bool sun_in_front = false;
  Eigen::Vector2d sun_px{0, 0};  // image of the sun (distorted where the model is valid)
  double off_axis_rad = 0.0;
  double outside_rad = 0.0;             // how far outside the field of view (<= 0 inside)
  double ghost_gain = 0.0;              // the off-axis factor applied to every ghost
  Eigen::Vector2d decentring_px{0, 0};  // delta
  std::vector<GhostInstance> ghosts;    // only those with a visible intensity
};

// sun_cam: unit vector toward the sun in the camera frame. camera_seed: selects the decentring
// direction (a property of the lens, constant over a flight).
FlareLayout layout_flare(const FlareModel& model, const core::CameraModel& camera,
                         const Eigen::Vector3d& sun_cam, std::uint64_t camera_seed);

}  // namespace aotrack::sim
