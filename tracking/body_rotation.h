#pragma once
// The cameras' frame-to-frame rotations measured by the images (TrackerInput's ImageRotation),
// turned into body axes through each camera's mount (D = R_BC R_cam R_CB) and averaged by their
// information: what the attitude aiding and the image-only attitude both start from.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "tracking/tracker_input.h"

namespace aotrack::tracking {

struct BodyRotation {
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();  // previous body axes -> current
  Eigen::Matrix3d info = Eigen::Matrix3d::Zero();   // inverse covariance [1/rad^2]
  Eigen::Vector3d about_first{0, 0, 0};             // log(D D0'), D0 the first one's D
};

struct BodyRotationMean {
  std::vector<BodyRotation> rotations;              // the usable ones; empty: none measured
  Eigen::Matrix3d D0 = Eigen::Matrix3d::Identity();  // the first one's
  Eigen::Vector3d mean{0, 0, 0};  // information-weighted mean about D0: exp([mean]x) D0
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();  // of the mean [rad^2]
};

// The rotations measured from frame `previous_index`. Each one's covariance is its own plus
// floor_mrad in quadrature per axis; a rotation without a usable covariance (not finite, or
// singular with a zero floor) is not used.
BodyRotationMean mean_body_rotation(const std::vector<CameraDetections>& cameras,
                                    std::int64_t previous_index, double floor_mrad);

}  // namespace aotrack::tracking
