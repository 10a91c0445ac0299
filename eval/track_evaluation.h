#pragma once
// Scores a tracker's output (tracks JSON lines) against a sequence's truth: the paper's Table I
// figures per intruder (distance and time to CPA at the first valid track, false tracks), the
// Amazon Airborne Object Tracking (AOT) metrics AFDR, HFAR and EDR with their matching moved
// from image boxes to angles, and CLEAR-MOT (MOTA, MOTP, ID switches). The matching rules are
// spelled out in docs/evaluation.md. Pure function of its inputs; thread-safe.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "eval/sequence_truth.h"
#include "tracking/track_report.h"

namespace aotrack::eval {

struct EvalOptions {
  // An object's angular size is its wingspan over its range, but at least min_object_px pixels
  // (AOT grows boxes under 100 px^2 to 100 px^2: a 10 px square) [px].
  double min_object_px = 10.0;
  // AOT's extended-IoU thresholds. For two squares of side a offset by an angle d along one
  // axis, IoU = (a - d) / (a + d): a match (IoU >= 0.2) is d <= 2/3 a, a false positive
  // (IoU < 0.02) is d > 0.961 a.
  double match_iou = 0.2;
  double false_positive_iou = 0.02;
  // A valid track is explained by the intruders when it matches one in at least this fraction
  // of its valid frames; otherwise it is a false track.
  double explained_fraction = 0.5;
  // A false track is put down to a lens flare when, in at least half of its valid frames, its
  // pixel lies within a truth ghost's radius plus this margin in its camera [px].
  double flare_margin_px = 10.0;
  // AOT encounter and detection rules.
  double aot_range_m = 700.0;        // "planned aircraft within 700 m"
  int encounter_max_gap_frames = 3;  // split encounters at gaps longer than this
  int encounter_min_frames = 30;
  double encounter_max_min_range_m = 330.0;  // an encounter must come this close to count
  int edr_window_frames = 30;
  double edr_window_fraction = 0.5;  // one track id matching in this fraction of the window
  double edr_min_range_m = 300.0;    // detected at this range or more (or within the window)

  std::vector<std::string> validate() const;
  // The angle thresholds for an object of angular size a [rad].
  double match_radius(double size_rad) const;
  double false_positive_radius(double size_rad) const;
};

// The first valid track of an intruder: the earliest frame in which a valid track that is on
// the intruder (matching it in at least explained_fraction of its own valid frames) matches it.
struct FirstTrack {
  std::int64_t frame_index = 0;
  core::UtcNs utc_ns = 0;
  std::int64_t track_id = 0;
  double distance_m = 0.0;  // true slant range at that frame
  double ttc_s = 0.0;       // time from that frame to the CPA (negative: after the CPA)
  double error_mrad = 0.0;  // angle between the track's bearing and the truth
};

// The tracks' own range or time-to-collision estimates against the truth, over the frames in
// which a valid track matched the intruder (TTC: the truth's time to closest approach, inside
// 30 s only).
struct EstimateScore {
  int frames = 0;                          // matched frames with an estimate
  std::optional<double> median_rel_error;  // median |estimate - truth| / truth
  std::optional<double> within_two_sigma;  // fraction of those frames
};

struct IntruderResult {
  std::string id;
  std::optional<FirstTrack> first;
  Cpa cpa;
  int frames_in_view = 0;  // frames with the intruder in some camera's image, not occluded
  int frames_matched = 0;  // frames with a valid track matching it
  std::optional<double> max_range_in_view_m;
  std::optional<double> median_error_mrad;  // over the matched frames
  EstimateScore range;                      // tracking/range_estimate.h
  EstimateScore ttc;
  std::map<std::int64_t, int> matched_by;  // frames matched, by track id
};

struct FalseTrack {
  std::int64_t id = 0;
  std::int64_t first_valid_frame = 0;
  std::int64_t last_valid_frame = 0;
  int valid_frames = 0;
  int matched_frames = 0;
  std::string cause;            // "flare" or "other"
  std::string camera;           // of its first valid frame
  std::string later_rejection;  // reason if a filter rejected it after it had been valid
};

struct AotEncounter {
  std::string intruder;
  std::int64_t first_frame = 0;
  std::int64_t last_frame = 0;
  int frames = 0;
  double min_range_m = 0.0;
  bool valid = false;
  bool detected = false;
  std::optional<std::int64_t> detection_frame;
  std::optional<double> detection_range_m;
};

struct AotMetrics {
  int afdr_pairs = 0;  // (frame, intruder within aot_range_m in view)
  int afdr_detected = 0;
  std::optional<double> afdr;
  double flight_hours = 0.0;
  int false_positive_tracks = 0;  // distinct valid tracks with a false-positive frame
  double hfar = 0.0;              // per flight hour
  std::vector<AotEncounter> encounters;
  int valid_encounters = 0;
  int detected_encounters = 0;
  std::optional<double> edr;
};

struct ClearMot {
  int ground_truth = 0;  // object-frames
  int matches = 0;
  int false_positives = 0;
  int misses = 0;
  int id_switches = 0;
  std::optional<double> mota;
  std::optional<double> motp_mrad;
};

struct TrackEvaluation {
  std::string sequence;
  int frames = 0;
  double duration_s = 0.0;
  int track_ids = 0;                      // distinct ids in the file
  int valid_track_ids = 0;                // ids valid in at least one frame
  std::map<std::string, int> rejections;  // distinct ids by final rejection reason
  std::vector<IntruderResult> intruders;
  std::vector<FalseTrack> false_tracks;
  int flare_false_tracks = 0;
  AotMetrics aot;
  ClearMot mot;
  std::vector<std::string> notes;  // what could not be evaluated, and why
};

TrackEvaluation evaluate_tracks(const SequenceTruth& truth,
                                const std::vector<tracking::TrackReport>& tracks,
                                const EvalOptions& options = {});

}  // namespace aotrack::eval
