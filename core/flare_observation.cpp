#include "core/flare_observation.h"

#include <algorithm>

namespace aotrack::core {

bool FlareMask::contains(const Eigen::Vector2d& uv) const { return touches(uv, 0.0); }

bool FlareMask::touches(const Eigen::Vector2d& uv, double radius_px) const {
  for (const auto& d : discs) {
    const double r = d.radius_px + std::max(radius_px, 0.0);
    if ((uv - d.centre_px).squaredNorm() <= r * r) return true;
  }
  return false;
}

}  // namespace aotrack::core
