#pragma once
// Measurement covariance of a bearing: the pixel noise of the detection carried through the
// camera model, plus the attitude uncertainty of the frame's R_BN.
//
//   ray_ned = R_NB R_BC ray_cam(pixel)
//   pixel noise: J sigma_px^2 J' with J = d ray_cam / d pixel (numerical, so distortion counts),
//                rotated into NED;
//   attitude:    R_NB [m_B]x Sigma_att [m_B]x' R_BN, m_B the ray in body axes and Sigma_att the
//                attitude covariance (small-angle errors about the body axes).
// The result is a 3x3 covariance tangent to the ray [rad^2]. Pure functions; thread-safe.

#include <Eigen/Core>
#include <optional>

#include "core/camera.h"
#include "tracking/tracking_config.h"

namespace aotrack::tracking {

// The covariance of the camera-frame ray through `pixel` from pixel noise alone; nullopt where
// the camera model cannot invert the pixel.
std::optional<Eigen::Matrix3d> pixel_ray_covariance(const core::CameraModel& camera,
                                                    const Eigen::Vector2d& pixel,
                                                    double pixel_sigma_px);

// The diagonal attitude covariance of the noise configuration's roll, pitch and yaw sigmas
// (small-angle errors about the body axes) [rad^2].
Eigen::Matrix3d attitude_covariance(const NoiseConfig& noise);

// The full NED covariance of the bearing ray_ned = R_NB R_BC ray_cam; attitude_cov: the frame
// attitude's covariance about the body axes [rad^2] (attitude_covariance(), or the image-aided
// attitude's).
Eigen::Matrix3d bearing_covariance_ned(const Eigen::Matrix3d& cov_ray_cam,
                                       const Eigen::Vector3d& ray_cam,
                                       const core::CameraModel& camera, const Eigen::Matrix3d& R_BN,
                                       const Eigen::Matrix3d& attitude_cov);

}  // namespace aotrack::tracking
