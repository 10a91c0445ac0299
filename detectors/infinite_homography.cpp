#include "detectors/infinite_homography.h"

#include <Eigen/Dense>
#include <cmath>

namespace aotrack::detectors {

Eigen::Matrix3d camera_rotation_between(const Eigen::Matrix3d& R_CB,
                                        const Eigen::Matrix3d& R_BN_previous,
                                        const Eigen::Matrix3d& R_BN_current) {
  return R_CB * R_BN_current * R_BN_previous.transpose() * R_CB.transpose();
}

Eigen::Matrix3d infinite_homography(const core::CameraModel& camera,
                                    const Eigen::Matrix3d& R_current_previous) {
  const Eigen::Matrix3d K = camera.K();
  Eigen::Matrix3d H = K * R_current_previous * K.inverse();
  return H / H(2, 2);
}

std::optional<Eigen::Matrix3d> rotation_from_infinite_homography(const core::CameraModel& camera,
                                                                 const Eigen::Matrix3d& H) {
  const Eigen::Matrix3d K = camera.K();
  Eigen::Matrix3d M = K.inverse() * H * K;
  const double det = M.determinant();
  if (!M.allFinite() || !(std::abs(det) > 1e-12)) return std::nullopt;
  M /= std::cbrt(det);  // det(R) = 1; also fixes the sign of a negated H
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d R = svd.matrixU() * svd.matrixV().transpose();
  if (R.determinant() < 0) return std::nullopt;
  return R;
}

Eigen::Vector2d apply_homography(const Eigen::Matrix3d& H, const Eigen::Vector2d& p) {
  const Eigen::Vector3d q = H * Eigen::Vector3d(p.x(), p.y(), 1.0);
  return {q.x() / q.z(), q.y() / q.z()};
}

}  // namespace aotrack::detectors
