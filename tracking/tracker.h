#pragma once
// The multi-target tracker in stabilised bearing space (the paper's tracking step, Fig. 12).
//
// Per frame, in order:
//  1. predict every track to the frame's time (tracking/bearing_filter.h);
//  2. fuse the detections (tracking/fusion.h) into NED measurements with the frame's attitude,
//     aided by the images' frame-to-frame rotation (tracking/attitude_aiding.h) and with that
//     estimate's covariance; without an attitude source, into the stabilised frame the images'
//     rotation keeps (tracking/image_attitude.h), where a switch between the two restarts
//     every track;
//  3. gate by Mahalanobis distance and assign by global nearest neighbour (association.h);
//  4. update the assigned tracks; a measurement inside the flare mask (lens flare filter on)
//     updates no track and starts none, but is remembered by the track it was assigned to;
//  5. start a tentative track from each measurement no track gated;
//  6. lifecycle: tentative -> confirmed when confirm_m of the last confirm_n frames had a hit;
//     tentative tracks are deleted after tentative_max_misses misses in a row or confirm_n
//     frames without confirmation; confirmed -> coasting on a miss, back on a hit, deleted after
//     coast_max_s without one; any track whose bearing sigma exceeds max_bearing_sigma_deg is
//     deleted; of two tracks within duplicate_radius_mrad for duplicate_frames frames the
//     younger is deleted;
//  7. the false-track filters on each track that got a measurement: lens flare (mask and
//     motion), static object, ground clutter (with a TerrainQuery); a rejection is final and
//     keeps its reason, frame and figures, and the rejected track is still tracked (so its
//     object does not spawn new tracks) but never valid.
//
// Threading: none of its own. Not thread-safe: one instance per stream of frames, fed in
// increasing time from one thread. The terrain query is called from that thread.

#include <Eigen/Core>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/result.h"
#include "tracking/association.h"
#include "tracking/attitude_aiding.h"
#include "tracking/image_attitude.h"
#include "tracking/measurement.h"
#include "tracking/track.h"
#include "tracking/track_report.h"
#include "tracking/tracker_input.h"
#include "tracking/tracking_config.h"

namespace aotrack::tracking {

class TerrainQuery;

class Tracker {
 public:
  // Precondition: config.validate() is empty (a programmer error otherwise: throws
  // std::invalid_argument). terrain may be null: the ground filter then never runs.
  explicit Tracker(const TrackingConfig& config, std::shared_ptr<TerrainQuery> terrain = nullptr);

  // Processes one frame. Fails (and changes nothing) when its time is not after the previous
  // frame's.
  core::Result<TrackerOutput> process(const TrackerInput& frame);

  const TrackingConfig& config() const { return config_; }
  const std::vector<Track>& tracks() const { return tracks_; }

 private:
  struct ArtifactPrediction {
    int frame_camera = 0;  // index into TrackerInput::cameras
    Eigen::Vector2d pixel{0, 0};
  };
  struct FrameWork;
  int camera_slot(const std::string& id, const core::CameraModel& model);
  // The steps of process(), in order (the header comment's 1-7).
  void predict(double dt);
  void fuse(FrameWork& w);
  void associate(FrameWork& w);
  void update(FrameWork& w);
  void spawn(FrameWork& w);
  // image_only: the frame's attitude came from the images alone (ImageAttitudeConfig's signal
  // test applies to the confirmation).
  void advance_lifecycle(core::UtcNs utc_ns, bool image_only);
  void delete_duplicates();
  // The frame's measurements with attitude R_BN and that attitude's covariance.
  std::vector<Measurement> measurements(const TrackerInput& frame, const Eigen::Matrix3d& R_BN,
                                        const Eigen::Matrix3d& attitude_cov) const;
  GateEntry gate(const Track& t, const Measurement& m,
                 const std::optional<ArtifactPrediction>& art) const;
  HitRecord make_record(const FrameWork& w, const Measurement& m, bool masked,
                        bool masked_centre) const;
  void remember(Track& t, HitRecord r) const;
  static void take_attributes(Track& t, const Measurement& m, int slot);
  // The measurement's apparent size, for the range and time to collision.
  void add_size_sample(Track& t, const Measurement& m, int slot, core::UtcNs utc) const;
  std::optional<ArtifactPrediction> predict_artifact(const Track& t, const TrackerInput& frame,
                                                     const std::vector<int>& frame_camera,
                                                     const Eigen::Matrix3d& R_BN) const;
  // true_attitude: the frame's attitude came from a source, not from the images alone.
  void run_filters(Track& t, std::int64_t frame_index, bool true_attitude);
  // R_BN: the frame's attitude (or stabilised frame), or empty without one.
  TrackReport report(const Track& t, const TrackerInput& frame,
                     const std::optional<Eigen::Matrix3d>& R_BN, AttitudeSource source) const;

  TrackingConfig config_;
  std::shared_ptr<TerrainQuery> terrain_;
  AttitudeAiding aiding_;
  ImageAttitude image_attitude_;
  // Of the last frame with an attitude: whether it came from the images alone. The two are
  // different frames of reference; a switch restarts the tracks.
  std::optional<bool> last_image_only_;
  std::vector<Track> tracks_;
  std::vector<std::string> camera_ids_;
  std::vector<core::CameraModel> camera_models_;
  std::int64_t next_id_ = 1;
  bool started_ = false;
  core::UtcNs last_utc_ = 0;
};

}  // namespace aotrack::tracking
