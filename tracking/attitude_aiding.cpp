#include "tracking/attitude_aiding.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <cmath>

#include "tracking/bearing.h"
#include "tracking/body_rotation.h"

namespace aotrack::tracking {
namespace {

template <typename Matrix>
Matrix symmetric(const Matrix& m) {
  return 0.5 * (m + m.transpose());
}

// The nearest rotation matrix (re-orthonormalised after products of many updates).
Eigen::Matrix3d orthonormal(const Eigen::Matrix3d& R) {
  return Eigen::Quaterniond(R).normalized().toRotationMatrix();
}

}  // namespace

AttitudeAiding::AttitudeAiding(const AttitudeAidingConfig& config,
                               const Eigen::Matrix3d& source_cov)
    : config_(config), source_cov_(source_cov) {
  const double s0 = 1e-3 * config_.bias_initial_sigma_mrad;
  P_.bottomRightCorner<3, 3>() = s0 * s0 * Eigen::Matrix3d::Identity();
}

AidedAttitude AttitudeAiding::restart(std::int64_t frame_index, const Eigen::Matrix3d& R_BN_source,
                                      bool gate_failed) {
  have_ = true;
  last_index_ = frame_index;
  R_ = R_BN_source;
  // The bias and its covariance carry over (they belong to the flight's geometry, not to the
  // frame); the attitude starts from the source, uncorrelated with them.
  const Eigen::Matrix3d P_bb = P_.bottomRightCorner<3, 3>();
  P_.setZero();
  P_.topLeftCorner<3, 3>() = source_cov_;
  P_.bottomRightCorner<3, 3>() = P_bb;
  AidedAttitude a;
  a.R_BN = R_;
  a.cov = source_cov_;
  a.bias = bias_;
  a.gate_failed = gate_failed;
  return a;
}

AidedAttitude AttitudeAiding::update(std::int64_t frame_index, const Eigen::Matrix3d& R_BN_source,
                                     const std::vector<CameraDetections>& cameras) {
  if (!config_.enabled || !have_) return restart(frame_index, R_BN_source, false);

  // The cameras' rotations from the last updated frame, in body axes, their information-
  // weighted mean, and each one's gate against it.
  const BodyRotationMean measured =
      mean_body_rotation(cameras, last_index_, config_.registration_floor_mrad);
  if (measured.rotations.empty()) return restart(frame_index, R_BN_source, false);
  const Eigen::Matrix3d& Q = measured.cov;
  const Eigen::Vector3d& mean = measured.mean;
  const Eigen::Matrix3d& D0 = measured.D0;
  if (measured.rotations.size() > 1) {
    for (const BodyRotation& r : measured.rotations) {
      const Eigen::Vector3d d = r.about_first - mean;
      if (d.dot(r.info * d) > config_.gate_chi2) return restart(frame_index, R_BN_source, true);
    }
  }
  // The measured rotation less the estimated bias.
  const Eigen::Matrix3d D = rotation_from_vector(-bias_) * rotation_from_vector(mean) * D0;

  // Predict, then update with the source. State: the attitude's correction d (R_true =
  // exp([d]x) R) and the bias estimate's error c (true bias - bias_): d- = D d - c, c- = c.
  Matrix6d F = Matrix6d::Identity();
  F.topLeftCorner<3, 3>() = D;
  F.topRightCorner<3, 3>() = -Eigen::Matrix3d::Identity();
  const double walk = 1e-3 * config_.bias_walk_mrad;
  Matrix6d Qx = Matrix6d::Zero();
  Qx.topLeftCorner<3, 3>() = Q;
  Qx.bottomRightCorner<3, 3>() = walk * walk * Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d R_pred = orthonormal(D * R_);
  const Matrix6d P_pred = symmetric<Matrix6d>(F * P_ * F.transpose() + Qx);
  const Eigen::Vector3d y = vector_from_rotation(R_BN_source * R_pred.transpose());
  const Eigen::Matrix3d S = P_pred.topLeftCorner<3, 3>() + source_cov_;
  const Eigen::LDLT<Eigen::Matrix3d> s_ldlt(S);
  if (s_ldlt.info() != Eigen::Success || !(y.dot(s_ldlt.solve(y)) <= config_.gate_chi2)) {
    return restart(frame_index, R_BN_source, true);
  }
  // K = P H' S^-1 with H = [I 0]: the first three columns of P, times S^-1.
  const Eigen::Matrix<double, 6, 3> PHt = P_pred.leftCols<3>();
  const Eigen::Matrix<double, 6, 3> K = s_ldlt.solve(PHt.transpose()).transpose();
  const Eigen::Matrix<double, 6, 1> dz = K * y;
  R_ = orthonormal(rotation_from_vector(dz.head<3>()) * R_pred);
  bias_ += dz.tail<3>();
  P_ = symmetric<Matrix6d>(P_pred - K * PHt.transpose());
  last_index_ = frame_index;

  AidedAttitude a;
  a.R_BN = R_;
  a.cov = P_.topLeftCorner<3, 3>();
  a.bias = bias_;
  a.aided = true;
  a.cameras_used = static_cast<int>(measured.rotations.size());
  return a;
}

}  // namespace aotrack::tracking
