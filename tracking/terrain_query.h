#pragma once
// The ground-clutter filter's view of the terrain: where a line of sight first meets the ground.
// An interface so that tests can give the tracker a synthetic terrain and the pipeline a DTM
// (pipeline/dtm_terrain_query.h). Implementations may keep per-thread caches: one instance per
// tracker, called from the tracker's thread only.

#include <Eigen/Core>
#include <optional>

#include "core/geodesy.h"

namespace aotrack::tracking {

class TerrainQuery {
 public:
  virtual ~TerrainQuery() = default;
  // The first ground point along the ray from `observer` (altitude in the terrain's vertical
  // datum) in direction dir_ned (unit), in ECEF [m]; nullopt when the ray meets no ground within
  // range or the terrain there is unknown.
  virtual std::optional<Eigen::Vector3d> intersect(const core::Geodetic& observer,
                                                   const Eigen::Vector3d& dir_ned) = 0;
};

}  // namespace aotrack::tracking
