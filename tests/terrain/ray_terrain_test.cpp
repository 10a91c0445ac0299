// Ray-terrain intersection: first hits on synthetic and real DEMs against an independent fine
// march, statuses, the ellipsoid fallback and refraction.
#include "terrain/ray_terrain.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdio>
#include <random>

#include "core/angles.h"
#include "core/geodesy.h"
#include "tests/terrain/dem_fixtures.h"

namespace aotrack::terrain {
namespace {

using core::deg2rad;

Eigen::Vector3d ned_dir(double az_deg, double el_deg) {
  const double a = deg2rad(az_deg), e = deg2rad(el_deg);
  return {std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), -std::sin(e)};
}

// Independent reference: march the straight ray in small steps with the exact geodesy of core/
// and the Dtm's height queries, and return the first distance where it is at or below ground
// (or -1 if none, -2 if it met unknown terrain first).
double fine_march(const Dtm& dtm, const core::Geodetic& obs, const Eigen::Vector3d& dir_ned,
                  double max_range, double step) {
  const core::LocalNed ned(obs);
  const Eigen::Vector3d d = dir_ned.normalized();
  for (double t = 0.0; t <= max_range; t += step) {
    const core::Geodetic g = ned.geodetic_from_ned(t * d);
    const HeightSample h = dtm.height(g.lat_rad, g.lon_rad);
    if (!h.ok()) return -2.0;
    if (g.alt_m <= h.height_m) return t;
  }
  return -1.0;
}

TEST(RayTerrain, FlatGroundHitsWhereTheRayMeetsIt) {
  const auto dir = test::temp_dir("flat");
  const std::string path = (dir / "flat.tif").string();
  test::write_geographic_dem(path, 45.0, 47.0, 7.0, 9.0, 0.005,
                             [](double, double) { return 300.0; });
  auto dtm = Dtm::open(path);
  ASSERT_TRUE(dtm);
  DtmSampler s = (*dtm)->sampler();
  const core::Geodetic obs = core::Geodetic::from_deg(46.0, 8.0, 1300.0);
  const Eigen::Vector3d o = core::ecef_from_geodetic(obs);
  for (double el : {-60.0, -20.0, -5.0, -1.5}) {
    for (double az : {0.0, 77.0, 200.0}) {
      const Eigen::Vector3d d = ned_dir(az, el);
      const RayHit hit = intersect_terrain(s, obs, d);
      ASSERT_EQ(hit.status, RayStatus::kHit) << el << " " << az;
      // On the ray, at the ground's height, and the ray above ground just before.
      const Eigen::Vector3d de = core::R_NE(obs.lat_rad, obs.lon_rad).transpose() * d.normalized();
      EXPECT_LT((hit.ground_ecef - o).cross(de).norm(), 0.02);
      EXPECT_NEAR((hit.ground_ecef - o).norm(), hit.distance_m, 0.6);
      EXPECT_NEAR(core::geodetic_from_ecef(hit.ground_ecef).alt_m, 300.0, 0.6);
      const core::Geodetic before = core::geodetic_from_ecef(o + (hit.distance_m - 2.0) * de);
      EXPECT_GT(before.alt_m, 300.0);
      // The flat-earth distance 1000 / sin(-el), lengthened by the curvature at grazing angles.
      const double flat = 1000.0 / std::sin(deg2rad(-el));
      EXPECT_GE(hit.distance_m, flat - 1.0);
      EXPECT_LT(hit.distance_m, flat * (el < -4 ? 1.02 : 1.5));
      // The ellipsoid fallback raised to 300 m agrees.
      const RayHit e = intersect_ellipsoid(obs, d, RayOptions{}, 300.0);
      ASSERT_EQ(e.status, RayStatus::kHit);
      EXPECT_TRUE(e.from_ellipsoid);
      EXPECT_NEAR(e.distance_m, hit.distance_m, 1.0);
    }
  }
}

TEST(RayTerrain, StatusesForMissesUnknownTerrainAndBadInput) {
  const auto dir = test::temp_dir("status");
  const std::string path = (dir / "d.tif").string();
  // A DEM with a nodata hole east of the observer.
  test::write_geographic_dem(path, 45.5, 46.5, 7.5, 8.5, 0.002, [](double lat, double lon) {
    return (lon > 8.1 && lon < 8.3 && std::abs(lat - 46.0) < 0.1) ? std::nan("") : 200.0;
  });
  auto dtm = Dtm::open(path);
  ASSERT_TRUE(dtm);
  DtmSampler s = (*dtm)->sampler();
  const core::Geodetic obs = core::Geodetic::from_deg(46.0, 8.0, 1000.0);
  RayOptions o;
  o.max_range_m = 30e3;
  const RayHit up = intersect_terrain(s, obs, ned_dir(0, 10), o);
  EXPECT_EQ(up.status, RayStatus::kNoHit);
  const RayHit hole = intersect_terrain(s, obs, ned_dir(90, -1.5), o);  // lands in the hole
  EXPECT_EQ(hole.status, RayStatus::kUnknown);
  EXPECT_EQ(hole.first_gap, Coverage::kNoData);
  EXPECT_GT(hole.covered_until_m, 7000.0);
  EXPECT_LT(hole.covered_until_m, 9000.0);
  const RayHit off = intersect_terrain(s, obs, ned_dir(270, -0.5), RayOptions{});  // leaves the DEM
  EXPECT_EQ(off.status, RayStatus::kUnknown);
  EXPECT_EQ(off.first_gap, Coverage::kOutside);
  const RayHit below =
      intersect_terrain(s, core::Geodetic::from_deg(46.0, 8.0, 150.0), ned_dir(0, -5));
  EXPECT_EQ(below.status, RayStatus::kObserverBelow);
  EXPECT_EQ(below.distance_m, 0.0);
  EXPECT_EQ(intersect_terrain(s, obs, Eigen::Vector3d::Zero()).status, RayStatus::kUnknown);
  const RayHit nan_dir = intersect_terrain(s, obs, Eigen::Vector3d(std::nan(""), 0, 1));
  EXPECT_EQ(nan_dir.status, RayStatus::kUnknown);
  const RayHit outside =
      intersect_terrain(s, core::Geodetic::from_deg(10, 10, 1000), ned_dir(0, -10));
  EXPECT_EQ(outside.status, RayStatus::kUnknown);
  EXPECT_EQ(outside.first_gap, Coverage::kOutside);
  EXPECT_EQ(intersect_ellipsoid(obs, ned_dir(0, 5)).status, RayStatus::kNoHit);
  EXPECT_EQ(RayOptions{}.validate(), "");
  RayOptions bad;
  bad.refraction_k = 2;
  EXPECT_NE(bad.validate().find("refraction_k"), std::string::npos);
}

// Refraction bends rays toward the earth: a descending ray lands sooner, and a ray just above the
// geometric horizon's dip (which a straight line would pass over) comes down.
TEST(RayTerrain, RefractionBendsRaysDownToTheGround) {
  const core::Geodetic obs = core::Geodetic::from_deg(46.0, 8.0, 3000.0);
  RayOptions k0, k13;
  k0.max_range_m = k13.max_range_m = 400e3;
  k13.refraction_k = 0.13;
  const RayHit a = intersect_ellipsoid(obs, ned_dir(0, -2.5), k0);
  const RayHit b = intersect_ellipsoid(obs, ned_dir(0, -2.5), k13);
  ASSERT_EQ(a.status, RayStatus::kHit);
  ASSERT_EQ(b.status, RayStatus::kHit);
  EXPECT_LT(b.distance_m, a.distance_m * 0.98);
  // From 3000 m the straight-line dip is 1.76 deg and the refracted one 1.64 deg.
  EXPECT_EQ(intersect_ellipsoid(obs, ned_dir(0, -1.7), k0).status, RayStatus::kNoHit);
  EXPECT_EQ(intersect_ellipsoid(obs, ned_dir(0, -1.7), k13).status, RayStatus::kHit);
  // Sphere check with the effective radius R/(1-k): chord length of the ray to the sphere.
  // |O + t d| = r with |O| = r + h and O.d = (r + h) sin(el): the near root.
  auto sphere_hit = [](double h, double el_deg, double r) {
    const double rho = r + h, se = std::sin(deg2rad(el_deg));
    return -rho * se - std::sqrt(rho * rho * se * se - (rho * rho - r * r));
  };
  const double r = 6367e3;  // about the meridian section radius here
  EXPECT_NEAR(a.distance_m, sphere_hit(3000.0, -2.5, r), 0.01 * a.distance_m);
  EXPECT_NEAR(b.distance_m, sphere_hit(3000.0, -2.5, r / (1 - 0.13)), 0.01 * b.distance_m);
}

struct RaySite {
  const char* file;
  double lat, lon, agl_m, max_range_m;
  double ref_step_m;  // reference march step
};

class RealDemRays : public ::testing::TestWithParam<RaySite> {};

TEST_P(RealDemRays, FirstHitMatchesAFineIndependentMarch) {
  const RaySite site = GetParam();
  if (!test::have_shared_dem(site.file)) GTEST_SKIP() << test::shared_dem(site.file) << " absent";
  auto dtm = Dtm::open(test::shared_dem(site.file));
  ASSERT_TRUE(dtm) << dtm.error().message;
  DtmSampler s = (*dtm)->sampler();
  const HeightSample g = s.height(deg2rad(site.lat), deg2rad(site.lon));
  ASSERT_TRUE(g.ok());
  const core::Geodetic obs = core::Geodetic::from_deg(site.lat, site.lon, g.height_m + site.agl_m);
  RayOptions o;
  o.max_range_m = site.max_range_m;
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> uaz(0, 360), uel(-25, -0.5);
  int hits = 0, compared = 0, mismatched = 0;
  double worst = 0;
  for (int n = 0; n < 40; ++n) {
    const Eigen::Vector3d d = ned_dir(uaz(rng), uel(rng));
    const RayHit hit = intersect_terrain(s, obs, d, o);
    const double ref = fine_march(**dtm, obs, d, site.max_range_m, site.ref_step_m);
    if (ref >= 0) {
      ++compared;
      if (hit.status != RayStatus::kHit || std::abs(hit.distance_m - ref) > site.ref_step_m + 0.5) {
        ++mismatched;
        ADD_FAILURE() << site.file << " ray " << n << ": reference " << ref << " m, got status "
                      << static_cast<int>(hit.status) << " at " << hit.distance_m << " m";
      } else {
        ++hits;
        worst = std::max(worst, std::abs(hit.distance_m - ref));
        EXPECT_NEAR(hit.ground.alt_m, s.height(hit.ground.lat_rad, hit.ground.lon_rad).height_m,
                    0.01);
      }
    } else if (ref == -1.0) {
      EXPECT_EQ(hit.status, RayStatus::kNoHit);
    } else {
      EXPECT_NE(hit.status, RayStatus::kNoHit);  // met unknown terrain: never "clear"
    }
  }
  EXPECT_GT(compared, 10);
  std::printf("[ info ] %s: %d/%d rays hit as the %.1f m reference march, worst |dt| %.3f m\n",
              site.file, hits, compared, site.ref_step_m, worst);
}

INSTANTIATE_TEST_SUITE_P(
    SharedDems, RealDemRays,
    ::testing::Values(RaySite{"mtsthelens_crater_10m_utm10n.tif", 46.200, -122.188, 150.0, 3e3,
                              0.5},
                      RaySite{"cascades_srtm1_wgs84.tif", 47.85, -121.5, 300.0, 8e3, 0.5},
                      RaySite{"switzerland_elev_1km_robinson.tif", 46.7, 7.6, 1000.0, 40e3, 2.0}));

}  // namespace
}  // namespace aotrack::terrain
