#include "sim/flare_layout.h"

#include <algorithm>
#include <cmath>

#include "sim/hash_noise.h"

namespace aotrack::sim {

FlareLayout layout_flare(const FlareModel& model, const core::CameraModel& camera,
                         const Eigen::Vector3d& sun_cam, std::uint64_t camera_seed) {
  FlareLayout f;
  const core::Intrinsics& k = camera.intrinsics();
  const Eigen::Vector3d s = sun_cam.normalized();
  f.off_axis_rad = std::acos(std::clamp(s.z(), -1.0, 1.0));
  if (!(s.z() > 1e-3)) return f;
  f.sun_in_front = true;
  // The same image point core::CameraModel::flare_line uses for alpha.
  const core::Projection p = camera.project(s);
  const double xn = s.x() / s.z();
  const double yn = s.y() / s.z();
  if (std::hypot(xn, yn) <= 1.2 * camera.max_normalised_radius()) {
    f.sun_px = p.pixel;
  } else {
    f.sun_px = camera.project_pinhole(s);
  }
  f.outside_rad = camera.angle_outside_fov(s);
  const double theta_edge = f.off_axis_rad - f.outside_rad;
  if (f.outside_rad <= 0.0) {
    f.ghost_gain = 0.6 + 0.4 * f.off_axis_rad / theta_edge;
  } else if (model.outside_fov_rad > 0.0 && f.outside_rad < model.outside_fov_rad) {
    const double u = f.outside_rad / model.outside_fov_rad;
    f.ghost_gain = 1.0 - u * u * (3.0 - 2.0 * u);
  }
  const std::vector<GhostSpec> ghosts = model.ghosts.empty() ? default_ghosts() : model.ghosts;
  double max_lever = 1e-9;
  for (const GhostSpec& g : ghosts)
    max_lever = std::max(max_lever, std::abs(1.0 - g.magnification));
  const double dir = 6.283185307179586 * uniform01(hash_keys(camera_seed, 0x64656365ULL));
  f.decentring_px =
      (model.decentring_px / max_lever) * Eigen::Vector2d(std::cos(dir), std::sin(dir));
  const double gain = model.strength * f.ghost_gain;
  if (!(gain > 0.0)) return f;
  const Eigen::Vector2d c{k.cx, k.cy};
  for (std::size_t i = 0; i < ghosts.size(); ++i) {
    const GhostSpec& g = ghosts[i];
    GhostInstance gi;
    gi.index = static_cast<int>(i);
    gi.magnification = g.magnification;
    gi.centre_px = c + g.magnification * (f.sun_px - c) + (1.0 - g.magnification) * f.decentring_px;
    gi.radius_px = g.radius_frac * k.width;
    gi.intensity = g.intensity * gain;
    gi.blades = g.blades;
    gi.rotation_rad = g.rotation_rad;
    gi.rim = g.rim;
    if (gi.intensity < 1e-4) continue;
    const double r = gi.radius_px + 2.0;
    if (gi.centre_px.x() + r < -0.5 || gi.centre_px.x() - r > k.width - 0.5 ||
        gi.centre_px.y() + r < -0.5 || gi.centre_px.y() - r > k.height - 0.5) {
      continue;
    }
    f.ghosts.push_back(gi);
  }
  return f;
}

}  // namespace aotrack::sim
