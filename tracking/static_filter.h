#pragma once
// Static-object filter (dirt on the lens, a reflection on the window): the track keeps its image
// position while the attitude changes, so it moves with the camera, not with the world.
//
// On the hits of one camera (at least min_hits):
//   artifact residual = RMS distance of the pixels from their mean (image-fixed hypothesis);
//   object residual   = RMS distance of the pixels from where one fixed NED direction (their
//                       mean ray) would have been imaged with each frame's attitude.
// Reject when artifact <= max_image_spread_px, object >= min_world_motion_px and
// object >= min_motion_ratio x artifact. Undecided when the attitude moved too little. Pure.

#include <vector>

#include "core/camera.h"
#include "tracking/filter_verdict.h"
#include "tracking/track.h"
#include "tracking/tracking_config.h"

namespace aotrack::tracking {

FilterVerdict static_filter(const std::vector<const HitRecord*>& hits,
                            const core::CameraModel& camera, const StaticFilterConfig& config);

}  // namespace aotrack::tracking
