#pragma once
// One camera's annotated preview: the frame reduced to `out_width`, with the flare stage's
// drawing (predicted flare line, search window, candidates, declared flares), the horizon (edge
// of the sky region, cyan), the detections (morphological green, differencing blue), the tracks
// (squares: valid red, others yellow, with id and status) and a caption (camera, frame, UTC).
// Used by the PNG writer (outputs.preview_dir) and the live page's JPEGs.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "pipeline/frame_chain.h"
#include "tracking/track_report.h"

namespace aotrack::app {

struct PreviewCaption {
  std::string camera_id;
  std::int64_t frame_index = 0;
  core::UtcNs utc_ns = 0;
};

// BGR, `out_width` wide; empty when the camera has no image.
cv::Mat draw_preview(const pipeline::CameraFrame& camera,
                     const std::vector<tracking::TrackReport>& tracks, int out_width,
                     const PreviewCaption& caption);

}  // namespace aotrack::app
