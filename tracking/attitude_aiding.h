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
// steady state is about sqrt(Q R): with 0.5 px registration noise at 1550 px focal length and a
// 0.1 deg source, ~0.04 deg (1 px), against the source's 0.1 deg (2.7 px).
//
// Each camera's rotation is turned into body axes through its mount and the cameras' rotations
// are averaged by their information; Q adds registration_floor_px (at the camera's focal
// length) to each one's noise-only covariance. The estimate restarts from the source (R_k = S_k,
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
  Eigen::Matrix3d R_ = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d P_ = Eigen::Matrix3d::Zero();
};

}  // namespace aotrack::tracking
