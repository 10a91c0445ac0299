#pragma once
// A constant-velocity Kalman filter on the bearing of one target (an error-state filter on the
// unit sphere, no poles).
//
// State: a frame Q = [e1 e2 u] (see tracking/bearing.h) whose third column u is the bearing (unit
// vector, NED), and the bearing rate v = (v1, v2) [rad/s] in the frame's tangent axes, so that
// du/dt = v1 e1 + v2 e2. The covariance P (4x4) is over the error state
// [dtheta1, dtheta2 [rad], dv1, dv2 [rad/s]] in the same tangent axes.
//
// Motion model: constant angular velocity along a great circle (the bearing of a target in
// straight flight seen from an ownship in straight flight is close to that over a few seconds).
// Predicting rotates the frame about the axis u x du/dt by |v| dt, which transports v along the
// great circle unchanged in frame coordinates; the error state propagates with
// F = [[I, dt I], [0, I]] and white angular-acceleration noise of spectral density q [rad^2/s^3]:
// Q_d = q [[dt^3/3 I, dt^2/2 I], [dt^2/2 I, dt I]].
//
// Update: a unit measurement z (NED) with a 3x3 covariance (rank 2, tangent to z) [rad^2]; the
// residual is the log map of z at u (angle and direction, exact for large residuals), H = [I 0].
// After the update the error is folded into Q and v (retraction), and reset to zero.
// Not thread-safe (a value type; one per track).

#include <Eigen/Core>

namespace aotrack::tracking {

struct Innovation {
  Eigen::Vector2d residual{0, 0};               // log map of z at the predicted bearing [rad]
  Eigen::Matrix2d S = Eigen::Matrix2d::Zero();  // innovation covariance [rad^2]
  double mahalanobis2 = 0.0;                    // residual' S^-1 residual
};

class BearingFilter {
 public:
  BearingFilter() = default;
  // Starts at bearing z with covariance cov_z (3x3, NED) and zero rate with standard deviation
  // rate_sigma_rps per tangent axis.
  BearingFilter(const Eigen::Vector3d& z, const Eigen::Matrix3d& cov_z, double rate_sigma_rps);

  // Propagates by dt >= 0 seconds with acceleration noise density q [rad^2/s^3].
  void predict(double dt_s, double q);

  // The innovation of a measurement against the current state (no change of state).
  Innovation innovation(const Eigen::Vector3d& z, const Eigen::Matrix3d& cov_z) const;
  // Updates with a measurement; returns the innovation it used.
  Innovation update(const Eigen::Vector3d& z, const Eigen::Matrix3d& cov_z);

  const Eigen::Matrix3d& frame() const { return Q_; }
  Eigen::Vector3d bearing() const { return Q_.col(2); }
  // du/dt in NED [rad/s] (tangent to the bearing).
  Eigen::Vector3d bearing_rate() const { return Q_.leftCols<2>() * v_; }
  const Eigen::Vector2d& rate_tangent() const { return v_; }
  const Eigen::Matrix4d& covariance() const { return P_; }
  // Bearing covariance as a 3x3 NED matrix (rank 2).
  Eigen::Matrix3d bearing_covariance_ned() const;
  // Largest standard deviation of the bearing [rad].
  double bearing_sigma_max_rad() const;
  // The bearing predicted dt seconds ahead, without changing the state.
  Eigen::Vector3d predicted_bearing(double dt_s) const;

 private:
  Eigen::Matrix3d Q_ = Eigen::Matrix3d::Identity();
  Eigen::Vector2d v_ = Eigen::Vector2d::Zero();
  Eigen::Matrix4d P_ = Eigen::Matrix4d::Identity();
};

}  // namespace aotrack::tracking
