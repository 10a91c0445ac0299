#include "tracking/image_attitude.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include "tracking/bearing.h"

namespace aotrack::tracking {
namespace {

Eigen::Vector3d log_so3(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

}  // namespace

ImageAttitudeEstimate ImageAttitude::update(std::int64_t frame_index,
                                            const std::vector<CameraDetections>& cameras) {
  ImageAttitudeEstimate e;
  const double still = 1e-3 * config_.unmeasured_sigma_mrad;
  e.cov = still * still * Eigen::Matrix3d::Identity();
  if (!have_) {
    have_ = true;
    last_index_ = frame_index;
    R_BS_ = Eigen::Matrix3d::Identity();
    e.R_BS = R_BS_;
    return e;
  }
  // Each camera's rotation in body axes, about the first one's, weighted by its information.
  const double floor_rad = 1e-3 * config_.registration_floor_mrad;
  bool have_first = false;
  Eigen::Matrix3d D0 = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d info = Eigen::Matrix3d::Zero();
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
  for (const CameraDetections& c : cameras) {
    if (!c.image_rotation || c.image_rotation->previous_frame_index != last_index_) continue;
    const ImageRotation& ir = *c.image_rotation;
    const Eigen::Matrix3d R_CB = c.camera.R_CB();
    Eigen::Matrix3d Q = R_CB.transpose() * ir.cov * R_CB;
    Q = 0.5 * (Q + Q.transpose()) + floor_rad * floor_rad * Eigen::Matrix3d::Identity();
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(Q);
    if (ldlt.info() != Eigen::Success || !ldlt.isPositive() || !(Q.diagonal().minCoeff() > 0) ||
        !Q.allFinite() || !ir.R_current_previous.allFinite()) {
      continue;  // no usable covariance: not used
    }
    const Eigen::Matrix3d D = R_CB.transpose() * ir.R_current_previous * R_CB;
    if (!have_first) {
      D0 = D;
      have_first = true;
    }
    const Eigen::Matrix3d I = ldlt.solve(Eigen::Matrix3d::Identity());
    info += I;
    weighted += I * log_so3(D * D0.transpose());
    ++e.cameras_used;
  }
  if (e.cameras_used > 0) {
    const Eigen::Matrix3d Q = info.inverse();
    const Eigen::Matrix3d D = rotation_from_vector(Q * weighted) * D0;
    R_BS_ = Eigen::Quaterniond(D * R_BS_).normalized().toRotationMatrix();
    e.cov = 0.5 * (Q + Q.transpose());
    e.measured = true;
  }
  last_index_ = frame_index;
  e.R_BS = R_BS_;
  return e;
}

}  // namespace aotrack::tracking
