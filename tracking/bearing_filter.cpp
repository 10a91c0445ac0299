#include "tracking/bearing_filter.h"

#include <Eigen/Dense>
#include <cmath>

#include "tracking/bearing.h"

namespace aotrack::tracking {

BearingFilter::BearingFilter(const Eigen::Vector3d& z, const Eigen::Matrix3d& cov_z,
                             double rate_sigma_rps)
    : Q_(frame_around(z)) {
  P_.setZero();
  P_.topLeftCorner<2, 2>() = project_covariance(Q_, cov_z);
  P_.bottomRightCorner<2, 2>() = Eigen::Matrix2d::Identity() * rate_sigma_rps * rate_sigma_rps;
}

void BearingFilter::predict(double dt, double q) {
  if (!(dt > 0)) return;
  Q_ = retract(Q_, v_ * dt);
  Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
  F.topRightCorner<2, 2>() = Eigen::Matrix2d::Identity() * dt;
  Eigen::Matrix4d Qd;
  const Eigen::Matrix2d I = Eigen::Matrix2d::Identity();
  Qd.topLeftCorner<2, 2>() = I * (q * dt * dt * dt / 3.0);
  Qd.topRightCorner<2, 2>() = I * (q * dt * dt / 2.0);
  Qd.bottomLeftCorner<2, 2>() = I * (q * dt * dt / 2.0);
  Qd.bottomRightCorner<2, 2>() = I * (q * dt);
  P_ = F * P_ * F.transpose() + Qd;
  P_ = 0.5 * (P_ + P_.transpose());
}

Innovation BearingFilter::innovation(const Eigen::Vector3d& z, const Eigen::Matrix3d& cov_z) const {
  Innovation in;
  in.residual = log_map(Q_, z.normalized());
  in.S = P_.topLeftCorner<2, 2>() + project_covariance(Q_, cov_z);
  in.mahalanobis2 = in.residual.dot(in.S.ldlt().solve(in.residual));
  return in;
}

Innovation BearingFilter::update(const Eigen::Vector3d& z, const Eigen::Matrix3d& cov_z) {
  const Innovation in = innovation(z, cov_z);
  const Eigen::Matrix2d R = project_covariance(Q_, cov_z);
  // K = P H' S^-1 with H = [I 0].
  const Eigen::Matrix<double, 4, 2> PHt = P_.leftCols<2>();
  const Eigen::Matrix<double, 4, 2> K = in.S.ldlt().solve(PHt.transpose()).transpose();
  const Eigen::Vector4d dx = K * in.residual;
  // Joseph form keeps P symmetric positive definite.
  Eigen::Matrix4d IKH = Eigen::Matrix4d::Identity();
  IKH.leftCols<2>() -= K;
  P_ = IKH * P_ * IKH.transpose() + K * R * K.transpose();
  P_ = 0.5 * (P_ + P_.transpose());
  Q_ = retract(Q_, dx.head<2>());
  v_ += dx.tail<2>();
  return in;
}

Eigen::Matrix3d BearingFilter::bearing_covariance_ned() const {
  const Eigen::Matrix<double, 3, 2> E = Q_.leftCols<2>();
  return E * P_.topLeftCorner<2, 2>() * E.transpose();
}

double BearingFilter::bearing_sigma_max_rad() const {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(P_.topLeftCorner<2, 2>(),
                                                    Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, es.eigenvalues()(1)));
}

Eigen::Vector3d BearingFilter::predicted_bearing(double dt) const {
  return retract(Q_, v_ * dt).col(2);
}

}  // namespace aotrack::tracking
