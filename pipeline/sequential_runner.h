#pragma once
// The full detection pipeline over a recorded (or simulated) sequence, one stage after another
// on the calling thread, frame by frame in order (the daemon's stages without its threads):
//
//   frames (sequence/frame_reader.h) + meta at frame time (sequence/sequence_loader.h)
//     -> sky mask from the horizon (terrain/: the sequence's DTM, else the ellipsoid)
//     -> lens flare stage (flare/flare_detector.h, sun from SPA) when the LFF is on
//     -> morphological detector (sky only) and differencing detector, both behind the flare mask
//     -> fusion (per camera) -> tracker (cross-camera merge, false-track filters; tracking/),
//        ground filter on the same terrain
//     -> tracks as JSON lines.
//
// With the lens flare filter off, the flare stage does not run: the detectors get no flare mask
// and the tracker's flare filter is disabled. The cameras are taken as synchronised: frames of
// every camera with the same frame_index form one tracker frame at the first camera's time.
// Deterministic: the same sequence and options give the same tracks. Step times are measured
// around the steps (runtime/stage_times.h), not inside the algorithms.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>

#include "config/algorithm_config.h"
#include "core/result.h"
#include "runtime/stage_times.h"

namespace aotrack::pipeline {

struct PipelineOptions {
  bool lens_flare_filter = true;
  bool differencing = true;
  bool use_dtm = true;  // the sequence's DTM for the sky mask and the ground filter
  // A DTM that cannot be read: false fails the run (evaluation: the figures would mean something
  // else); true continues on the ellipsoid and says why in the terrain description (the daemon).
  bool continue_without_unreadable_dtm = false;
  // Every algorithm's parameters (the configuration file's flare:, detectors:, fusion: and
  // tracking: sections).
  config::AlgorithmConfig algorithms;
  std::optional<std::int64_t> max_frames;  // stop after this many frames
};

using runtime::StageTime;

struct PipelineRunStats {
  std::int64_t frames = 0;
  int cameras = 0;
  std::int64_t morph_detections = 0;
  std::int64_t diff_detections = 0;
  std::int64_t measurements = 0;
  std::int64_t masked_measurements = 0;
  std::int64_t frames_with_flares = 0;  // camera-frames where the flare stage declared a flare
  std::int64_t frames_without_meta = 0;
  // Camera-frames whose sky region came from the image alone (no pose to place the horizon).
  std::int64_t frames_image_sky = 0;
  // Frames stabilised by the images' rotation alone (no attitude source).
  std::int64_t frames_image_attitude = 0;
  // Frames whose attitude the images' rotation aided (tracking/attitude_aiding.h), and the sum
  // over the frames with a valid attitude of its largest axis sigma [deg].
  std::int64_t frames_attitude_aided = 0;
  std::int64_t frames_attitude_gate_failed = 0;  // the aiding's chi2 gate restarted it
  std::int64_t frames_attitude_valid = 0;
  double attitude_sigma_sum_deg = 0.0;
  std::int64_t track_lines = 0;
  std::string terrain;  // what the sky mask and ground filter used
  // "read", "sky", "flare", "morph", "diff", "fuse", "track"
  std::map<std::string, StageTime> stages;
};

using PipelineProgress = std::function<void(std::int64_t done, std::int64_t total)>;

// Runs the pipeline on the sequence in `sequence_dir` and writes the tracks to `tracks_file`.
// Fails with the file and reason on unreadable input or an invalid configuration.
core::Result<PipelineRunStats> run_pipeline(const std::filesystem::path& sequence_dir,
                                            const PipelineOptions& options,
                                            const std::filesystem::path& tracks_file,
                                            const PipelineProgress& progress = {});

}  // namespace aotrack::pipeline
