#include "app/live_source.h"

#include <algorithm>
#include <cmath>

#include "capture/aravis_source.h"
#include "capture/v4l2_source.h"

namespace aotrack::app {
namespace {

int or_model(int configured, int model) { return configured > 0 ? configured : model; }

core::Result<std::unique_ptr<capture::FrameSource>> open_v4l2(
    const config::SourceConfig& source, const config::LiveCameraConfig& s, int w, int h) {
  capture::V4l2Config c;
  c.device = source.location;
  c.width = w;
  c.height = h;
  auto fmt = capture::parse_v4l2_pixel_format(s.pixel_format);
  if (!fmt) {
    return core::Error{"camera_source.pixel_format '" + s.pixel_format +
                       "' is not a V4L2 format: " + fmt.error().message};
  }
  c.pixel_format = *fmt;
  c.fps = s.frame_rate_hz;
  c.buffer_count = s.buffers;
  c.reconnect_interval_ms = s.reconnect_ms;
  if (s.roi_x != 0 || s.roi_y != 0) {
    return core::Error{"camera_source.roi_x/roi_y: a V4L2 camera has no ROI offset here; set "
                       "them to 0 or use an Aravis camera"};
  }
  if (s.exposure_us > 0 || s.gain_db) {
    return core::Error{"camera_source.exposure_us/gain_db: V4L2 exposure and gain are not set "
                       "by aotrack; leave them unset and use v4l2-ctl"};
  }
  auto cam = capture::V4l2Source::open(c);
  if (!cam) return cam.error();
  return std::unique_ptr<capture::FrameSource>(std::move(*cam));
}

core::Result<std::unique_ptr<capture::FrameSource>> open_aravis(
    const config::SourceConfig& source, const config::LiveCameraConfig& s, int w, int h) {
  capture::AravisConfig c;
  c.camera = source.location;
  c.roi = capture::AravisRoi{s.roi_x, s.roi_y, w, h};
  c.exposure_us = s.exposure_us;
  if (s.gain_db) c.gain_db = *s.gain_db;
  c.frame_rate_hz = s.frame_rate_hz;
  if (s.pixel_format == "auto" || s.pixel_format == "Mono8" || s.pixel_format == "Mono16") {
    c.pixel_format = s.pixel_format;
  } else {
    return core::Error{"camera_source.pixel_format '" + s.pixel_format +
                       "' is not an Aravis format: use auto, Mono8 or Mono16"};
  }
  c.buffer_count = s.buffers;
  c.packet_size_bytes = s.packet_size;
  c.reconnect_interval_ms = std::max(10, s.reconnect_ms);
  // Silence longer than three frame periods (at least 3 s) means the camera is gone.
  const double period_ms = s.frame_rate_hz > 0 ? 1000.0 / s.frame_rate_hz : 1000.0;
  c.silence_timeout_ms = static_cast<int>(std::max(3000.0, std::ceil(3 * period_ms)));
  c.enable_fake_interface = s.fake_interface;
  auto cam = capture::AravisSource::open(c);
  if (!cam) return cam.error();
  return std::unique_ptr<capture::FrameSource>(std::move(*cam));
}

}  // namespace

core::Result<std::unique_ptr<capture::FrameSource>> open_live_source(
    const config::SourceConfig& source, const config::LiveCameraConfig& settings, int model_width,
    int model_height) {
  const int w = or_model(settings.width, model_width);
  const int h = or_model(settings.height, model_height);
  if (w != model_width || h != model_height) {
    return core::Error{"camera_source.width/height " + std::to_string(w) + "x" +
                       std::to_string(h) + " differ from the camera model's " +
                       std::to_string(model_width) + "x" + std::to_string(model_height) +
                       ": the model must describe the frames the camera sends"};
  }
  switch (source.kind) {
    case config::SourceKind::kV4l2:
      return open_v4l2(source, settings, w, h);
    case config::SourceKind::kAravis:
      return open_aravis(source, settings, w, h);
    case config::SourceKind::kReplay:
      break;
  }
  return core::Error{"source " + source.location + ": not a live camera (v4l2: or aravis:)"};
}

}  // namespace aotrack::app
