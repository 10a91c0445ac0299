#pragma once
// The frame attitude without an attitude source: the images' frame-to-frame rotation
// integrated into a stabilised frame (tracking_config.h, ImageAttitudeConfig).
//
// The stabilised frame "S" is the body's axes at the first frame (R_BS = I there). Per frame
// k, with D_k the body's rotation since frame k-1 as the cameras measured it
// (tracking/body_rotation.h), R_BS_k = D_k R_BS_{k-1}; a frame
// that no camera measured from the previous one keeps R_BS (the camera is taken to have held
// still). The covariance returned is the increment's, not the integrated drift's: what a
// track's bearing filter sees between two frames. The drift of the stabilised frame over
// seconds is common to every track, which then reads as a slow turn of every bearing together.
//
// Not thread-safe; one per tracker (frames in order).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "tracking/tracker_input.h"
#include "tracking/tracking_config.h"

namespace aotrack::tracking {

struct ImageAttitudeEstimate {
  Eigen::Matrix3d R_BS = Eigen::Matrix3d::Identity();  // stabilised frame -> body
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();       // of this frame's increment [rad^2]
  bool measured = false;  // some camera measured the rotation from the previous frame
  int cameras_used = 0;
};

class ImageAttitude {
 public:
  explicit ImageAttitude(const ImageAttitudeConfig& config) : config_(config) {}

  ImageAttitudeEstimate update(std::int64_t frame_index,
                               const std::vector<CameraDetections>& cameras);
  // The next update starts a new stabilised frame.
  void reset() { have_ = false; }

 private:
  ImageAttitudeConfig config_;
  bool have_ = false;
  std::int64_t last_index_ = -1;
  Eigen::Matrix3d R_BS_ = Eigen::Matrix3d::Identity();
};

}  // namespace aotrack::tracking
