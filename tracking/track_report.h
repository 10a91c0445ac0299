#pragma once
// What the tracker reports for each track in each frame (one JSON line each, see
// docs/tracks-format.md and tracking/track_json.h).

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/detection.h"
#include "core/time.h"
#include "tracking/range_estimate.h"
#include "tracking/track.h"

namespace aotrack::tracking {

// Where the attitude that stabilised a frame's bearings came from.
enum class AttitudeSource : std::uint8_t {
  kNone,      // no attitude: detections not used, tracks only predicted
  kImu,       // the attitude source (IMU / AHRS) alone
  kImuImage,  // the source, aided by the images' frame-to-frame rotation
  kImage,     // the images' rotation alone: bearings in the stabilised frame, not NED
};
const char* attitude_source_name(AttitudeSource s);  // "none", "imu", "imu+image", "image"

struct TrackReport {
  std::int64_t frame_index = 0;
  core::UtcNs utc_ns = 0;
  std::int64_t id = 0;
  TrackStatus status = TrackStatus::kTentative;
  bool valid = false;                      // confirmed or coasting, and not rejected
  Eigen::Vector3d bearing_ned{1, 0, 0};    // unit
  Eigen::Vector3d rate_ned{0, 0, 0};       // du/dt [rad/s]
  double azimuth_rad = 0.0;                // [0, 2 pi) from north, eastward
  double elevation_rad = 0.0;              // up positive
  std::optional<double> azimuth_rate_rps;  // undefined at the vertical
  double elevation_rate_rps = 0.0;
  double sigma_rad = 0.0;  // largest bearing standard deviation
  // The frame's attitude source. kImage: bearing, azimuth and elevation are in the stabilised
  // frame (the body's axes at the run's first frame without a source: x forward, z down).
  AttitudeSource attitude_source = AttitudeSource::kImu;
  // Camera and pixel: of the measurement that updated the track in this frame ("measured"), or
  // the projection of the filtered bearing into the camera of the last hit ("predicted");
  // no pixel when the bearing is behind that camera.
  std::string camera_id;
  std::optional<Eigen::Vector2d> pixel;
  bool pixel_measured = false;
  double score = 0.0;
  double size_px = 0.0;
  // Range from the apparent size and a size prior, and time to collision from its growth
  // (tracking/range_estimate.h); none while the target is too small to say.
  std::optional<RangeEstimate> range;
  double contrast = 0.0;
  core::Polarity polarity = core::Polarity::kDark;
  std::uint8_t detectors = 0;  // detector_bit() mask
  int age_frames = 0;
  double age_s = 0.0;
  int hits = 0;
  int masked = 0;
  int consecutive_misses = 0;
  Rejection rejection;
};

struct TrackerFrameStats {
  int detections = 0;           // input detections, all cameras
  int measurements = 0;         // after fusion
  int masked_measurements = 0;  // inside the flare mask (LFF on)
  int associated = 0;           // measurements assigned to a track
  int new_tracks = 0;
  int deleted_tracks = 0;
  bool attitude_valid = true;  // false: the frame's detections were not used
  AttitudeSource attitude_source = AttitudeSource::kImu;
  bool attitude_aided = false;        // the attitude was aided by the images' rotation
  bool attitude_gate_failed = false;  // the aiding restarted from the source on a failed gate
  double attitude_sigma_deg = 0.0;    // the frame attitude's largest axis sigma [deg]
};

struct TrackerOutput {
  std::int64_t frame_index = 0;
  core::UtcNs utc_ns = 0;
  // Every live track, and every track deleted in this frame (status deleted), by id.
  std::vector<TrackReport> tracks;
  TrackerFrameStats stats;
};

}  // namespace aotrack::tracking
