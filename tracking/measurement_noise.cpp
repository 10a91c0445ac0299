#include "tracking/measurement_noise.h"

#include <Eigen/Geometry>

#include "core/angles.h"

namespace aotrack::tracking {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

}  // namespace

std::optional<Eigen::Matrix3d> pixel_ray_covariance(const core::CameraModel& camera,
                                                    const Eigen::Vector2d& pixel,
                                                    double pixel_sigma_px) {
  constexpr double h = 0.5;  // [px]
  Eigen::Matrix<double, 3, 2> J;
  for (int axis = 0; axis < 2; ++axis) {
    Eigen::Vector2d d = Eigen::Vector2d::Zero();
    d(axis) = h;
    const auto plus = camera.pixel_to_ray(pixel + d);
    const auto minus = camera.pixel_to_ray(pixel - d);
    if (!plus || !minus) return std::nullopt;
    J.col(axis) = (*plus - *minus) / (2.0 * h);
  }
  return J * J.transpose() * (pixel_sigma_px * pixel_sigma_px);
}

Eigen::Matrix3d attitude_covariance(const NoiseConfig& noise) {
  const Eigen::Vector3d sigma(core::deg2rad(noise.roll_sigma_deg),
                              core::deg2rad(noise.pitch_sigma_deg),
                              core::deg2rad(noise.yaw_sigma_deg));
  return sigma.cwiseProduct(sigma).asDiagonal();
}

Eigen::Matrix3d bearing_covariance_ned(const Eigen::Matrix3d& cov_ray_cam,
                                       const Eigen::Vector3d& ray_cam,
                                       const core::CameraModel& camera, const Eigen::Matrix3d& R_BN,
                                       const Eigen::Matrix3d& attitude_cov) {
  const Eigen::Matrix3d R_NB = R_BN.transpose();
  const Eigen::Matrix3d R_BC = camera.R_CB().transpose();
  const Eigen::Matrix3d R_NC = R_NB * R_BC;
  Eigen::Matrix3d cov = R_NC * cov_ray_cam * R_NC.transpose();
  // m_true = R_NB exp([dphi]x) m_B ~= m + R_NB (dphi x m_B) = m - R_NB [m_B]x dphi.
  const Eigen::Vector3d m_B = R_BC * ray_cam;
  const Eigen::Matrix3d A = R_NB * skew(m_B);
  cov += A * attitude_cov * A.transpose();
  return 0.5 * (cov + cov.transpose());
}

}  // namespace aotrack::tracking
