#pragma once
// ECEF -> geodetic for points that follow each other closely (a ray march, a horizon ray):
// the latitude iteration is warm-started from the previous point and carried out on sin/cos
// of the latitude (no trigonometric calls inside the loop), so it is several times cheaper than
// core::geodetic_from_ecef while converging to the same answer: the fixed-point iteration
// contracts by about e^2 = 0.0067 per step, and three steps from a start within 0.02 rad
// (about 100 km) leave less than 1e-8 rad (< 1 cm). Internal to terrain/.

#include <Eigen/Core>
#include <cmath>

#include "core/geodesy.h"

namespace aotrack::terrain::detail {

struct MarchPoint {
  double lat_rad = 0, lon_rad = 0, alt_m = 0;
  double sin_lat = 0, cos_lat = 1, sin_lon = 0, cos_lon = 1;
  // Ellipsoid normal (ECEF unit vector) at the point.
  Eigen::Vector3d normal() const { return {cos_lat * cos_lon, cos_lat * sin_lon, sin_lat}; }
  // The point's foot on the ellipsoid (ECEF) [m].
  Eigen::Vector3d surface() const {
    namespace w = core::wgs84;
    const double n = w::kA / std::sqrt(1.0 - w::kE2 * sin_lat * sin_lat);
    return {n * cos_lat * cos_lon, n * cos_lat * sin_lon, n * (1.0 - w::kE2) * sin_lat};
  }
  core::Geodetic geodetic() const { return core::Geodetic{lat_rad, lon_rad, alt_m}; }
};

class GeodeticMarch {
 public:
  explicit GeodeticMarch(double lat_guess_rad) : sin_lat_(std::sin(lat_guess_rad)) {}

  MarchPoint point(const Eigen::Vector3d& e) {
    namespace w = core::wgs84;
    MarchPoint m;
    const double p = std::sqrt(e.x() * e.x() + e.y() * e.y());
    if (p > 0.0) {
      m.cos_lon = e.x() / p;
      m.sin_lon = e.y() / p;
    }
    double s = sin_lat_;
    double zz = e.z();
    for (int i = 0; i < 3; ++i) {
      const double n = w::kA / std::sqrt(1.0 - w::kE2 * s * s);
      zz = e.z() + w::kE2 * n * s;
      s = zz / std::sqrt(zz * zz + p * p);
    }
    const double r = std::sqrt(zz * zz + p * p);
    m.sin_lat = zz / r;
    m.cos_lat = p / r;
    m.lat_rad = std::atan2(zz, p);
    m.lon_rad = p > 0.0 ? std::atan2(e.y(), e.x()) : 0.0;
    m.alt_m =
        p * m.cos_lat + e.z() * m.sin_lat - w::kA * std::sqrt(1.0 - w::kE2 * m.sin_lat * m.sin_lat);
    sin_lat_ = m.sin_lat;
    return m;
  }
  core::Geodetic geodetic(const Eigen::Vector3d& e) { return point(e).geodetic(); }

 private:
  double sin_lat_;
};

}  // namespace aotrack::terrain::detail
