#include "pipeline/dtm_terrain_query.h"

namespace aotrack::pipeline {

DtmTerrainQuery::DtmTerrainQuery(std::shared_ptr<const terrain::Dtm> dtm,
                                 const terrain::RayOptions& options)
    : sampler_(std::make_unique<terrain::DtmSampler>(std::move(dtm))), options_(options) {}

DtmTerrainQuery::DtmTerrainQuery(double surface_height_m, const terrain::RayOptions& options)
    : options_(options), surface_height_m_(surface_height_m) {}

std::optional<Eigen::Vector3d> DtmTerrainQuery::intersect(const core::Geodetic& observer,
                                                          const Eigen::Vector3d& dir_ned) {
  const terrain::RayHit hit =
      sampler_ ? terrain::intersect_terrain(*sampler_, observer, dir_ned, options_)
               : terrain::intersect_ellipsoid(observer, dir_ned, options_, surface_height_m_);
  if (hit.status != terrain::RayStatus::kHit) return std::nullopt;
  return hit.ground_ecef;
}

}  // namespace aotrack::pipeline
