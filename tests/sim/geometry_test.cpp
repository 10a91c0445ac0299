// Geometry of the renders against their truth: intruder blob centroid at the truth pixel,
// alpha_true equal to the camera model's alpha of the true sun, ghost centres on the flare line
// within the decentring, and the rendered horizon where the terrain module puts it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "core/angles.h"
#include "core/geodesy.h"
#include "flare/sun_in_camera.h"
#include "sim/aircraft_shape.h"
#include "sim/flare_layout.h"
#include "sim/renderer.h"
#include "terrain/dtm.h"
#include "terrain/ray_terrain.h"

namespace aotrack::sim {
namespace {

core::CameraSpec camera(int w, int h, double hfov_deg, core::EulerZYX mount = {}) {
  core::CameraSpec c;
  c.id = "cam";
  c.intrinsics = core::Intrinsics::from_hfov(w, h, core::deg2rad(hfov_deg));
  c.mount = mount;
  return c;
}

// A clean linear sensor: no noise, no flare, no clouds, gamma 1, 16 bit.
void clean(Environment& env, SensorModel& sensor) {
  env.flare.strength = 0.0;
  env.clouds.cover = 0.0;
  sensor.full_well_e = 1e13;
  sensor.read_noise_e = 0.0;
  sensor.gamma = 1.0;
  sensor.bits = 16;
  sensor.exposure_drift = 0.0;
}

FrameInput pose(const core::Geodetic& at, const core::EulerZYX& att, const Eigen::Vector3d& sun) {
  FrameInput in;
  in.ownship_ecef = core::ecef_from_geodetic(at);
  in.R_NE = core::R_NE(at.lat_rad, at.lon_rad);
  in.R_BN = core::R_BN_from_euler(att);
  in.sun_ned = sun.normalized();
  return in;
}

struct Centroid {
  double u = 0, v = 0, mass = 0;
};

Centroid dark_centroid(const cv::Mat& with, const cv::Mat& without) {
  Centroid c;
  for (int v = 0; v < with.rows; ++v) {
    for (int u = 0; u < with.cols; ++u) {
      const double w = static_cast<double>(without.at<std::uint16_t>(v, u)) -
                       static_cast<double>(with.at<std::uint16_t>(v, u));
      if (w <= 0) continue;
      c.u += w * u;
      c.v += w * v;
      c.mass += w;
    }
  }
  if (c.mass > 0) {
    c.u /= c.mass;
    c.v /= c.mass;
  }
  return c;
}

struct IntruderCase {
  Intruder::Shape shape;
  double yaw_deg;  // intruder heading (view: 0 tail-on, 90 side, 180 head-on)
  double north_m, east_m, down_m;
  double speed_mps;
};

class IntruderCentroid : public ::testing::TestWithParam<IntruderCase> {};

TEST_P(IntruderCentroid, BlobCentroidAtTruthPixel) {
  const IntruderCase ic = GetParam();
  Environment env;
  SensorModel sensor;
  clean(env, sensor);
  sensor.exposure_s = 0.02;  // visible motion blur
  const core::Geodetic own = core::Geodetic::from_deg(47.0, 8.0, 1500.0);
  const RenderTerrain terrain = RenderTerrain::flat(own, 400.0);
  const Renderer r(env, sensor, terrain, 7);
  const PreparedCamera cam(camera(400, 300, 30.0));
  FrameInput in = pose(own, {}, Eigen::Vector3d(-1, 0.3, -0.5));  // sun behind, high
  const AircraftShape shape = make_aircraft_shape(ic.shape, 11.0);
  AircraftInFrame a;
  a.id = "A";
  a.shape = &shape;
  a.wingspan_m = 11.0;
  const core::LocalNed ned(own);
  const Eigen::Vector3d p{ic.north_m, ic.east_m, ic.down_m};
  const double yaw = core::deg2rad(ic.yaw_deg);
  const Eigen::Vector3d vel = ic.speed_mps * Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0);
  a.centre_ecef = ned.ecef_from_ned(p);
  for (int k = 0; k < kBlurSamples; ++k) {
    const double dt = sensor.exposure_s * ((k + 0.5) / kBlurSamples - 0.5);
    a.pos_ecef[static_cast<std::size_t>(k)] = ned.ecef_from_ned(p + dt * vel);
  }
  a.R_EB = core::R_NE(own.lat_rad, own.lon_rad).transpose() *
           core::R_BN_from_euler(core::EulerZYX{0, 0, yaw}).transpose();
  const RenderedFrame bg = r.render(in, cam, 0, false);
  in.aircraft.push_back(a);
  const RenderedFrame fr = r.render(in, cam, 0, false);
  ASSERT_EQ(fr.aircraft.size(), 1u);
  const AircraftTruth& t = fr.aircraft[0];
  ASSERT_TRUE(t.in_view);
  EXPECT_FALSE(t.occluded);
  const Centroid c = dark_centroid(fr.image, bg.image);
  ASSERT_GT(c.mass, 0.0);
  // The truth pixel is the projection of the area-weighted centroid of the 3-D pieces; the
  // silhouette's centroid moves with the view by a few percent of the span (fin, tail, wing seen
  // edge-on), which is 0.3 px for these 7-10 px aircraft.
  EXPECT_NEAR(c.u, t.pixel.x(), 0.3) << "truth " << t.pixel.transpose();
  EXPECT_NEAR(c.v, t.pixel.y(), 0.3) << "truth " << t.pixel.transpose();
  EXPECT_NEAR(t.wingspan_px, 746.4 * 11.0 / t.range_m, 0.5);
}

INSTANTIATE_TEST_SUITE_P(
    Views, IntruderCentroid,
    ::testing::Values(IntruderCase{Intruder::Shape::kLowWing, 180, 1200, 40, -30, 55},
                      IntruderCase{Intruder::Shape::kLowWing, 180, 1200, 0, -30, 0},
                      IntruderCase{Intruder::Shape::kLowWing, 180, 1200, 0, 0, 0},
                      IntruderCase{Intruder::Shape::kLowWing, 90, 900, -60, -20, 60},
                      IntruderCase{Intruder::Shape::kHighWing, 135, 700, 25, -35, 50},
                      IntruderCase{Intruder::Shape::kGlider, 60, 1500, 80, -60, 35},
                      IntruderCase{Intruder::Shape::kLowWing, 200, 3000, 150, -80, 60}));

TEST(IntruderOcclusion, BehindTerrainIsNotDrawn) {
  Environment env;
  SensorModel sensor;
  clean(env, sensor);
  const core::Geodetic own = core::Geodetic::from_deg(47.0, 8.0, 1500.0);
  const RenderTerrain terrain = RenderTerrain::flat(own, 400.0);
  const Renderer r(env, sensor, terrain, 7);
  const PreparedCamera cam(camera(400, 300, 30.0, core::EulerZYX::from_deg(0, -30, 0)));
  FrameInput in = pose(own, {}, Eigen::Vector3d(-1, 0.3, -0.5));
  const AircraftShape shape = make_aircraft_shape(Intruder::Shape::kLowWing, 11.0);
  AircraftInFrame a;
  a.id = "under";
  a.shape = &shape;
  a.wingspan_m = 11.0;
  const core::LocalNed ned(own);
  a.centre_ecef = ned.ecef_from_ned(Eigen::Vector3d(1500, 0, 1300));  // 200 m below ground
  for (auto& p : a.pos_ecef) p = a.centre_ecef;
  const RenderedFrame bg = r.render(in, cam, 0, false);
  in.aircraft.push_back(a);
  const RenderedFrame fr = r.render(in, cam, 0, false);
  ASSERT_TRUE(fr.aircraft[0].in_view);
  EXPECT_TRUE(fr.aircraft[0].occluded);
  EXPECT_EQ(cv::norm(fr.image, bg.image, cv::NORM_INF), 0.0);
}

TEST(FlareTruth, AlphaTrueIsTheCameraModelsAlphaOfTheSun) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> ang(-1.0, 1.0);
  core::CameraSpec spec = camera(3296, 2472, 60.0, core::EulerZYX::from_deg(0, -3, 25));
  spec.intrinsics.cx += 17.0;  // principal point off the image centre
  spec.intrinsics.cy -= 9.0;
  spec.intrinsics.distortion.k1 = -0.08;
  spec.intrinsics.distortion.k2 = 0.01;
  const core::CameraModel model = spec.model();
  FlareModel fm;
  int in_front = 0;
  for (int i = 0; i < 500; ++i) {
    const core::EulerZYX att{0.3 * ang(rng), 0.2 * ang(rng), 3.0 * ang(rng)};
    const Eigen::Vector3d sun_ned =
        Eigen::Vector3d(ang(rng), ang(rng), -std::abs(ang(rng))).normalized();
    const Eigen::Matrix3d R_BN = core::R_BN_from_euler(att);
    const flare::SunInCamera sc = flare::sun_in_camera(sun_ned, R_BN, model);
    const FlareLayout f = layout_flare(fm, model, sc.dir_cam, 1);
    if (!f.sun_in_front) continue;
    ++in_front;
    const double a = core::alpha_of_pixel(f.sun_px, spec.intrinsics.cx, spec.intrinsics.cy);
    EXPECT_LT(core::rad2deg(core::line_angle_diff(a, sc.line.alpha_rad)), 1e-7);
  }
  EXPECT_GT(in_front, 100);
}

TEST(FlareTruth, GhostCentresLieOnTheLineWithinTheDecentring) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  core::CameraSpec spec = camera(1024, 768, 60.0);
  spec.intrinsics.cx += 6.0;
  const core::CameraModel model = spec.model();
  const Eigen::Vector2d c{spec.intrinsics.cx, spec.intrinsics.cy};
  for (double dec : {0.0, 3.0, 12.0}) {
    FlareModel fm;
    fm.decentring_px = dec;
    double worst = 0.0;
    int ghosts = 0;
    for (int i = 0; i < 300; ++i) {
      const Eigen::Vector3d s = Eigen::Vector3d(0.6 * u(rng), 0.45 * u(rng), 1.0).normalized();
      const FlareLayout f = layout_flare(fm, model, s, 3);
      const Eigen::Vector2d d = (f.sun_px - c).normalized();
      for (const GhostInstance& g : f.ghosts) {
        const Eigen::Vector2d r = g.centre_px - c;
        worst = std::max(worst, std::abs(r.x() * d.y() - r.y() * d.x()));
        ++ghosts;
      }
    }
    EXPECT_GT(ghosts, 500);
    EXPECT_LE(worst, dec + 1e-6) << "decentring " << dec;
    if (dec > 0) {
      EXPECT_GT(worst, 0.5 * dec);  // the decentring is really applied
    }
  }
}

TEST(FlareRender, RenderedGhostsSitAtTheirTruthCentres) {
  Environment env;
  SensorModel sensor;
  clean(env, sensor);
  env.flare.strength = 1.0;
  env.flare.bloom = 0.0;
  env.flare.starburst_rays = 0;
  env.flare.decentring_px = 5.0;
  const core::Geodetic own = core::Geodetic::from_deg(47.0, 8.0, 3000.0);
  const RenderTerrain terrain = RenderTerrain::flat(own, 400.0);
  const PreparedCamera cam(camera(640, 480, 60.0));
  // Sun 12 deg up and 15 deg right of the nose.
  const double e = core::deg2rad(12.0), az = core::deg2rad(15.0);
  const FrameInput in =
      pose(own, {},
           Eigen::Vector3d(std::cos(e) * std::cos(az), std::cos(e) * std::sin(az), -std::sin(e)));
  const RenderedFrame fr = Renderer(env, sensor, terrain, 5).render(in, cam, 0, false);
  Environment off = env;
  off.flare.strength = 0.0;
  const RenderedFrame bg = Renderer(off, sensor, terrain, 5).render(in, cam, 0, false);
  ASSERT_GE(fr.flare.ghosts.size(), 4u);
  int checked = 0;
  for (const GhostInstance& g : fr.flare.ghosts) {
    // Only ghosts fully inside and clear of the others and of the sun.
    const double R = g.radius_px + 3.0;
    bool clear = (g.centre_px - fr.flare.sun_px).norm() > R + 40.0 && g.centre_px.x() - R > 0 &&
                 g.centre_px.y() - R > 0 && g.centre_px.x() + R < 639 && g.centre_px.y() + R < 479;
    for (const GhostInstance& h : fr.flare.ghosts) {
      if (h.index != g.index && (h.centre_px - g.centre_px).norm() < R + h.radius_px + 3.0)
        clear = false;
    }
    if (!clear) continue;
    double su = 0, sv = 0, m = 0;
    for (int v = static_cast<int>(g.centre_px.y() - R); v <= static_cast<int>(g.centre_px.y() + R);
         ++v) {
      for (int u = static_cast<int>(g.centre_px.x() - R);
           u <= static_cast<int>(g.centre_px.x() + R); ++u) {
        const double w = static_cast<double>(fr.image.at<std::uint16_t>(v, u)) -
                         bg.image.at<std::uint16_t>(v, u);
        if (w <= 0) continue;
        su += w * u;
        sv += w * v;
        m += w;
      }
    }
    ASSERT_GT(m, 0.0) << "ghost " << g.index;
    EXPECT_NEAR(su / m, g.centre_px.x(), 0.3) << "ghost " << g.index;
    EXPECT_NEAR(sv / m, g.centre_px.y(), 0.3) << "ghost " << g.index;
    ++checked;
  }
  EXPECT_GE(checked, 2);
}

// The first terrain row from the top in column u of a sky mask, or -1.
int mask_horizon(const cv::Mat& mask, int u) {
  for (int v = 0; v < mask.rows; ++v) {
    if (mask.at<std::uint8_t>(v, u) == 0) return v;
  }
  return -1;
}

// The row in column u where a terrain-module ray first hits, by bisection over v (rays above the
// horizon miss). `hit` tells whether the ray through (u, v) meets the ground.
template <typename Hit>
double module_horizon(int u, int rows, Hit hit) {
  if (!hit(u, rows - 1.0)) return -1;
  if (hit(u, 0.0)) return 0;
  double lo = 0.0, hi = rows - 1.0;
  while (hi - lo > 0.05) {
    const double mid = 0.5 * (lo + hi);
    (hit(u, mid) ? hi : lo) = mid;
  }
  return hi;
}

TEST(Horizon, FlatGroundAgreesWithTheTerrainModulesEllipsoid) {
  Environment env;
  SensorModel sensor;
  clean(env, sensor);
  const core::Geodetic own = core::Geodetic::from_deg(47.0, 8.0, 3400.0);
  const RenderTerrain terrain = RenderTerrain::flat(own, 400.0);
  const PreparedCamera cam(camera(320, 240, 60.0));
  const core::EulerZYX att = core::EulerZYX::from_deg(12.0, -4.0, 30.0);
  const FrameInput in = pose(own, att, Eigen::Vector3d(-1, 0, -1));
  const RenderedFrame fr = Renderer(env, sensor, terrain, 1).render(in, cam, 0, true);
  const Eigen::Matrix3d R_NC = (cam.model().R_CB() * in.R_BN).transpose();
  terrain::RayOptions opt;
  opt.max_range_m = 400e3;
  auto hit = [&](int u, double v) {
    const Eigen::Vector3d d = R_NC * *cam.model().pixel_to_ray(Eigen::Vector2d(u, v));
    return terrain::intersect_ellipsoid(own, d, opt, 400.0).status == terrain::RayStatus::kHit;
  };
  int compared = 0;
  for (int u = 0; u < 320; u += 16) {
    const int vr = mask_horizon(fr.sky_mask, u);
    const double vm = module_horizon(u, 240, hit);
    if (vr <= 0 || vm <= 0) continue;
    // Pixel v is terrain when its centre ray hits: the first such row is ceil(vm).
    EXPECT_NEAR(vr, vm, 1.0) << "column " << u;
    ++compared;
  }
  EXPECT_GE(compared, 15);
}

TEST(Horizon, DtmTerrainAgreesWithTheTerrainModule) {
  const std::filesystem::path dem =
      std::filesystem::path(AOTRACK_SHARED_DATA_DIR) / "dem/switzerland_elev_1km_robinson.tif";
  if (!std::filesystem::exists(dem)) GTEST_SKIP() << "no " << dem << " (shared data absent)";
  auto dtm = terrain::Dtm::open(dem.string());
  ASSERT_TRUE(dtm.ok()) << dtm.error().message;
  terrain::DtmSampler sampler = (*dtm)->sampler();
  // Over the Swiss Plateau at 2300 m, looking south-east at the Alps, slightly banked.
  const core::Geodetic own = core::Geodetic::from_deg(46.95, 7.45, 2300.0);
  const RenderTerrain terrain = RenderTerrain::from_heights(
      own, 500.0, 300,
      [&](double lat, double lon) -> std::optional<double> {
        const auto h = sampler.height(lat, lon);
        if (!h.ok()) return std::nullopt;
        return h.height_m;
      },
      450.0);
  Environment env;
  SensorModel sensor;
  clean(env, sensor);
  const PreparedCamera cam(camera(320, 240, 60.0));
  const core::EulerZYX att = core::EulerZYX::from_deg(3.0, 2.0, 140.0);
  const FrameInput in = pose(own, att, Eigen::Vector3d(-1, 0, -1));
  const RenderedFrame fr = Renderer(env, sensor, terrain, 1).render(in, cam, 0, true);
  const Eigen::Matrix3d R_NC = (cam.model().R_CB() * in.R_BN).transpose();
  terrain::RayOptions opt;
  opt.max_range_m = 140e3;
  auto hit = [&](int u, double v) {
    const Eigen::Vector3d d = R_NC * *cam.model().pixel_to_ray(Eigen::Vector2d(u, v));
    const auto h = terrain::intersect_terrain(sampler, own, d, opt);
    return h.status == terrain::RayStatus::kHit;
  };
  int compared = 0;
  int close = 0;
  for (int u = 0; u < 320; u += 10) {
    const int vr = mask_horizon(fr.sky_mask, u);
    const double vm = module_horizon(u, 240, hit);
    if (vr <= 0 || vm <= 0) continue;
    ++compared;
    if (std::abs(vr - vm) <= 1.5) ++close;
    EXPECT_NEAR(vr, vm, 3.0) << "column " << u;
  }
  EXPECT_GE(compared, 20);
  EXPECT_GE(close, compared * 9 / 10);  // resampling the DTM costs a pixel at most, mostly
}

}  // namespace
}  // namespace aotrack::sim
