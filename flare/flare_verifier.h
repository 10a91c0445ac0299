#pragma once
// Verification of flare candidates over time (paper Section II-B, last paragraph): a candidate is
// declared a flare only when, over several frames, it stays near the flare line and moves with
// it. Each candidate is placed on the frame's line as p = c + m L d + o n (L d = s - c toward the
// sun's image s, or one focal length along the line when the sun is not imaged; o the
// perpendicular offset). A ghost keeps m and o while the sun's image and the line move; a track
// predicts p from its last (m, o) on the new line and accepts the candidate nearest that
// prediction within a gate. An aircraft crossing the window moves across the line or along it
// at its own rate, misses the prediction, and is never declared.
//
// This is the per-sequence (per camera) state: one verifier per camera per sequence, fed the
// frames in order. Not thread-safe. When the line does not move, consistency with it proves
// little; each flare reports line_motion_px, how far the line carried it while it was tracked.
//
// A declared flare's radius is the larger of this frame's and the track's running mean: a faint
// ghost is measured from whatever part of it clears the threshold, often a fraction of its disc,
// and the rest of it, just outside the mask, would be detected. A declared flare missing from a
// frame stays declared where its line puts it (verify_max_missed frames, longer for one seen in
// many: verify_hold_frames), so the mask does not flicker off a faint ghost and let the
// detectors see it.

#include <Eigen/Core>
#include <vector>

#include "flare/flare_config.h"
#include "flare/flare_result.h"

namespace aotrack::flare {

// Where one frame's flares are expected.
struct LineFrame {
  Eigen::Vector2d c{0, 0};  // principal point [px]
  Eigen::Vector2d d{1, 0};  // unit direction of the line (toward the sun's image when known)
  double scale_px = 1.0;    // L = |s - c|, or a focal length when the sun is not imaged [px]
  Eigen::Vector2d n() const { return {-d.y(), d.x()}; }
  double m(const Eigen::Vector2d& p) const { return d.dot(p - c) / scale_px; }
  double offset(const Eigen::Vector2d& p) const { return n().dot(p - c); }
  Eigen::Vector2d point(double m_, double offset_) const {
    return c + m_ * scale_px * d + offset_ * n();
  }
};

class FlareVerifier {
 public:
  // cfg must be valid; image_width scales the gates.
  FlareVerifier(const FlareConfig& cfg, int image_width);

  // One frame: `accepted` are the candidates on this frame's final line (reject == kNone).
  // Returns the flares declared in this frame. The line direction is flipped when needed to
  // stay continuous with the previous frame (alpha wraps at 180 deg).
  std::vector<Flare> update(const std::vector<FlareCandidate>& accepted, LineFrame line);

  void reset();
  int frames() const { return frames_; }
  int track_count() const { return static_cast<int>(tracks_.size()); }

 private:
  struct Track {
    int id = 0;
    double m = 0.0;
    double offset = 0.0;
    double offset_first = 0.0;
    Eigen::Vector2d last_px{0, 0};
    double radius_px = 0.0;       // this frame's measured radius
    double mean_radius_px = 0.0;  // running mean over the track's last ~8 hits
    double mask_extra_px = 0.0;   // the last hit's mask_radius_px - radius_px
    int hits = 0;
    int missed = 0;
    double line_motion_px = 0.0;
  };
  double gate_px_;
  double gate_motion_fraction_;
  double max_offset_drift_px_;
  double gate_radius_fraction_;
  int min_frames_;
  int max_missed_;
  int hold_frames_;
  int allowed_missed(const Track& tr) const;
  // The flare a track declares this frame, at centre_px with radius_px.
  Flare declare(const Track& tr, const Eigen::Vector2d& centre_px, double radius_px) const;
  std::vector<Track> tracks_;
  int next_id_ = 1;
  int frames_ = 0;
  bool have_dir_ = false;
  Eigen::Vector2d last_dir_{1, 0};
};

}  // namespace aotrack::flare
