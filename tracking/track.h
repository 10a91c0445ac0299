#pragma once
// One track of the multi-target tracker: its bearing filter, lifecycle state, the recent
// measurements the false-track filters look at, and why it was rejected, if it was.

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <string_view>

#include "core/detection.h"
#include "core/geodesy.h"
#include "core/time.h"
#include "tracking/bearing_filter.h"
#include "tracking/range_estimate.h"

namespace aotrack::tracking {

// tentative -> confirmed (M of N hits) -> coasting (confirmed, no hit this frame) -> deleted.
enum class TrackStatus : std::uint8_t { kTentative, kConfirmed, kCoasting, kDeleted };
std::string_view status_name(TrackStatus s);  // "tentative", "confirmed", "coasting", "deleted"

// Why a filter rejected a track. A rejection is final for the track's life.
enum class RejectReason : std::uint8_t {
  kNone,
  kStatic,       // near-constant image position while the attitude changed: dirt on the lens
  kGround,       // its ray-terrain intersection stays fixed in the world: ground clutter
  kFlareMask,    // its measurements fall in the flare mask
  kFlareMotion,  // it follows the flare line as the attitude changes: a lens flare
};
std::string_view reject_name(RejectReason r);  // "none", "static", "ground", "flare_mask", ...
std::optional<RejectReason> reject_from_name(std::string_view name);

struct Rejection {
  RejectReason reason = RejectReason::kNone;
  std::int64_t frame_index = 0;  // the frame in which it was decided
  std::string detail;            // the figures behind the decision, human readable
};

// One measurement associated with the track (a hit, or a measurement in the flare mask that did
// not update it), with the geometry of its frame the filters need.
struct HitRecord {
  std::int64_t frame_index = 0;
  core::UtcNs utc_ns = 0;
  int camera_slot = 0;                                 // the tracker's camera registry index
  Eigen::Vector2d pixel{0, 0};                         // primary view's centroid [px]
  Eigen::Vector3d ray_ned{1, 0, 0};                    // unit bearing
  Eigen::Matrix3d R_CN = Eigen::Matrix3d::Identity();  // NED -> camera at that frame
  bool masked = false;         // in the flare mask: did not update the filter
  bool masked_centre = false;  // its centroid inside a mask disc (what the flare-mask rule counts)
  // Ownship at that frame (nav valid only).
  bool nav_valid = false;
  core::Geodetic ownship;
  Eigen::Vector3d ownship_ecef{0, 0, 0};
  // The flare line of that camera and frame, when the flare stage ran.
  bool has_flare = false;
  Eigen::Vector2d flare_c{0, 0};  // principal point [px]
  Eigen::Vector2d flare_s{0, 0};  // sun image, or the reference point on the line [px]
  double flare_alpha_rad = 0.0;
  // Ray-terrain intersection, computed once when the ground filter first needs it.
  enum class Ground : std::uint8_t { kNotComputed, kHit, kMiss } ground = Ground::kNotComputed;
  Eigen::Vector3d ground_ecef{0, 0, 0};
};

// How a rejected track predicts where its artifact will be imaged, so that the artifact keeps
// feeding this one track (GatingConfig::artifact_gate_px) instead of spawning new ones.
struct ArtifactModel {
  RejectReason kind = RejectReason::kNone;  // kNone: no model, the bearing filter gates
  int camera_slot = 0;                      // the camera the model lives in (not for kGround)
  Eigen::Vector2d pixel{0, 0};              // kStatic: the fixed pixel [px]
  double flare_m = 0.0;                     // kFlareMotion: p = c + m (s - c) + offset n
  double flare_offset_px = 0.0;
  Eigen::Vector3d ground_ecef{0, 0, 0};  // kGround: the fixed ground point [m]
};

struct Track {
  std::int64_t id = 0;
  TrackStatus status = TrackStatus::kTentative;
  BearingFilter filter;
  bool ever_confirmed = false;
  std::int64_t first_frame = 0;
  core::UtcNs first_utc = 0;
  core::UtcNs last_hit_utc = 0;
  int age_frames = 0;          // frames since creation, including this one
  int hits = 0;                // measurements that updated the filter
  int masked = 0;              // associated measurements inside the flare mask
  int consecutive_misses = 0;  // frames without a hit
  std::uint64_t hit_bits = 0;  // bit k: a hit k frames ago
  bool hit_this_frame = false;
  bool associated_this_frame = false;  // hit or masked measurement
  std::deque<HitRecord> history;       // newest last, at most TrackingConfig::history_hits
  // Attributes of the last hit (the report's pixel, camera, score...).
  int last_camera_slot = 0;
  Eigen::Vector2d last_pixel{0, 0};
  double score = 0.0;  // exponential average of the measurement scores (weight 0.3)
  double size_px = 0.0;
  std::deque<SizeSample> sizes;  // apparent sizes of the last RangeConfig::window_s, oldest first
  double contrast = 0.0;
  core::Polarity polarity = core::Polarity::kDark;  // the majority of its hits
  int dark_hits = 0;
  int bright_hits = 0;
  std::uint8_t detectors = 0;  // detectors seen in any hit
  double last_mahalanobis2 = 0.0;
  // Normalised innovations squared of the updates while tentative (the confirmation's
  // consistency test, LifecycleConfig::confirm_max_mean_nis).
  double tentative_nis_sum = 0.0;
  int tentative_updates = 0;
  Rejection rejection;
  ArtifactModel artifact;    // set with a rejection when the artifact's motion could be fitted
  int duplicate_frames = 0;  // consecutive frames within the duplicate radius of an older track

  bool rejected() const { return rejection.reason != RejectReason::kNone; }
  // Confirmed (with or without a hit this frame) and rejected by no filter.
  bool valid() const {
    return (status == TrackStatus::kConfirmed || status == TrackStatus::kCoasting) && !rejected();
  }
};

}  // namespace aotrack::tracking
