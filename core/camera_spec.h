#pragma once
// One camera as a recording or a camera file describes it: its model (intrinsics, distortion),
// its mount on the body and, in a recording, where its frames are. The sequence format
// (sequence/sequence.h) holds a list of these; config/camera_yaml.h reads camera files.

#include <filesystem>
#include <optional>
#include <string>

#include "core/camera.h"
#include "core/rotation.h"

namespace aotrack::core {

enum class FramesKind { kImages, kVideo };

// Where a camera's frames are.
struct FramesSpec {
  FramesKind kind = FramesKind::kImages;
  // kImages: the folder holding the image files; kVideo: the video file.
  std::filesystem::path path;
  // The frame table: frame_index, utc_ns of mid-exposure[, file]. Default <path>/timestamps.csv
  // for images, <video stem>.timestamps.csv beside a video (see default_timestamps_path()).
  std::filesystem::path timestamps;
  // kImages, for rows of timestamps.csv without a `file` column: the file name with the frame
  // index substituted for "{index}" or zero-padded for "{index:0N}" (N in 1..12).
  std::string pattern = "{index:06}.png";
};

// One camera: model, mount and (in a sequence) its frames. A standalone camera file
// (config/cameras/*.yaml) has no frames.
struct CameraSpec {
  std::string id;           // [A-Za-z0-9_-]+, unique in a sequence
  std::string description;  // free text, e.g. "nose pod left, 8 MP, 16 mm"
  Intrinsics intrinsics;    // resolution, fx fy cx cy [px], distortion (OpenCV 5-term)
  EulerZYX mount;           // camera mount relative to body [rad]; see R_CB_from_mount()
  std::optional<FramesSpec> frames;
  // The camera file this came from when sequence.yaml referenced one (informational; savers
  // write the camera inline so a sequence is self-contained).
  std::filesystem::path source_file;

  CameraModel model() const { return CameraModel(intrinsics, R_CB_from_mount(mount)); }
};

// Camera ids: non-empty, [A-Za-z0-9_-] only (they name folders and CSV fields).
bool valid_camera_id(const std::string& id);

const char* to_string(FramesKind k);  // "images" | "video"

}  // namespace aotrack::core
