#pragma once
// `aotrack import video`: a video from a camera alone (no nav, no attitude) as a one-camera
// sequence: the video copied into cameras/, its frame table (every decodable frame, at the
// video's frame rate or a given one, from a given start time), sequence.yaml, and optionally
// labelled boxes as truth/boxes.csv (sequence/truth_boxes.h).

#include <filesystem>
#include <optional>
#include <string>

#include "core/camera_spec.h"
#include "core/result.h"
#include "core/time.h"

namespace aotrack::capture {

struct VideoImportOptions {
  std::filesystem::path video;
  std::filesystem::path out;
  std::string name;                        // default: the video's stem
  std::optional<core::CameraSpec> camera;  // intrinsics and mount; else from hfov_deg
  double hfov_deg = 30.0;                  // without a camera: an ideal pinhole of this HFOV
  std::optional<double> fps;               // default: the video's own frame rate
  core::UtcNs start_utc = 0;               // mid-exposure time of the first frame
  std::optional<std::filesystem::path> labels;
  bool overwrite = false;
};

struct VideoImportReport {
  int frames = 0;
  int width = 0, height = 0;
  double fps = 0.0;
  int boxes = 0;
  int boxes_outside = 0;  // label rows for frames the video does not have (kept)
};

// Fails naming the file when the video cannot be opened or decoded, its size does not match the
// camera, no frame rate is known, or the labels are malformed (file and line).
core::Result<VideoImportReport> import_video(const VideoImportOptions& options);

}  // namespace aotrack::capture
