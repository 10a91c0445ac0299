#include "core/geodesy.h"

#include <Eigen/Dense>
#include <cmath>

#include "core/angles.h"

namespace aotrack::core {

Geodetic Geodetic::from_deg(double lat_deg, double lon_deg, double alt_m) {
  return Geodetic{deg2rad(lat_deg), deg2rad(lon_deg), alt_m};
}

Eigen::Vector3d ecef_from_geodetic(const Geodetic& g) {
  const double sl = std::sin(g.lat_rad);
  const double cl = std::cos(g.lat_rad);
  const double n = wgs84::kA / std::sqrt(1.0 - wgs84::kE2 * sl * sl);
  return {(n + g.alt_m) * cl * std::cos(g.lon_rad), (n + g.alt_m) * cl * std::sin(g.lon_rad),
          (n * (1.0 - wgs84::kE2) + g.alt_m) * sl};
}

Geodetic geodetic_from_ecef(const Eigen::Vector3d& e) {
  const double p = std::hypot(e.x(), e.y());
  Geodetic g;
  g.lon_rad = p > 0.0 ? std::atan2(e.y(), e.x()) : 0.0;
  // Fixed-point iteration on latitude, lat = atan2(z + e2 N sin(lat), p), started from the
  // geocentric latitude scaled by (1 - e2); converges to machine precision in a few steps
  // for any point outside the inner ellipsoid region.
  double lat = std::atan2(e.z(), p * (1.0 - wgs84::kE2));
  for (int i = 0; i < 8; ++i) {
    const double sl = std::sin(lat);
    const double n = wgs84::kA / std::sqrt(1.0 - wgs84::kE2 * sl * sl);
    lat = std::atan2(e.z() + wgs84::kE2 * n * sl, p);
  }
  const double sl = std::sin(lat);
  const double cl = std::cos(lat);
  g.lat_rad = lat;
  // Height along the normal, valid at the poles too.
  g.alt_m = p * cl + e.z() * sl - wgs84::kA * std::sqrt(1.0 - wgs84::kE2 * sl * sl);
  return g;
}

Eigen::Matrix3d R_NE(double lat, double lon) {
  const double sl = std::sin(lat);
  const double cl = std::cos(lat);
  const double so = std::sin(lon);
  const double co = std::cos(lon);
  Eigen::Matrix3d r;
  r << -sl * co, -sl * so, cl,  //
      -so, co, 0.0,             //
      -cl * co, -cl * so, -sl;
  return r;
}

LocalNed::LocalNed(const Geodetic& origin)
    : origin_(origin),
      origin_ecef_(ecef_from_geodetic(origin)),
      R_NE_(R_NE(origin.lat_rad, origin.lon_rad)) {}

Eigen::Vector3d LocalNed::ned_from_ecef(const Eigen::Vector3d& ecef) const {
  return R_NE_ * (ecef - origin_ecef_);
}
Eigen::Vector3d LocalNed::ecef_from_ned(const Eigen::Vector3d& ned) const {
  return origin_ecef_ + R_NE_.transpose() * ned;
}
Eigen::Vector3d LocalNed::ned_from_geodetic(const Geodetic& g) const {
  return ned_from_ecef(ecef_from_geodetic(g));
}
Geodetic LocalNed::geodetic_from_ned(const Eigen::Vector3d& ned) const {
  return geodetic_from_ecef(ecef_from_ned(ned));
}

double slant_distance_m(const Geodetic& a, const Geodetic& b) {
  return (ecef_from_geodetic(a) - ecef_from_geodetic(b)).norm();
}

double surface_distance_m(const Geodetic& a, const Geodetic& b) {
  const double dlat = b.lat_rad - a.lat_rad;
  const double dlon = b.lon_rad - a.lon_rad;
  const double h = std::sin(dlat / 2) * std::sin(dlat / 2) +
                   std::cos(a.lat_rad) * std::cos(b.lat_rad) * std::sin(dlon / 2) *
                       std::sin(dlon / 2);
  return 2.0 * wgs84::kMeanRadius * std::asin(std::min(1.0, std::sqrt(h)));
}

}  // namespace aotrack::core
