#pragma once
// The detectors scored frame by frame against the simulator's truth (truth/visibility.csv and
// truth/flare_ghosts.csv), without the tracker: the intruder's detection rate against its range
// and the false detections per camera frame, for each detector and for either.
//
// The frames go through the same chain as the pipeline (pipeline/frame_chain.h: sky mask from the
// horizon, flare stage when the lens flare filter is on, morphological and differencing
// detectors behind the flare mask), so "with and without the flare mask" is one run with
// pipeline::PipelineOptions::lens_flare_filter on and one with it off.
//
// Matching: a detection matches an intruder of its camera that is in view and not occluded
// when its centroid lies within match_px + half the intruder's apparent wingspan of the truth
// pixel. A detection that matches no intruder is false; a false one within match_px of a true
// ghost's disc is also counted as "on a flare" (what the flare mask is there to remove).

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/result.h"
#include "pipeline/sequential_runner.h"

namespace aotrack::eval {

struct DetectionEvalOptions {
  pipeline::PipelineOptions pipeline;
  std::vector<double> range_edges_m = {0, 1000, 2000, 3000, 4000, 5000, 6000, 8000, 12000};
  double match_px = 3.0;
  // Returns the validation errors (empty when valid).
  std::vector<std::string> validate() const;
};

struct RangeBinCounts {
  double lo_m = 0, hi_m = 0;
  std::int64_t visible = 0;  // (camera frame, intruder) pairs in view, not occluded
  std::int64_t morph = 0, diff = 0, either = 0;  // of those, detected
};

struct FalseDetections {
  std::int64_t total = 0;
  std::int64_t on_flare = 0;  // within a true ghost's disc (+ match_px)
};

struct DetectionEvalReport {
  std::string sequence;
  bool lens_flare_filter = true;
  bool differencing = true;
  std::int64_t camera_frames = 0;
  std::int64_t ghosts_in_view = 0;  // true ghosts summed over the camera frames
  std::vector<RangeBinCounts> bins;
  FalseDetections false_morph, false_diff;
  std::string terrain;  // what the sky mask used
};

// Runs the chain over the sequence in `dir` (which must hold truth/visibility.csv). Fails naming
// the file on unreadable input, or when the sequence has no visibility truth.
core::Result<DetectionEvalReport> evaluate_detections(const std::filesystem::path& dir,
                                                      const DetectionEvalOptions& options,
                                                      const pipeline::PipelineProgress& progress = {});

nlohmann::json detection_report_json(const DetectionEvalReport& r);
// One table of detection rate by range, then false detections per frame, for one or more runs
// of the same sequence (e.g. flare filter off and on) side by side.
std::string detection_report_markdown(const std::vector<DetectionEvalReport>& runs);

}  // namespace aotrack::eval
