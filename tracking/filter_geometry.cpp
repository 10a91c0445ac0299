#include "tracking/filter_geometry.h"

#include <cmath>

namespace aotrack::tracking {

std::optional<Eigen::Vector2d> project_ned(const core::CameraModel& camera,
                                           const Eigen::Matrix3d& R_CN, const Eigen::Vector3d& d) {
  const core::Projection p = camera.project(R_CN * d);
  if (p.behind) return std::nullopt;
  return p.pixel;
}

Eigen::Vector3d mean_ray(const std::vector<const HitRecord*>& hits) {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (const HitRecord* h : hits) s += h->ray_ned;
  return s.normalized();
}

std::optional<std::vector<Eigen::Vector2d>> world_fixed_pixels(
    const std::vector<const HitRecord*>& hits, const core::CameraModel& camera) {
  const Eigen::Vector3d d = mean_ray(hits);
  std::vector<Eigen::Vector2d> out;
  out.reserve(hits.size());
  for (const HitRecord* h : hits) {
    const auto p = project_ned(camera, h->R_CN, d);
    if (!p) return std::nullopt;
    out.push_back(*p);
  }
  return out;
}

double rms_distance(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b) {
  if (a.empty() || a.size() != b.size()) return 0.0;
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]).squaredNorm();
  return std::sqrt(s / static_cast<double>(a.size()));
}

}  // namespace aotrack::tracking
