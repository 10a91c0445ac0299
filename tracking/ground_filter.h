#pragma once
// Ground-clutter filter: a feature on the ground (a house, a field edge, a glint) stays at one
// point of the terrain while the ownship moves, so its line of sight swings with parallax; a
// distant aircraft on a collision course keeps its bearing.
//
// On the hits with nav (any camera; at least min_hits), each ray is intersected with the terrain
// (through TerrainQuery, cached in the record). With at least min_terrain_fraction of them on
// the ground, G is the mean ground point (ECEF) and, in mrad:
//   artifact residual = RMS angle between each ray and the direction ownship_k -> G;
//   object residual   = RMS angle between each ray and the rays' mean direction (fixed bearing);
//   parallax          = angle between the directions to G from the first and the last position.
// Reject when artifact <= max_residual_mrad, parallax >= min_parallax_mrad and
// object >= min_parallax_ratio x artifact. Pure apart from filling the records' ground cache.

#include <vector>

#include "tracking/filter_verdict.h"
#include "tracking/terrain_query.h"
#include "tracking/track.h"
#include "tracking/tracking_config.h"

namespace aotrack::tracking {

// `hits` are mutable only to cache their ground intersection.
FilterVerdict ground_filter(const std::vector<HitRecord*>& hits, TerrainQuery& terrain,
                            const GroundFilterConfig& config);

}  // namespace aotrack::tracking
