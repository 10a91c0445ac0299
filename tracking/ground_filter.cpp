#include "tracking/ground_filter.h"

#include <cmath>
#include <cstdio>

#include "core/geodesy.h"
#include "tracking/bearing.h"

namespace aotrack::tracking {

FilterVerdict ground_filter(const std::vector<HitRecord*>& hits, TerrainQuery& terrain,
                            const GroundFilterConfig& config) {
  FilterVerdict v;
  std::vector<HitRecord*> nav;
  for (HitRecord* h : hits) {
    if (h->nav_valid) nav.push_back(h);
  }
  if (static_cast<int>(nav.size()) < config.min_hits) return v;
  std::vector<HitRecord*> ground;
  Eigen::Vector3d G = Eigen::Vector3d::Zero();
  for (HitRecord* h : nav) {
    if (h->ground == HitRecord::Ground::kNotComputed) {
      const auto g = terrain.intersect(h->ownship, h->ray_ned);
      h->ground = g ? HitRecord::Ground::kHit : HitRecord::Ground::kMiss;
      if (g) h->ground_ecef = *g;
    }
    if (h->ground == HitRecord::Ground::kHit) {
      ground.push_back(h);
      G += h->ground_ecef;
    }
  }
  const double fraction = static_cast<double>(ground.size()) / static_cast<double>(nav.size());
  if (ground.empty() || fraction < config.min_terrain_fraction) {
    v.decision = Decision::kPass;  // mostly against the sky
    return v;
  }
  G /= static_cast<double>(ground.size());
  // Rays in ECEF, so that directions from different positions compare in one frame.
  std::vector<Eigen::Vector3d> rays, to_g;
  Eigen::Vector3d ray_sum = Eigen::Vector3d::Zero();
  for (const HitRecord* h : ground) {
    const Eigen::Matrix3d R_EN = core::R_NE(h->ownship.lat_rad, h->ownship.lon_rad).transpose();
    rays.push_back((R_EN * h->ray_ned).normalized());
    to_g.push_back((G - h->ownship_ecef).normalized());
    ray_sum += rays.back();
  }
  const Eigen::Vector3d ray_mean = ray_sum.normalized();
  double sa = 0.0, so = 0.0;
  for (std::size_t k = 0; k < rays.size(); ++k) {
    const double ea = angle_between(rays[k], to_g[k]);
    const double eo = angle_between(rays[k], ray_mean);
    sa += ea * ea;
    so += eo * eo;
  }
  const double n = static_cast<double>(rays.size());
  v.artifact_residual = std::sqrt(sa / n) * 1e3;
  v.object_residual = std::sqrt(so / n) * 1e3;
  const double parallax = angle_between(to_g.front(), to_g.back()) * 1e3;
  const double range = (G - ground.back()->ownship_ecef).norm();
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "fixed-ground residual %.2f mrad, fixed-bearing residual %.2f mrad, parallax "
                "%.2f mrad, ground at %.0f m, %zu of %zu rays on terrain",
                v.artifact_residual, v.object_residual, parallax, range, ground.size(), nav.size());
  v.detail = buf;
  if (v.artifact_residual > config.max_residual_mrad) {
    v.decision = Decision::kPass;
  } else if (parallax >= config.min_parallax_mrad &&
             v.object_residual >= config.min_parallax_ratio * v.artifact_residual) {
    v.decision = Decision::kReject;
  }
  return v;
}

}  // namespace aotrack::tracking
