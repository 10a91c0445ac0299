#pragma once
// Opens the live camera a `v4l2:` or `aravis:` source names, with the daemon's camera_source
// settings mapped onto the capture module's V4L2 or Aravis settings. The frame size defaults to
// the camera model's (width/height 0 in the config).

#include <memory>

#include "capture/frame_source.h"
#include "config/daemon_config.h"
#include "core/result.h"

namespace aotrack::app {

core::Result<std::unique_ptr<capture::FrameSource>> open_live_source(
    const config::SourceConfig& source, const config::LiveCameraConfig& settings, int model_width,
    int model_height);

}  // namespace aotrack::app
