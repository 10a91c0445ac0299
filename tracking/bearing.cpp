#include "tracking/bearing.h"

#include <Eigen/Geometry>
#include <cmath>

namespace aotrack::tracking {

Eigen::Matrix3d frame_around(const Eigen::Vector3d& u_in) {
  const Eigen::Vector3d u = u_in.normalized();
  // Seed e1 with the coordinate axis least aligned with u (smallest |component|).
  Eigen::Index axis = 0;
  u.cwiseAbs().minCoeff(&axis);
  const Eigen::Vector3d seed = Eigen::Vector3d::Unit(axis);
  const Eigen::Vector3d e1 = (seed - seed.dot(u) * u).normalized();
  const Eigen::Vector3d e2 = u.cross(e1);
  Eigen::Matrix3d Q;
  Q.col(0) = e1;
  Q.col(1) = e2;
  Q.col(2) = u;
  return Q;
}

Eigen::Vector3d vector_from_rotation(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

Eigen::Matrix3d rotation_from_vector(const Eigen::Vector3d& rho) {
  const double angle = rho.norm();
  if (angle < 1e-300) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, rho / angle).toRotationMatrix();
}

Eigen::Matrix3d retract(const Eigen::Matrix3d& Q, const Eigen::Vector2d& t) {
  // In the frame's own coordinates, the rotation taking e3 toward (t1, t2, 0) is about the axis
  // e3 x t / |t| = (-t2, t1, 0) / |t|; rotating the whole frame about it transports e1, e2
  // parallel along the geodesic.
  const Eigen::Vector3d rho_local(-t.y(), t.x(), 0.0);
  Eigen::Matrix3d out = Q * rotation_from_vector(rho_local);
  // Re-orthonormalise to keep rounding from accumulating over long tracks.
  const Eigen::Vector3d u = out.col(2).normalized();
  const Eigen::Vector3d e1 = (out.col(0) - out.col(0).dot(u) * u).normalized();
  out.col(0) = e1;
  out.col(1) = u.cross(e1);
  out.col(2) = u;
  return out;
}

Eigen::Vector2d log_map(const Eigen::Matrix3d& Q, const Eigen::Vector3d& z) {
  const Eigen::Vector3d zl = Q.transpose() * z;
  const double s = std::hypot(zl.x(), zl.y());
  const double angle = std::atan2(s, zl.z());
  if (s < 1e-300) {
    return zl.z() >= 0 ? Eigen::Vector2d::Zero() : Eigen::Vector2d(angle, 0.0);
  }
  return Eigen::Vector2d(zl.x(), zl.y()) * (angle / s);
}

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

Eigen::Matrix2d project_covariance(const Eigen::Matrix3d& Q, const Eigen::Matrix3d& cov3) {
  const Eigen::Matrix<double, 3, 2> E = Q.leftCols<2>();
  Eigen::Matrix2d c = E.transpose() * cov3 * E;
  return 0.5 * (c + c.transpose());
}

AzEl azel_from_ned(const Eigen::Vector3d& u) {
  AzEl a;
  double az = std::atan2(u.y(), u.x());
  if (az < 0) az += 2.0 * M_PI;
  a.azimuth_rad = az;
  a.elevation_rad = std::atan2(-u.z(), std::hypot(u.x(), u.y()));
  return a;
}

Eigen::Vector3d ned_from_azel(double azimuth_rad, double elevation_rad) {
  const double ce = std::cos(elevation_rad);
  return {ce * std::cos(azimuth_rad), ce * std::sin(azimuth_rad), -std::sin(elevation_rad)};
}

AzElRates azel_rates(const Eigen::Vector3d& u, const Eigen::Vector3d& udot) {
  AzElRates r;
  const double h2 = u.x() * u.x() + u.y() * u.y();
  if (h2 > 1e-18) {
    r.azimuth_rate_rps = (u.x() * udot.y() - u.y() * udot.x()) / h2;
    r.elevation_rate_rps = -udot.z() / std::sqrt(h2);
  } else {
    r.elevation_rate_rps = -std::hypot(udot.x(), udot.y());  // moving away from the vertical
    if (u.z() > 0) r.elevation_rate_rps = -r.elevation_rate_rps;
  }
  return r;
}

}  // namespace aotrack::tracking
