#pragma once
// WGS84 geodesy: geodetic <-> ECEF <-> local NED at a reference point, and distances.

#include <Eigen/Core>

namespace aotrack::core {

namespace wgs84 {
constexpr double kA = 6378137.0;                  // semi-major axis [m]
constexpr double kF = 1.0 / 298.257223563;        // flattening
constexpr double kB = kA * (1.0 - kF);            // semi-minor axis [m]
constexpr double kE2 = kF * (2.0 - kF);           // first eccentricity squared
constexpr double kMeanRadius = 6371008.8;         // IUGG mean radius R1 [m]
}  // namespace wgs84

// Geodetic position on WGS84. Angles in radians; altitude above the ellipsoid [m] unless a
// caller documents otherwise (MSL heights must be converted by the caller, e.g. with a geoid).
struct Geodetic {
  double lat_rad = 0.0;
  double lon_rad = 0.0;
  double alt_m = 0.0;
  static Geodetic from_deg(double lat_deg, double lon_deg, double alt_m);
};

Eigen::Vector3d ecef_from_geodetic(const Geodetic& g);
// Exact to below 1e-9 m for points from the earth's centre region out to orbit; at the poles too.
Geodetic geodetic_from_ecef(const Eigen::Vector3d& ecef);

// Rotation taking ECEF vectors into the NED frame at (lat, lon).
Eigen::Matrix3d R_NE(double lat_rad, double lon_rad);

// A local North-East-Down frame anchored at a reference point.
class LocalNed {
 public:
  explicit LocalNed(const Geodetic& origin);
  const Geodetic& origin() const { return origin_; }
  Eigen::Vector3d ned_from_ecef(const Eigen::Vector3d& ecef) const;
  Eigen::Vector3d ecef_from_ned(const Eigen::Vector3d& ned) const;
  Eigen::Vector3d ned_from_geodetic(const Geodetic& g) const;
  Geodetic geodetic_from_ned(const Eigen::Vector3d& ned) const;

 private:
  Geodetic origin_;
  Eigen::Vector3d origin_ecef_;
  Eigen::Matrix3d R_NE_;
};

// Straight-line (chord) distance between two positions [m]: what an encounter's range is.
double slant_distance_m(const Geodetic& a, const Geodetic& b);
// Great-circle surface distance on the mean sphere (haversine) [m]; within about 0.5% of the
// ellipsoidal geodesic.
double surface_distance_m(const Geodetic& a, const Geodetic& b);

}  // namespace aotrack::core
