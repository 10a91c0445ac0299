#pragma once
// Tracks scored against labelled boxes of real footage (truth/boxes.csv), the way the real-clip
// figures in docs/results.md are measured:
//  - per object: of its labelled frames from skip_s after the first frame of the recording on,
//    the fraction in which some valid track's pixel lies inside its box grown by grow_px on each
//    side ("tracked"), and the first such frame;
//  - false tracks: valid tracks outside every grown box in more than half of their valid frames
//    (frames with a pixel);
//  - the tracked fraction by box size (the larger side: < 16, 16-32, 32-64, 64-128, >= 128 px).
// A track counts for every object whose box holds its pixel.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/time.h"
#include "sequence/truth_boxes.h"
#include "tracking/track_report.h"

namespace aotrack::eval {

struct BoxEvalOptions {
  double grow_px = 10.0;
  double skip_s = 0.5;
};

struct BoxObjectScore {
  int object_id = 0;
  std::string object_class;
  int labelled_frames = 0;  // from skip_s on
  int tracked_frames = 0;
  double tracked_fraction = 0.0;
  std::optional<std::int64_t> first_tracked_frame;
};

struct BoxSizeBin {
  double min_px = 0.0, max_px = 0.0;  // [min, max)
  int labelled = 0;
  int tracked = 0;
};

struct BoxEvaluation {
  std::vector<BoxObjectScore> objects;
  int valid_tracks = 0;  // track ids valid in some frame with a pixel
  int false_tracks = 0;
  std::vector<std::int64_t> false_track_ids;
  std::vector<BoxSizeBin> by_size;
};

// frame_utc: the recording's frame table (frame index -> time), for skip_s.
BoxEvaluation evaluate_boxes(const std::vector<sequence::TruthBox>& boxes,
                             const std::vector<tracking::TrackReport>& tracks,
                             const std::map<std::int64_t, core::UtcNs>& frame_utc,
                             const BoxEvalOptions& options);

}  // namespace aotrack::eval
