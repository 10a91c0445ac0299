#pragma once
// TerrainQuery over the terrain module: ray-terrain intersection with a DTM
// (terrain::intersect_terrain), or, without a DTM, with the WGS84 ellipsoid raised by a given
// surface height (terrain::intersect_ellipsoid). A ray that leaves the DTM's coverage before
// meeting ground counts as no hit. Holds its own DtmSampler: one instance per thread.

#include <memory>

#include "terrain/dtm.h"
#include "terrain/ray_terrain.h"
#include "tracking/terrain_query.h"

namespace aotrack::pipeline {

class DtmTerrainQuery : public tracking::TerrainQuery {
 public:
  // With a DTM (not null).
  DtmTerrainQuery(std::shared_ptr<const terrain::Dtm> dtm, const terrain::RayOptions& options);
  // Without one: the ellipsoid at surface_height_m.
  DtmTerrainQuery(double surface_height_m, const terrain::RayOptions& options);

  std::optional<Eigen::Vector3d> intersect(const core::Geodetic& observer,
                                           const Eigen::Vector3d& dir_ned) override;

 private:
  std::unique_ptr<terrain::DtmSampler> sampler_;
  terrain::RayOptions options_;
  double surface_height_m_ = 0.0;
};

}  // namespace aotrack::pipeline
