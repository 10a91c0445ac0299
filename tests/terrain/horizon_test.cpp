// The horizon profile: real DEMs against an independent brute force over every post, synthetic
// DEMs with known answers (flat sea dip, a cone, a ridge), CRS independence, coverage status,
// the ellipsoid fallback and re-use while the observer moves little.
#include "terrain/horizon.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cstdio>
#include <limits>

#include "core/geodesy.h"
#include "tests/terrain/dem_fixtures.h"

namespace aotrack::terrain {
namespace {

using core::deg2rad;
using core::rad2deg;

// Normal-section radius of curvature of WGS84 at a latitude in an azimuth (textbook formula,
// written here independently of terrain/).
double radius_in_azimuth(double lat, double az) {
  const double a = 6378137.0, f = 1.0 / 298.257223563, e2 = f * (2 - f);
  const double s2 = std::sin(lat) * std::sin(lat);
  const double n = a / std::sqrt(1 - e2 * s2);
  const double m = a * (1 - e2) / std::pow(1 - e2 * s2, 1.5);
  return 1.0 / (std::cos(az) * std::cos(az) / m + std::sin(az) * std::sin(az) / n);
}

// ---- brute force over every DEM post ------------------------------------------------------

struct Bounds {
  double upper = -core::kPi / 2;   // no ray sample can be above this
  double lower = -core::kPi / 2;   // some ray sample must reach this
  double centre = -core::kPi / 2;  // highest post within half a post of the ray (raw)
  double centre_dist = 0.0;        // its horizontal distance [m]
  bool has_lower = false;
};

// For each ray azimuth, bounds on what the ray-marched, bilinearly interpolated horizon can be,
// from the exact elevation angle of every post (ECEF -> local NED at the observer):
// - every sample is a blend of its cell's 4 posts, all within 1.5 post spacings of the ray, so
//   the horizon is at most the highest such post seen from up to 1.5 spacings nearer;
// - the ray passes within half a spacing of any post in that band and samples there every half
//   spacing or less (ranges below 500 spacings), i.e. inside the 2 x 2 cells around the post,
//   where the surface is at least the post minus its largest drop to a neighbour.
std::vector<Bounds> brute_force(const test::Posts& p, const core::Geodetic& obs,
                                const HorizonProfile& prof, double sp_min, double sp_max) {
  const core::LocalNed ned(obs);
  const double max_range = prof.options.max_range_m;
  const double step = prof.options.azimuth_step_rad;
  const int n_rays = static_cast<int>(prof.rays.size());
  std::vector<Bounds> out(static_cast<std::size_t>(n_rays));
  const double wide = 1.5 * sp_max, narrow = 0.5 * sp_min;
  for (int j = 0; j < p.h; ++j) {
    for (int i = 0; i < p.w; ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * p.w + i;
      const double z = p.z[k];
      if (std::isnan(z)) continue;
      const Eigen::Vector3d v =
          ned.ned_from_geodetic(core::Geodetic::from_deg(p.lat_deg[k], p.lon_deg[k], z));
      const double horiz = std::hypot(v.x(), v.y());
      if (horiz < 3 * sp_max || horiz > max_range + wide) continue;
      const double up = -v.z();
      const double az = std::atan2(v.y(), v.x());
      const double curv = horiz * wide / 6.3e6;  // change of the earth's drop over 1.5 spacings
      const double el_hi =
          std::max(std::atan2(up + curv, horiz - wide), std::atan2(up + curv, horiz + wide));
      // Lower-bound candidate: interior post with all neighbours valid.
      bool interior = i > 0 && j > 0 && i + 1 < p.w && j + 1 < p.h;
      double drop = 0.0;
      for (int dj = -1; interior && dj <= 1; ++dj) {
        for (int di = -1; di <= 1; ++di) {
          const double zn = p.at(i + di, j + dj);
          if (std::isnan(zn)) {
            interior = false;
            break;
          }
          drop = std::max(drop, z - zn);
        }
      }
      const bool lower_ok = interior && horiz <= max_range - wide &&
                            horiz * prof.options.range_step_ratio <= 0.5 * sp_min;
      const double el_lo = std::min(std::atan2(up - drop - curv, horiz - wide),
                                    std::atan2(up - drop - curv, horiz + wide));
      const double el = std::atan2(up, horiz);
      const double half = std::asin(std::min(1.0, wide / horiz));
      const int r0 = static_cast<int>(std::floor((az - half) / step));
      const int r1 = static_cast<int>(std::ceil((az + half) / step));
      for (int r = r0; r <= r1; ++r) {
        const int q = ((r % n_rays) + n_rays) % n_rays;
        const double a = q * step;
        const double lateral = horiz * std::sin(az - a);
        const double along = horiz * std::cos(az - a);
        if (along <= 0) continue;
        Bounds& b = out[static_cast<std::size_t>(q)];
        if (std::abs(lateral) <= wide) b.upper = std::max(b.upper, el_hi);
        if (std::abs(lateral) <= narrow) {
          if (el > b.centre) {
            b.centre = el;
            b.centre_dist = horiz;
          }
          if (lower_ok) {
            b.lower = std::max(b.lower, el_lo);
            b.has_lower = true;
          }
        }
      }
    }
  }
  return out;
}

struct Site {
  const char* file;
  double lat, lon, above_ground_m, max_range_m;
};

class RealDemHorizon : public ::testing::TestWithParam<Site> {};

TEST_P(RealDemHorizon, AgreesWithBruteForceOverEveryPost) {
  const Site site = GetParam();
  if (!test::have_shared_dem(site.file)) GTEST_SKIP() << test::shared_dem(site.file) << " absent";
  auto dtm = Dtm::open(test::shared_dem(site.file));
  ASSERT_TRUE(dtm) << dtm.error().message;
  DtmSampler s = (*dtm)->sampler();
  const HeightSample ground = s.height(deg2rad(site.lat), deg2rad(site.lon));
  ASSERT_TRUE(ground.ok());
  const core::Geodetic obs =
      core::Geodetic::from_deg(site.lat, site.lon, ground.height_m + site.above_ground_m);
  HorizonOptions o;
  o.azimuth_step_rad = deg2rad(1.0);
  o.max_range_m = site.max_range_m;
  auto prof = compute_horizon(s, obs, o);
  ASSERT_TRUE(prof) << prof.error().message;
  ASSERT_EQ(prof->rays.size(), 360u);
  EXPECT_FALSE(prof->from_ellipsoid);

  const test::Posts posts = test::read_posts(test::shared_dem(site.file));
  // Post spacings near the observer from the posts themselves.
  double sp_min = 1e9, sp_max = 0;
  {
    const int ci = posts.w / 2, cj = posts.h / 2;
    for (int dj = -2; dj <= 2; dj += 2) {
      const int i = std::clamp(ci + dj * posts.w / 5, 1, posts.w - 2);
      const int j = std::clamp(cj + dj * posts.h / 5, 1, posts.h - 2);
      auto pos = [&](int a, int b) {
        const std::size_t k = static_cast<std::size_t>(b) * posts.w + a;
        return core::ecef_from_geodetic(
            core::Geodetic::from_deg(posts.lat_deg[k], posts.lon_deg[k], 0));
      };
      const double dx = (pos(i + 1, j) - pos(i, j)).norm(), dy = (pos(i, j + 1) - pos(i, j)).norm();
      sp_min = std::min({sp_min, dx, dy});
      sp_max = std::max({sp_max, std::hypot(dx, dy) / std::sqrt(2.0), dx, dy});
    }
    sp_min *= 0.95;
    sp_max *= 1.05;
  }
  const std::vector<Bounds> bf = brute_force(posts, obs, *prof, sp_min, sp_max);
  int checked_lower = 0, known = 0;
  std::vector<double> dev;
  for (std::size_t r = 0; r < prof->rays.size(); ++r) {
    const HorizonRay& ray = prof->rays[r];
    const Bounds& b = bf[r];
    if (ray.distance_m <= 0) {
      EXPECT_NE(ray.coverage, Coverage::kInside);
      continue;
    }
    ++known;
    EXPECT_LE(ray.elevation_rad, b.upper + 1e-6) << site.file << " az " << rad2deg(ray.azimuth_rad);
    if (b.has_lower) {
      EXPECT_GE(ray.elevation_rad, b.lower - 1e-6)
          << site.file << " az " << rad2deg(ray.azimuth_rad);
      ++checked_lower;
    }
    // Deviation from the raw post maximum where the horizon is far (>= 30 posts) away: there the
    // ray-vs-post geometry matters little and the figure measures the method.
    if (b.centre > -core::kPi / 2 && b.centre_dist > 30 * sp_max) {
      dev.push_back(std::abs(ray.elevation_rad - b.centre));
    }
    EXPECT_GE(ray.boundary_rad, ray.elevation_rad);
    EXPECT_GE(ray.boundary_rad, ray.ellipsoid_rad);
  }
  EXPECT_GT(known, 300);
  EXPECT_GT(checked_lower, 200);
  std::sort(dev.begin(), dev.end());
  ASSERT_FALSE(dev.empty());
  std::printf(
      "[ info ] %s at %.3f,%.3f +%.0f m AGL, %.0f km: %d rays known, %zu with the horizon "
      ">= 30 posts away: |ray - brute-force post max| median %.3f mrad, p95 %.3f mrad, "
      "max %.3f mrad; %llu samples\n",
      site.file, site.lat, site.lon, site.above_ground_m, site.max_range_m / 1e3, known, dev.size(),
      1e3 * dev[dev.size() / 2], 1e3 * dev[dev.size() * 95 / 100], 1e3 * dev.back(),
      static_cast<unsigned long long>(prof->samples));
}

INSTANTIATE_TEST_SUITE_P(
    SharedDems, RealDemHorizon,
    ::testing::Values(Site{"n00_e006_3arc_v2.dt1", 0.25, 6.60, 300.0, 30e3},
                      Site{"cascades_srtm1_wgs84.tif", 47.85, -121.50, 100.0, 100e3},
                      Site{"mtsthelens_crater_10m_utm10n.tif", 46.200, -122.188, 30.0, 10e3},
                      Site{"switzerland_elev_1km_robinson.tif", 46.70, 7.60, 1500.0, 100e3},
                      Site{"nz_elev_1km_nztm.tif", -43.70, 170.00, 800.0, 100e3}));

// ---- synthetic DEMs with known answers ------------------------------------------------------

TEST(Horizon, FlatSeaGivesTheGeometricDip) {
  const auto dir = test::temp_dir("sea");
  const std::string path = (dir / "sea.tif").string();
  test::write_geographic_dem(path, 43.0, 47.0, 8.0, 14.0, 0.01, [](double, double) { return 0.0; });
  auto dtm = Dtm::open(path);
  ASSERT_TRUE(dtm);
  DtmSampler s = (*dtm)->sampler();
  for (double h : {300.0, 1000.0, 3000.0}) {
    const core::Geodetic obs = core::Geodetic::from_deg(45.0, 11.0, h);
    for (double k : {0.0, 0.13}) {
      HorizonOptions o;
      o.azimuth_step_rad = deg2rad(15);
      o.max_range_m = 220e3;
      o.refraction_k = k;
      auto prof = compute_horizon(s, obs, o);
      ASSERT_TRUE(prof);
      for (const HorizonRay& r : prof->rays) {
        const double big_r = radius_in_azimuth(obs.lat_rad, r.azimuth_rad) / (1 - k);
        const double dip = -std::acos(big_r / (big_r + h));
        EXPECT_NEAR(r.elevation_rad, dip, 2e-5)
            << "h " << h << " k " << k << " az " << rad2deg(r.azimuth_rad);
        EXPECT_EQ(r.coverage, Coverage::kInside);
        // The tangent point's distance, sqrt(2 R h): the dip is flat there, so loosely.
        EXPECT_NEAR(r.distance_m, std::sqrt(h * (2 * big_r + h)), 0.05 * std::sqrt(2 * big_r * h));
        // The spherical-earth textbook value with the mean radius is within a few 1e-4 rad.
        const double r_mean = 6371e3 / (1 - k);
        EXPECT_NEAR(r.elevation_rad, -std::acos(r_mean / (r_mean + h)), 4e-4);
        EXPECT_NEAR(r.ellipsoid_rad, dip, 1e-9);
      }
      // The fallback without a DTM gives the same.
      auto ell = ellipsoid_horizon(obs, o);
      ASSERT_TRUE(ell);
      EXPECT_TRUE(ell->from_ellipsoid);
      for (std::size_t i = 0; i < ell->rays.size(); ++i) {
        EXPECT_NEAR(ell->rays[i].boundary_rad, prof->rays[i].elevation_rad, 2e-5);
        EXPECT_EQ(ell->rays[i].coverage, Coverage::kOutside);
      }
    }
  }
}

// A flat plain 450 m above the ellipsoid: its DTM horizon and the horizon of the ellipsoid
// raised by 450 m (what the pipeline uses for a simulated flat ground without a DTM) agree,
// and both differ from the horizon of the ellipsoid itself by far more than that.
TEST(Horizon, TheRaisedEllipsoidGivesTheHorizonOfAFlatPlain) {
  const auto dir = test::temp_dir("plain");
  const std::string path = (dir / "plain.tif").string();
  const double ground = 450.0;
  test::write_geographic_dem(path, 43.0, 47.0, 8.0, 14.0, 0.01,
                             [&](double, double) { return ground; });
  auto dtm = Dtm::open(path);
  ASSERT_TRUE(dtm);
  DtmSampler s = (*dtm)->sampler();
  for (double h : {900.0, 2000.0}) {
    const core::Geodetic obs = core::Geodetic::from_deg(45.0, 11.0, h);
    HorizonOptions o;
    o.azimuth_step_rad = deg2rad(30);
    o.max_range_m = 220e3;
    auto prof = compute_horizon(s, obs, o);
    ASSERT_TRUE(prof);
    auto sea = ellipsoid_horizon(obs, o);
    o.surface_height_m = ground;
    auto raised = ellipsoid_horizon(obs, o);
    ASSERT_TRUE(sea && raised);
    for (std::size_t i = 0; i < prof->rays.size(); ++i) {
      const HorizonRay& r = prof->rays[i];
      EXPECT_NEAR(raised->rays[i].boundary_rad, r.elevation_rad, 3e-5) << "h " << h << " ray " << i;
      EXPECT_NEAR(raised->rays[i].distance_m, r.distance_m, 0.05 * r.distance_m);
      EXPECT_GT(raised->rays[i].boundary_rad - sea->rays[i].boundary_rad, 1e-3);
    }
  }
  // At or below the surface the dip is 0; invalid heights are named.
  EXPECT_EQ(ellipsoid_dip_rad(0.8, 0.0, 400.0, 0.0, 450.0), 0.0);
  HorizonOptions bad;
  bad.surface_height_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(bad.validate().find("surface_height_m"), std::string::npos);
}

// Elevation seen from obs of a point, exactly (ECEF -> NED).
double elevation_of(const core::Geodetic& obs, const core::Geodetic& p) {
  const Eigen::Vector3d v = core::LocalNed(obs).ned_from_geodetic(p);
  return std::atan2(-v.z(), std::hypot(v.x(), v.y()));
}

TEST(Horizon, ConeAtAKnownDistance) {
  const auto dir = test::temp_dir("cone");
  const double lat_c = 46.18, lon_c = 8.00;  // apex on a post (0.001 deg grid from 46.0)
  const double height = 1500.0, radius = 10e3;
  auto cone = [&](double lat, double lon) {
    const double d = core::surface_distance_m(core::Geodetic::from_deg(lat, lon, 0),
                                              core::Geodetic::from_deg(lat_c, lon_c, 0));
    return std::max(0.0, height * (1 - d / radius));
  };
  const std::string geo = (dir / "geo.tif").string();
  test::write_geographic_dem(geo, 45.9, 46.4, 7.7, 8.3, 0.001, cone);
  // The same cone in UTM 32N at 50 m posts: the horizon must not depend on the CRS.
  const std::string utm = (dir / "utm.tif").string();
  {
    OGRSpatialReference wgs = test::srs_from("EPSG:4326"), u = test::srs_from("EPSG:32632");
    std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&wgs, &u));
    double x = 8.0, y = 46.05;
    ASSERT_TRUE(ct->Transform(1, &x, &y));
    test::write_dem(utm, 800, 800, "EPSG:32632", {x - 20000, 50, 0, y + 20000, 0, -50}, cone);
  }
  const core::Geodetic obs = core::Geodetic::from_deg(46.0, 8.0, 500.0);  // 20 km south
  const double expected = elevation_of(obs, core::Geodetic::from_deg(lat_c, lon_c, height));
  const double slant = core::slant_distance_m(obs, core::Geodetic::from_deg(lat_c, lon_c, height));
  for (const std::string& path : {geo, utm}) {
    auto dtm = Dtm::open(path);
    ASSERT_TRUE(dtm) << dtm.error().message;
    DtmSampler s = (*dtm)->sampler();
    HorizonOptions o;
    o.azimuth_step_rad = deg2rad(0.5);
    o.max_range_m = 30e3;
    auto prof = compute_horizon(s, obs, o);
    ASSERT_TRUE(prof);
    const HorizonRay& north = prof->rays[0];
    // Sampled every half post along the ray: the apex can be missed by the cone's slope times
    // a quarter post (plus the post grid's own sampling of the apex in UTM).
    const double tol = 0.15 * (path == utm ? 50.0 : 40.0) / 20e3 + 1e-5;
    EXPECT_NEAR(north.elevation_rad, expected, tol) << path;
    EXPECT_LE(north.elevation_rad, expected + 1e-5) << path;
    EXPECT_NEAR(north.distance_m, slant, 60.0) << path;
    // Looking south the plain is flat at 0 m: elevation of ground at the DEM edge or range.
    const HorizonRay& south = prof->rays[prof->rays.size() / 2];
    EXPECT_LT(south.elevation_rad, 0.0);
    // Off the cone's sides the horizon falls away symmetrically.
    const HorizonRay &r10 = prof->rays[20], &l10 = prof->rays[prof->rays.size() - 20];
    EXPECT_NEAR(r10.elevation_rad, l10.elevation_rad, 2e-4) << path;
    EXPECT_LT(r10.elevation_rad, north.elevation_rad);
  }
}

TEST(Horizon, RidgeAtAKnownDistance) {
  const auto dir = test::temp_dir("ridge");
  // A sharp N-S ridge (flanks sloping 0.6, much steeper than the line of sight), so that its
  // crest, not a flank, is the highest point in elevation angle.
  const double lon_r = 8.20, crest = 900.0, half_width_deg = 0.02;  // ~1.5 km each side
  auto ridge = [&](double, double lon) {
    return std::max(0.0, crest * (1.0 - std::abs(lon - lon_r) / half_width_deg));
  };
  const std::string path = (dir / "ridge.tif").string();
  test::write_geographic_dem(path, 45.7, 46.3, 7.9, 8.5, 0.0005, ridge);
  auto dtm = Dtm::open(path);
  ASSERT_TRUE(dtm);
  DtmSampler s = (*dtm)->sampler();
  const core::Geodetic obs = core::Geodetic::from_deg(46.0, 8.0, 200.0);  // ~15.5 km west
  HorizonOptions o;
  o.azimuth_step_rad = deg2rad(5);
  o.max_range_m = 35e3;
  // Fine steps (2 m, not growing with range) so the crest is missed by at most 1 m along the ray,
  // 0.6 m in height; with the default 1 mrad growth the miss is up to slope * 0.5 mrad.
  o.min_step_m = 2.0;
  o.range_step_ratio = 1e-5;
  auto prof = compute_horizon(s, obs, o);
  ASSERT_TRUE(prof);
  const core::LocalNed ned(obs);
  for (double az_deg : {60.0, 90.0, 120.0}) {
    // The crest point seen at this azimuth: bisect along the crest line for it.
    const double a = deg2rad(az_deg);
    double lo = 45.7, hi = 46.3;
    auto side = [&](double lat) {
      const Eigen::Vector3d v = ned.ned_from_geodetic(core::Geodetic::from_deg(lat, lon_r, crest));
      return std::sin(std::atan2(v.y(), v.x()) - a);  // > 0: the point lies clockwise of a
    };
    for (int it = 0; it < 80; ++it) {
      const double mid = 0.5 * (lo + hi);
      (side(mid) > 0 ? lo : hi) = mid;  // clockwise of a: the crossing lies further north
    }
    const core::Geodetic c = core::Geodetic::from_deg(0.5 * (lo + hi), lon_r, crest);
    const double expected = elevation_of(obs, c);
    const HorizonRay& r = prof->rays[static_cast<std::size_t>(std::lround(az_deg / 5))];
    EXPECT_NEAR(r.elevation_rad, expected, 5e-5) << az_deg;
    EXPECT_LE(r.elevation_rad, expected + 1e-6) << az_deg;
    EXPECT_NEAR(r.distance_m, core::slant_distance_m(obs, c), 5.0) << az_deg;
  }
}

// ---- status, fallback, re-use ---------------------------------------------------------------

TEST(Horizon, CoverageStatusAtTheEdgeAndOutside) {
  const auto dir = test::temp_dir("edge");
  const std::string path = (dir / "d.tif").string();
  test::write_geographic_dem(path, 46.0, 46.5, 8.0, 8.5, 0.002,
                             [](double, double) { return 400.0; });
  auto dtm = Dtm::open(path);
  ASSERT_TRUE(dtm);
  DtmSampler s = (*dtm)->sampler();
  HorizonOptions o;
  o.azimuth_step_rad = deg2rad(10);
  o.max_range_m = 50e3;
  // Near the east edge: rays to the east leave the DEM after ~2 km, to the west run 38 km.
  auto prof = compute_horizon(s, core::Geodetic::from_deg(46.25, 8.47, 1400.0), o);
  ASSERT_TRUE(prof);
  const HorizonRay& east = prof->rays[9];
  EXPECT_EQ(east.coverage, Coverage::kOutside);
  EXPECT_LT(east.covered_m, 3000.0);
  EXPECT_GT(east.covered_m, 1500.0);
  EXPECT_GE(east.boundary_rad, east.ellipsoid_rad);
  const HorizonRay& west = prof->rays[27];
  EXPECT_EQ(west.coverage, Coverage::kOutside);
  EXPECT_GT(west.covered_m, 35000.0);
  // Far outside: nothing known, the boundary is the ellipsoid's.
  auto away = compute_horizon(s, core::Geodetic::from_deg(10.0, 8.0, 1000.0), o);
  ASSERT_TRUE(away);
  for (const HorizonRay& r : away->rays) {
    EXPECT_EQ(r.distance_m, 0.0);
    EXPECT_EQ(r.coverage, Coverage::kOutside);
    EXPECT_EQ(r.boundary_rad, r.ellipsoid_rad);
    EXPECT_FALSE(away->elevation_at(r.azimuth_rad).has_value());
  }
  // Bad options and positions are errors, not crashes.
  HorizonOptions bad = o;
  bad.azimuth_step_rad = 0;
  EXPECT_FALSE(compute_horizon(s, core::Geodetic::from_deg(46.2, 8.2, 1000), bad));
  EXPECT_FALSE(compute_horizon(s, core::Geodetic{std::nan(""), 0.1, 100}, o));
}

TEST(Horizon, ProfileInterpolatesBetweenRaysAndWraps) {
  HorizonOptions o;
  o.azimuth_step_rad = deg2rad(45);
  auto p = ellipsoid_horizon(core::Geodetic::from_deg(0, 0, 0), o);
  ASSERT_TRUE(p);
  ASSERT_EQ(p->rays.size(), 8u);
  for (int i = 0; i < 8; ++i) p->rays[static_cast<std::size_t>(i)].boundary_rad = 0.1 * i;
  EXPECT_NEAR(p->boundary_at(deg2rad(22.5)), 0.05, 1e-12);
  EXPECT_NEAR(p->boundary_at(deg2rad(337.5)), 0.35, 1e-12);  // between 315 (0.7) and 360 (0)
  EXPECT_NEAR(p->boundary_at(deg2rad(-22.5)), 0.35, 1e-12);
  EXPECT_NEAR(p->boundary_at(deg2rad(720)), 0.0, 1e-12);
}

TEST(HorizonCache, ReusesWhileTheObserverMovesLittle) {
  const auto dir = test::temp_dir("cache");
  const std::string path = (dir / "d.tif").string();
  test::write_geographic_dem(path, 45.5, 46.5, 7.5, 8.5, 0.005, [](double lat, double lon) {
    return 500 + 400 * std::sin(lat * 40) * std::cos(lon * 30);
  });
  auto dtm = Dtm::open(path);
  ASSERT_TRUE(dtm);
  HorizonOptions o;
  o.azimuth_step_rad = deg2rad(5);
  o.max_range_m = 30e3;
  HorizonCache::Reuse reuse;
  reuse.max_move_m = 200;
  reuse.max_error_rad = 1.0;  // the distance bound governs here
  HorizonCache cache(*dtm, o, reuse);
  const core::Geodetic p0 = core::Geodetic::from_deg(46.0, 8.0, 2000);
  auto a = cache.at(p0);
  ASSERT_TRUE(a);
  EXPECT_TRUE(cache.recomputed_last());
  core::Geodetic p1 = p0;
  p1.lat_rad += 100.0 / 6.37e6;  // 100 m north
  ASSERT_TRUE(cache.at(p1));
  EXPECT_FALSE(cache.recomputed_last());
  EXPECT_EQ(cache.recomputations(), 1u);
  core::Geodetic p2 = p0;
  p2.lat_rad += 300.0 / 6.37e6;
  auto c = cache.at(p2);
  ASSERT_TRUE(c);
  EXPECT_TRUE(cache.recomputed_last());
  EXPECT_EQ(cache.recomputations(), 2u);
  // The angular bound: with max_error 1e-3 rad the allowed move is 1e-3 * min distance.
  HorizonCache::Reuse tight;
  tight.max_move_m = 1e6;
  tight.max_error_rad = 1e-3;
  HorizonCache c2(*dtm, o, tight);
  auto q = c2.at(p0);
  ASSERT_TRUE(q);
  const double allowed = 1e-3 * (*q)->min_distance_m;
  core::Geodetic p3 = p0;
  p3.alt_m += 0.5 * allowed;
  ASSERT_TRUE(c2.at(p3));
  EXPECT_FALSE(c2.recomputed_last());
  p3.alt_m = p0.alt_m + 1.5 * allowed;
  ASSERT_TRUE(c2.at(p3));
  EXPECT_TRUE(c2.recomputed_last());
  // Without a DTM it serves the ellipsoid's horizon and says so.
  HorizonCache none(nullptr, o);
  auto e = none.at(p0);
  ASSERT_TRUE(e);
  EXPECT_TRUE((*e)->from_ellipsoid);
}

}  // namespace
}  // namespace aotrack::terrain
