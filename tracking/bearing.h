#pragma once
// Bearings: unit direction vectors (in NED for the tracker) and the tangent planes around them.
//
// A bearing is a point on the unit sphere. Tracking on the sphere uses a moving orthonormal frame
// Q = [e1 e2 u] (a rotation matrix whose third column is the bearing u): the tangent plane at u is
// spanned by e1, e2, and small errors are 2-vectors in that plane [rad]. Nothing here has a pole:
// azimuth/elevation are only computed for output (azimuth_rate is undefined straight up/down).
// Pure functions; thread-safe.

#include <Eigen/Core>
#include <optional>

namespace aotrack::tracking {

// An orthonormal right-handed frame whose third column is `u` (unit). The choice of e1, e2 is
// arbitrary but deterministic.
Eigen::Matrix3d frame_around(const Eigen::Vector3d& u);

// Rotation matrix of a rotation vector (axis * angle [rad]), Rodrigues' formula; exact for any
// angle, identity for a zero vector.
Eigen::Matrix3d rotation_from_vector(const Eigen::Vector3d& rho);
// Its inverse: the rotation vector (axis * angle, angle in [0, pi]) of a rotation matrix.
Eigen::Vector3d vector_from_rotation(const Eigen::Matrix3d& R);

// Moves the frame so that its bearing goes along the tangent vector t = t1 e1 + t2 e2 by |t|
// radians (a geodesic step) and its tangent axes are parallel-transported along that geodesic.
Eigen::Matrix3d retract(const Eigen::Matrix3d& Q, const Eigen::Vector2d& t);

// Logarithm map: the tangent vector at the frame's bearing (in e1, e2 coordinates) pointing to the
// unit vector z, with length the angle between them [rad]. For z antipodal the direction is e1.
Eigen::Vector2d log_map(const Eigen::Matrix3d& Q, const Eigen::Vector3d& z);

// Angle between two unit vectors [rad], accurate for small and large angles.
double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

// The 2x2 covariance in the frame's tangent plane of a 3x3 covariance of a direction.
Eigen::Matrix2d project_covariance(const Eigen::Matrix3d& Q, const Eigen::Matrix3d& cov3);

// Azimuth (from north, eastward, [0, 2pi)) and elevation (up positive, [-pi/2, pi/2]) of an NED
// direction [rad].
struct AzEl {
  double azimuth_rad = 0.0;
  double elevation_rad = 0.0;
};
AzEl azel_from_ned(const Eigen::Vector3d& u_ned);
Eigen::Vector3d ned_from_azel(double azimuth_rad, double elevation_rad);

// Rates of azimuth and elevation [rad/s] for a bearing u moving with velocity udot (tangent,
// [rad/s]). azimuth_rate is nullopt within 1e-9 of the vertical, where it is undefined.
struct AzElRates {
  std::optional<double> azimuth_rate_rps;
  double elevation_rate_rps = 0.0;
};
AzElRates azel_rates(const Eigen::Vector3d& u_ned, const Eigen::Vector3d& udot_ned);

}  // namespace aotrack::tracking
