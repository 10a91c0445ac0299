#include "tracking/static_filter.h"

#include <cstdio>

#include "tracking/filter_geometry.h"

namespace aotrack::tracking {

FilterVerdict static_filter(const std::vector<const HitRecord*>& hits,
                            const core::CameraModel& camera, const StaticFilterConfig& config) {
  FilterVerdict v;
  if (static_cast<int>(hits.size()) < config.min_hits) return v;
  std::vector<Eigen::Vector2d> pixels;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const HitRecord* h : hits) {
    pixels.push_back(h->pixel);
    mean += h->pixel;
  }
  mean /= static_cast<double>(pixels.size());
  const std::vector<Eigen::Vector2d> fixed(pixels.size(), mean);
  const auto world = world_fixed_pixels(hits, camera);
  if (!world) return v;
  v.artifact_residual = rms_distance(pixels, fixed);
  v.object_residual = rms_distance(pixels, *world);
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "image-fixed residual %.2f px, fixed-direction residual %.2f px over %zu hits",
                v.artifact_residual, v.object_residual, hits.size());
  v.detail = buf;
  if (v.artifact_residual > config.max_image_spread_px) {
    v.decision = Decision::kPass;
  } else if (v.object_residual >= config.min_world_motion_px &&
             v.object_residual >= config.min_motion_ratio * v.artifact_residual) {
    v.decision = Decision::kReject;
  }
  return v;
}

}  // namespace aotrack::tracking
