#pragma once
// Image-aided frame attitude: the attitude the tracker stabilises its bearings with, from the
// attitude source (IMU / AHRS) and the rotation between consecutive frames that the images
// measured (the differencing detector's registration, TrackerInput's ImageRotation).
//
// A source's white noise (the simulator's IMU: 0.1 deg per sample) turns every bearing of a
// frame together by a few pixels, more than a detection's own noise, so a tentative track's
// prediction misses its next measurement or the gates must be wide enough to let clutter in.
// Where the scene has texture (terrain, clouds) the registration measures the rotation between
// two frames to a fraction of a pixel. A Kalman filter on the attitude error e (small angles
// about the body axes, R_BN_estimate = exp([e]x) R_BN_true), per frame k:
//   predict with the image rotation D_k (body k-1 -> body k, covariance Q_k):
//     R_k^- = D_k R_{k-1},  P^- = D_k P D_k' + Q_k;
//   update with the source's attitude S_k (covariance R, the noise config's roll/pitch/yaw):
//     y = log(S_k R_k^-'), chi2 = y' (P^- + R)^-1 y,  G = P^- (P^- + R)^-1,
//     R_k = exp([G y]x) R_k^-,  P = (I - G) P^-.
// The low frequencies still come from the source (its bias and slow drift are common to every
// track of a frame and look like ownship motion); its frame-to-frame jitter is what goes. The
// steady state is about sqrt(Q R): with 0.35 mrad registration noise (0.5 px at 1427 px focal
// length) and a 0.1 deg source, ~0.04 deg (1 px there), against the source's 0.1 deg (2.5 px).
//
// The images' rotation is biased where the scene has parallax (over terrain the ground's flow
// from the translation reads partly as a rotation, the same way every frame), and a filter of
// the attitude alone follows such a bias b per frame to ~b / G, G ~ sqrt(Q / R) its gain. So
// the state also holds that bias per frame (body axes),
// a random walk (config bias_walk_mrad per frame, from bias_initial_sigma_mrad), which the
// source observes over time, as an INS observes its gyros' bias from GPS: D_k is used as
// exp(-[b]x) D_k, and with d the attitude correction and c the bias estimate's error,
// d- = D d - c, c- = c; the source measures d. A restart keeps the bias.
//
// Each camera's rotation is turned into body axes through its mount and the cameras' rotations
// are averaged by their information; Q adds registration_floor_mrad to each one's noise-only
// covariance. The estimate restarts from the source (R_k = S_k,
// P = R) when no camera measured the rotation from the frame the last update used (first frame,
// a frame skipped, differencing off, a clear sky), when a camera's rotation fails the chi2
// gate against the cameras' mean, or when the source's attitude fails it against the
// prediction (a registration gone wrong, an attitude jump).
//
// Not thread-safe; one per tracker (frames in order).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "tracking/tracker_input.h"
#include "tracking/tracking_config.h"

namespace aotrack::tracking {

struct AidedAttitude {
  Eigen::Matrix3d R_BN = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();  // of e, about the body axes [rad^2]
  bool aided = false;        // propagated with the images' rotation and updated this frame
  int cameras_used = 0;      // cameras whose rotation was used
  bool gate_failed = false;  // restarted because a chi2 gate failed
  // The images' rotation's estimated bias per frame, about the body axes [rad] (zero until
  // aided).
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();
};

class AttitudeAiding {
 public:
  // source_cov: the attitude source's covariance per frame about the body axes [rad^2].
  AttitudeAiding(const AttitudeAidingConfig& config, const Eigen::Matrix3d& source_cov);

  // R_BN_source: the source's attitude at the frame's time (valid). cameras: the frame's
  // cameras with their mounts and image rotations.
  AidedAttitude update(std::int64_t frame_index, const Eigen::Matrix3d& R_BN_source,
                       const std::vector<CameraDetections>& cameras);
  // A frame without a valid attitude: the next update restarts from the source.
  void reset() { have_ = false; }

 private:
  AidedAttitude restart(std::int64_t frame_index, const Eigen::Matrix3d& R_BN_source,
                        bool gate_failed);

  AttitudeAidingConfig config_;
  Eigen::Matrix3d source_cov_;
  bool have_ = false;
  std::int64_t last_index_ = -1;
  using Matrix6d = Eigen::Matrix<double, 6, 6>;
  Eigen::Matrix3d R_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d bias_ = Eigen::Vector3d::Zero();  // of the images' rotation per frame [rad]
  Matrix6d P_ = Matrix6d::Zero();                   // of (attitude correction, bias error)
};

}  // namespace aotrack::tracking
