#pragma once
// Configuration of the tracking module: detection fusion, the bearing tracker (noise, gating,
// lifecycle) and the false-track filters. Plain values with defaults for the paper's rig (two
// 8 MP cameras, ~0.3 mrad/px, 10 Hz). Pixel values are pixels of the image the detectors ran on.
// validate() names every violated constraint with its key, value and allowed range; the YAML
// side (loading these from a file, rejecting unknown keys) lives in config/.

#include <string>
#include <vector>

namespace aotrack::tracking {

struct FusionConfig {
  // Detections of one camera closer than this are one object (both detectors, or a blob split in
  // two) [px].
  double cluster_radius_px = 4.0;
  // Fused detections of two cameras whose rays (NED) are closer than this angle are one object
  // seen in the overlap of their fields of view [mrad].
  double cross_camera_radius_mrad = 3.0;
};

struct NoiseConfig {
  double pixel_sigma_px = 0.7;  // centroid noise of one detection, per image axis [px]
  // The attitude source's noise per frame (roll, pitch, yaw of R_BN, 1 sigma, small-angle
  // errors about the body axes), including the camera mount's [deg]: the covariance of every
  // measurement when the attitude is not image-aided, and the source's weight in the aiding
  // (attitude_aiding below). The simulator's IMU: 0.1 deg white per sample.
  double roll_sigma_deg = 0.1;
  double pitch_sigma_deg = 0.1;
  double yaw_sigma_deg = 0.1;
  // Bearing acceleration noise (white angular acceleration, 1 sigma over 1 s) [deg/s^2]:
  // the spectral density is q = sigma^2 * 1 s.
  double accel_sigma_dps2 = 0.3;
  // Standard deviation of the bearing rate of a new track, per axis [deg/s].
  double initial_rate_sigma_dps = 1.0;
};

// Image-aided attitude (tracking/attitude_aiding.h): the rotation between consecutive frames
// that the differencing detector's registration measured from the images takes the attitude
// source's frame-to-frame jitter out of the frame attitude; the noise's roll/pitch/yaw sigmas
// are then the source's noise per frame.
struct AttitudeAidingConfig {
  bool enabled = true;
  // Added to each measured rotation's standard error in quadrature, per axis, as an angle:
  // what its noise-only covariance misses: the translation's parallax of clouds and terrain,
  // lens distortion (its size against the true attitude: docs/tracking.md). An angle, not
  // pixels: the parallax is the same angle at any resolution, while a floor in pixels shrinks
  // as an angle with a finer sensor and lets the filter follow the parallax further [mrad].
  double registration_floor_mrad = 0.35;
  // The images' rotation is biased where the scene has parallax: over terrain the ground's flow
  // from the ownship's translation reads partly as a rotation, the same way frame after frame,
  // and a filter that trusts it follows it to a steady error of ~bias / gain (biased bearings;
  // docs/tracking.md). The filter estimates that bias (per body axis, per frame)
  // as a random walk from the source's long-term agreement, as an INS estimates its gyros' bias:
  // its initial sigma and its walk per frame [mrad]. Both 0: no bias estimated.
  double bias_initial_sigma_mrad = 0.5;
  double bias_walk_mrad = 0.01;
  // Chi^2 gate (3 dof; 16.27 = 99.9 %) on the source's attitude against the image-propagated
  // one, and on each camera's rotation against the cameras' mean; beyond it the estimate
  // restarts from the source.
  double gate_chi2 = 16.27;
};

// The attitude without an attitude source (no IMU/AHRS in the recording or live feed): the
// frame-to-frame rotation the images measured (the differencing detector's registration) is
// integrated into a stabilised frame, the camera body's axes at the first frame
// (tracking/image_attitude.h). Where nothing measured it (a clear sky, the first frame, a
// failed registration) the camera is taken to have held still, with unmeasured_sigma_mrad of
// rotation per frame about each axis. Bearings are then relative to that frame, not to NED,
// and the ground and static filters do not run (both need the true attitude).
struct ImageAttitudeConfig {
  bool enabled = true;
  double unmeasured_sigma_mrad = 2.0;
  // Added to each measured rotation's standard error in quadrature, per axis [mrad].
  double registration_floor_mrad = 0.35;
  // Without those motion tests a tentative track needs a strong signal to be confirmed: its
  // score (the detections' signal-to-noise ratio, smoothed) at least confirm_min_score, or its
  // last contrast at least confirm_min_contrast_dn. On the real clips the faint fixed specks of
  // a clean, compressed sky, at the detector's threshold, are most of the false tracks
  // (docs/tracking.md).
  // 0 and 0: no such test.
  double confirm_min_score = 15.0;
  double confirm_min_contrast_dn = 40.0;
};

struct GatingConfig {
  // Mahalanobis gate on the 2-dof innovation (chi^2; 13.82 = 99.9 %).
  double gate_chi2 = 13.82;
  // Hard cap on the residual angle whatever the covariance [deg]: keeps a coasting track, whose
  // covariance has grown, from wandering off along clutter.
  double max_residual_deg = 0.8;
  // Added to the assignment cost when a measurement's polarity (dark/bright) differs from the
  // track's (the majority of its hits): an aircraft keeps its polarity, clutter around it
  // (sunlit cloud puffs, flares) is mostly bright. 0 turns it off.
  double polarity_change_cost = 4.0;
  // A rejected track follows its artifact's own motion model (the fixed pixel of a lens spot,
  // the flare-line position of a ghost, the ground point of clutter) instead of the bearing
  // filter, so that the artifact keeps feeding that one track and spawns no new ones; a
  // measurement is gated to it within this image distance of the model's prediction [px].
  double artifact_gate_px = 8.0;
};

struct LifecycleConfig {
  // Tentative -> confirmed when hits in the last confirm_n frames reach confirm_m, and the
  // measurements were consistent with one target: the mean normalised innovation squared of
  // its updates while tentative (2 dof each, mean 2 for a target that fits the noise model) is
  // at most confirm_max_mean_nis. Clutter strung together anywhere inside the gates averages
  // about half the gate (~7). 5.0 is the 99 % point of chi^2(8) / 4, four updates of a real
  // target. 0 turns the test off.
  int confirm_m = 5;
  int confirm_n = 7;
  double confirm_max_mean_nis = 5.0;
  // A tentative track with this many consecutive misses is deleted.
  int tentative_max_misses = 2;
  // A confirmed track coasts at most this long without a hit before it is deleted [s].
  double coast_max_s = 1.5;
  // Any track whose bearing standard deviation grows past this is deleted [deg].
  double max_bearing_sigma_deg = 1.0;
  // Two tracks closer than this angle for `duplicate_frames` frames in a row: the younger one is
  // deleted [mrad].
  double duplicate_radius_mrad = 2.0;
  int duplicate_frames = 3;
};

struct StaticFilterConfig {
  bool enabled = true;
  int min_hits = 5;  // hits in one camera before the filter decides
  // The track's pixel stays within this radius of its mean [px] ...
  double max_image_spread_px = 1.5;
  // ... while a world-fixed direction seen in the same frames would have moved at least this
  // much in the image because the attitude changed [px] ...
  double min_world_motion_px = 6.0;
  // ... and at least this many times more than the track's own spread.
  double min_motion_ratio = 4.0;
};

struct GroundFilterConfig {
  bool enabled = true;
  int min_hits = 5;
  // Fraction of the hits whose ray must meet the terrain.
  double min_terrain_fraction = 0.8;
  // RMS angle between the measured rays and the directions to the one fixed ground point [mrad].
  double max_residual_mrad = 1.2;
  // The ownship must have moved enough that the directions to that ground point changed by at
  // least this much (otherwise a fixed point and a far aircraft look alike) [mrad] ...
  double min_parallax_mrad = 4.0;
  // ... and the fixed-bearing hypothesis must leave at least this many times the residual of the
  // fixed-ground-point one.
  double min_parallax_ratio = 3.0;
};

struct FlareFilterConfig {
  // The lens flare filter (LFF) as a whole: the flare mask and the flare-line motion test.
  bool enabled = true;
  // Measurements in the flare mask (their box reaching into a disc) update no track and start
  // none. A track whose gated measurements had their centroid inside a disc at least
  // `mask_min_hits` times and for at least `mask_min_fraction` of its last `mask_window`
  // measurements is rejected ("flare_mask").
  int mask_min_hits = 3;
  double mask_min_fraction = 0.5;
  int mask_window = 10;
  // Motion test ("flare_motion"): over the last hits in one camera (at least min_hits) the track
  // stays on the flare line (|offset| <= max_line_offset_px) at a constant position along it
  // (c + m (s - c), the constant-m fit leaving an RMS residual <= max_flare_residual_px) ...
  int min_hits = 5;
  double max_line_offset_px = 20.0;
  double max_flare_residual_px = 2.5;
  // ... while a fixed NED direction would have moved differently: the residual of that
  // distant-object hypothesis is at least min_discrimination_px and at least min_residual_ratio
  // times the flare fit's.
  double min_discrimination_px = 2.0;
  double min_residual_ratio = 3.0;
};

struct RangeConfig {
  // Range from the apparent size (tracking/range_estimate.h): the size prior, a light
  // aircraft's wingspan, and its spread (1 sigma, relative; 8-15 m spans).
  double span_m = 11.0;
  double span_sigma_rel = 0.3;
  double size_noise_px = 1.0;  // a detection's size noise, 1 sigma [px]
  double min_size_px = 3.0;    // smaller: the optics' blur, not the aircraft; no range
  // The apparent size's growth rate (time to collision) from this much history, at least
  // min_samples hits, reported when it differs from no growth by ttc_min_significance sigma
  // (the sizes' errors come in runs, not independently: more than the usual two); a time to
  // collision longer than max_ttc_s is reported as none.
  double window_s = 3.0;
  int min_samples = 10;
  double ttc_min_significance = 3.0;
  // Smaller (the newest size): a small aircraft's faint wings are partly below the noise, and
  // more of them rise above it as it closes, so its image grows faster than its range shrinks.
  double ttc_min_size_px = 8.0;
  double max_ttc_s = 120.0;
  // The time to collision's model error, 1 sigma relative, added to the fit's: the seen part of
  // the span still changes, and a crossing target's growth is not its time to closest approach.
  double ttc_model_sigma_rel = 0.3;
};

struct TrackingConfig {
  FusionConfig fusion;
  NoiseConfig noise;
  AttitudeAidingConfig attitude_aiding;
  ImageAttitudeConfig image_attitude;
  GatingConfig gating;
  LifecycleConfig lifecycle;
  StaticFilterConfig static_filter;
  GroundFilterConfig ground_filter;
  FlareFilterConfig flare_filter;
  RangeConfig range;
  // Measurements of a track kept for the filters (a ring buffer; >= every filter's min_hits).
  // Longer windows see more parallax and attitude change (3 s at 10 Hz).
  int history_hits = 30;

  // Every violated constraint, each naming its key, the value and the allowed range; empty when
  // valid.
  std::vector<std::string> validate() const;
};

}  // namespace aotrack::tracking
