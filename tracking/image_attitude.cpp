#include "tracking/image_attitude.h"

#include <Eigen/Geometry>

#include "tracking/bearing.h"
#include "tracking/body_rotation.h"

namespace aotrack::tracking {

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
  // The cameras' rotations in body axes, averaged by their information.
  const BodyRotationMean m =
      mean_body_rotation(cameras, last_index_, config_.registration_floor_mrad);
  e.cameras_used = static_cast<int>(m.rotations.size());
  if (e.cameras_used > 0) {
    const Eigen::Matrix3d D = rotation_from_vector(m.mean) * m.D0;
    R_BS_ = Eigen::Quaterniond(D * R_BS_).normalized().toRotationMatrix();
    e.cov = m.cov;
    e.measured = true;
  }
  last_index_ = frame_index;
  e.R_BS = R_BS_;
  return e;
}

}  // namespace aotrack::tracking
