#include "core/geodesy.h"

#include <gtest/gtest.h>

#include <random>

#include "core/angles.h"

namespace aotrack::core {
namespace {

TEST(Geodesy, KnownEcefPoints) {
  const Eigen::Vector3d e0 = ecef_from_geodetic(Geodetic::from_deg(0, 0, 0));
  EXPECT_NEAR(e0.x(), wgs84::kA, 1e-6);
  EXPECT_NEAR(e0.y(), 0, 1e-6);
  const Eigen::Vector3d np = ecef_from_geodetic(Geodetic::from_deg(90, 0, 100));
  EXPECT_NEAR(np.z(), wgs84::kB + 100, 1e-6);
  EXPECT_NEAR(np.head<2>().norm(), 0, 1e-6);
  const Geodetic pole = geodetic_from_ecef({0, 0, -wgs84::kB - 50});
  EXPECT_NEAR(rad2deg(pole.lat_rad), -90, 1e-12);
  EXPECT_NEAR(pole.alt_m, 50, 1e-6);
}

TEST(Geodesy, RoundTripUnderOneMillimetre) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> lat(-90, 90), lon(-180, 180), alt(-500, 40000);
  for (int i = 0; i < 20000; ++i) {
    const Geodetic g = Geodetic::from_deg(lat(rng), lon(rng), alt(rng));
    const Geodetic back = geodetic_from_ecef(ecef_from_geodetic(g));
    const double err = (ecef_from_geodetic(back) - ecef_from_geodetic(g)).norm();
    ASSERT_LT(err, 1e-3);
    EXPECT_NEAR(back.alt_m, g.alt_m, 1e-3);
    EXPECT_NEAR(back.lat_rad, g.lat_rad, 1e-10);
  }
}

TEST(Geodesy, NedRoundTripAndAxes) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> lat(-89, 89), lon(-180, 180), d(-50000, 50000);
  for (int i = 0; i < 5000; ++i) {
    const LocalNed ned(Geodetic::from_deg(lat(rng), lon(rng), 1000));
    const Eigen::Vector3d p(d(rng), d(rng), d(rng) / 10);
    const Geodetic g = ned.geodetic_from_ned(p);
    ASSERT_LT((ned.ned_from_geodetic(g) - p).norm(), 1e-3);
  }
  // Up is -z; north of the origin is +x.
  const LocalNed ned(Geodetic::from_deg(46.9, 7.4, 500));
  const Eigen::Vector3d up = ned.ned_from_geodetic(Geodetic::from_deg(46.9, 7.4, 1500));
  EXPECT_NEAR(up.z(), -1000, 1e-6);
  EXPECT_NEAR(up.head<2>().norm(), 0, 1e-6);
  const Eigen::Vector3d north = ned.ned_from_geodetic(Geodetic::from_deg(46.91, 7.4, 500));
  EXPECT_GT(north.x(), 1100);
  EXPECT_NEAR(north.y(), 0, 1e-6);
  const Eigen::Vector3d east = ned.ned_from_geodetic(Geodetic::from_deg(46.9, 7.41, 500));
  EXPECT_GT(east.y(), 700);
  // The earth curves away: a point 10 km east on the ellipsoid is below the tangent plane.
  const Eigen::Vector3d far = ned.ned_from_geodetic(Geodetic::from_deg(46.9, 7.53, 500));
  EXPECT_NEAR(far.z(), far.y() * far.y() / (2 * 6.38e6), 1.0);
}

TEST(Geodesy, Distances) {
  // One degree of latitude at the equator on the mean sphere: 111.195 km.
  const Geodetic a = Geodetic::from_deg(0, 0, 0);
  const Geodetic b = Geodetic::from_deg(1, 0, 0);
  EXPECT_NEAR(surface_distance_m(a, b), 111194.9, 1.0);
  EXPECT_NEAR(slant_distance_m(a, b), 110574 * 0.99995, 200);  // chord, ellipsoid
  EXPECT_NEAR(slant_distance_m(Geodetic::from_deg(47, 8, 1000), Geodetic::from_deg(47, 8, 2500)),
              1500, 1e-6);
}

}  // namespace
}  // namespace aotrack::core
