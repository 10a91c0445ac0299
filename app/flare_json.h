#pragma once
// The JSON form of a FlareResult, shared by `aotrack flare` and the commands that embed the
// flare pre-filter's output (e.g. `aotrack detect`). Angles in degrees, pixels as in
// core/camera.h.

#include <nlohmann/json.hpp>

#include "flare/flare_result.h"

namespace aotrack::app {

// {alpha_deg, alpha_initial_deg, method, converged, iterations, window_width_px,
//  principal_point: [u, v], sun_px: [u, v] | null, flares: [{x, y, radius, m, confidence,
//  track_id, frames_seen}], candidates: {accepted, rejected: {reason: count}}, time_ms}
// time_ms: what the caller measured the stage to take on this frame.
nlohmann::json flare_result_json(const flare::FlareResult& r, double time_ms);

}  // namespace aotrack::app
