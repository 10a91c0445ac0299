// The sky mask: the grid-and-fill method against a brute force that classifies every pixel with
// the exact camera model and std::atan2, over many attitudes (rolled, pitched, at the zenith and
// nadir), with and without lens distortion; the ellipsoid fallback; a level camera's horizon row.
#include "terrain/sky_mask.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "core/rotation.h"

namespace aotrack::terrain {
namespace {

using core::deg2rad;

TEST(FastAtan2, WithinTwelveMicroradiansEverywhere) {
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const double a = -core::kPi + core::kTwoPi * i / 200000.0;
    for (double r : {1e-3, 1.0, 1e6}) {
      const double y = r * std::sin(a), x = r * std::cos(a);
      worst = std::max(worst, std::abs(core::wrap_pi(fast_atan2(y, x) - std::atan2(y, x))));
    }
  }
  EXPECT_LT(worst, 1.2e-5);
  EXPECT_EQ(fast_atan2(0.0, 0.0), 0.0);
  EXPECT_NEAR(fast_atan2(1.0, 0.0), core::kPi / 2, 1e-5);
  EXPECT_NEAR(fast_atan2(0.0, -1.0), core::kPi, 1e-5);
  EXPECT_NEAR(fast_atan2(-1.0, 0.0), -core::kPi / 2, 1e-5);
}

// A jagged synthetic horizon (mountains, a gap, one ray straight up as a worst case).
HorizonProfile jagged_profile(double step_deg) {
  HorizonOptions o;
  o.azimuth_step_rad = deg2rad(step_deg);
  auto p = ellipsoid_horizon(core::Geodetic::from_deg(46.5, 8.0, 2000.0), o);
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t i = 0; i < p->rays.size(); ++i) {
    const double az = p->rays[i].azimuth_rad;
    double el = deg2rad(3.0 * std::sin(3 * az) + 1.5 * std::sin(11 * az + 1) + 0.4 * u(rng));
    if (az > deg2rad(200) && az < deg2rad(215)) el = p->rays[i].ellipsoid_rad;  // a valley
    p->rays[i].elevation_rad = el;
    p->rays[i].boundary_rad = std::max(el, p->rays[i].ellipsoid_rad);
    p->rays[i].coverage = Coverage::kInside;
  }
  p->from_ellipsoid = false;
  return *p;
}

// |d boundary / d azimuth| at az (the larger one-sided slope): an error e in a pixel's direction
// moves it by up to e (1 + slope) relative to the boundary.
double boundary_slope(const HorizonProfile& prof, double az) {
  const double h = 1e-7, b = prof.boundary_at(az);
  return std::max(std::abs(prof.boundary_at(az + h) - b), std::abs(b - prof.boundary_at(az - h))) /
         h;
}

struct Compare {
  std::size_t mismatched = 0;      // labels that differ
  std::size_t mismatched_far = 0;  // ... where the exact ray is farther than tol from a threshold
};

Compare compare_with_brute_force(const SkyMasker& m, const HorizonProfile& prof,
                                 const Eigen::Matrix3d& R_BN, const cv::Mat& mask, double margin,
                                 double tol) {
  Compare c;
  const core::CameraModel& cam = m.camera();
  const Eigen::Matrix3d R_NC = R_BN.transpose() * cam.R_CB().transpose();
  for (int v = 0; v < mask.rows; ++v) {
    for (int u = 0; u < mask.cols; ++u) {
      const auto ray = cam.pixel_to_ray(Eigen::Vector2d(u, v));
      if (!ray) continue;
      const Eigen::Vector3d d = R_NC * *ray;
      const double az = std::atan2(d.y(), d.x());
      const double el = std::atan2(-d.z(), std::hypot(d.x(), d.y()));
      const double b = prof.boundary_at(az);
      const std::uint8_t want = el > b + margin   ? kMaskSky
                                : el < b - margin ? kMaskTerrain
                                                  : kMaskMargin;
      const std::uint8_t got = mask.at<std::uint8_t>(v, u);
      if (got != want) {
        ++c.mismatched;
        const double dist = std::min(std::abs(el - (b + margin)), std::abs(el - (b - margin)));
        if (dist > tol * (1.0 + boundary_slope(prof, az))) {
          ++c.mismatched_far;
          std::printf(
              "far mismatch at %d,%d: el %.6f b %.6f margin %.6f want %d got %d dist %.2e\n", u, v,
              el, b, margin, want, got, dist);
        }
      }
    }
  }
  return c;
}

TEST(SkyMask, MatchesBruteForceOverManyAttitudes) {
  const HorizonProfile prof = jagged_profile(0.25);
  for (bool distorted : {false, true}) {
    core::Intrinsics k = core::Intrinsics::from_hfov(400, 300, deg2rad(60));
    if (distorted) {
      k.distortion = {-0.25, 0.08, 0.001, -0.0015, -0.01};
      k.cx += 7.3;
      k.cy -= 4.1;
    }
    const core::CameraModel cam(k, core::R_CB_from_mount(core::EulerZYX::from_deg(0, 5, 30)));
    SkyMaskOptions o;
    o.margin_rad = deg2rad(0.3);
    auto masker = SkyMasker::create(cam, o);
    ASSERT_TRUE(masker) << masker.error().message;
    // The interpolation error the masker reports, as an angle, plus fast_atan2's 1e-5.
    const double ifov = deg2rad(60) / 400;
    const double tol = masker->interpolation_error_px() * ifov * 1.5 + 1.3e-5;
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> uyaw(0, 360), uroll(-60, 60), upitch(-30, 30);
    std::vector<core::EulerZYX> poses = {core::EulerZYX::from_deg(0, 0, 0),
                                         core::EulerZYX::from_deg(35, -2, 200),
                                         core::EulerZYX::from_deg(0, 85, 10),     // at the zenith
                                         core::EulerZYX::from_deg(0, -88, 10),    // at the nadir
                                         core::EulerZYX::from_deg(90, 0, 45),     // on its side
                                         core::EulerZYX::from_deg(180, 0, 300)};  // upside down
    for (int n = 0; n < 12; ++n)
      poses.push_back(core::EulerZYX::from_deg(uroll(rng), upitch(rng), uyaw(rng)));
    cv::Mat mask;
    std::size_t total_exact = 0;
    for (const core::EulerZYX& e : poses) {
      const Eigen::Matrix3d R_BN = core::R_BN_from_euler(e);
      const SkyMaskStats st = masker->compute(prof, R_BN, mask);
      ASSERT_EQ(mask.cols, 400);
      ASSERT_EQ(mask.rows, 300);
      EXPECT_NEAR(st.sky_fraction + st.margin_fraction + st.terrain_fraction, 1.0, 1e-12);
      EXPECT_FALSE(st.from_ellipsoid);
      const Compare c = compare_with_brute_force(*masker, prof, R_BN, mask, o.margin_rad, tol);
      EXPECT_EQ(c.mismatched_far, 0u) << "distorted " << distorted << " roll " << e.roll
                                      << " pitch " << e.pitch << " yaw " << e.yaw;
      EXPECT_LT(c.mismatched, 200u);
      total_exact += st.exact_pixels;
    }
    std::printf(
        "[ info ] %s: cell %d px, interpolation error %.4f px, %.1f%% of pixels done "
        "one by one\n",
        distorted ? "distorted" : "pinhole", masker->cell_px(), masker->interpolation_error_px(),
        100.0 * total_exact / (400.0 * 300.0 * poses.size()));
  }
}

TEST(SkyMask, LevelCameraOverTheSeaSplitsAtTheDipRow) {
  const core::Intrinsics k = core::Intrinsics::from_hfov(640, 480, deg2rad(50));
  const core::CameraModel cam(k, core::R_CB_from_mount(core::EulerZYX{}));
  SkyMaskOptions o;
  o.margin_rad = deg2rad(0.2);
  auto masker = SkyMasker::create(cam, o);
  ASSERT_TRUE(masker);
  EXPECT_LT(masker->interpolation_error_px(), 1e-9);  // pinhole: interpolation is exact
  HorizonOptions ho;
  ho.azimuth_step_rad = deg2rad(1);
  auto ell = ellipsoid_horizon(core::Geodetic::from_deg(0.0, 0.0, 1000.0), ho);
  ASSERT_TRUE(ell);
  cv::Mat mask;
  const SkyMaskStats st = masker->compute(*ell, core::R_BN_from_euler(core::EulerZYX{}), mask);
  EXPECT_TRUE(st.from_ellipsoid);
  EXPECT_EQ(st.partial_rays, ell->rays.size());
  // Centre column: rows above cy - fy tan(dip + margin) are sky, below cy - fy tan(dip - margin)
  // terrain.
  const double dip = ell->rays[0].boundary_rad;
  const double v_sky = k.cy - k.fy * std::tan(dip + o.margin_rad);
  const double v_ter = k.cy - k.fy * std::tan(dip - o.margin_rad);
  for (int v = 0; v < k.height; ++v) {
    const std::uint8_t got = mask.at<std::uint8_t>(v, 320);
    if (v < v_sky - 0.5) {
      EXPECT_EQ(got, kMaskSky) << v;
    }
    if (v > v_ter + 0.5) {
      EXPECT_EQ(got, kMaskTerrain) << v;
    }
    if (v > v_sky + 0.5 && v < v_ter - 0.5) {
      EXPECT_EQ(got, kMaskMargin) << v;
    }
  }
  EXPECT_GT(st.sky_fraction, 0.45);
  EXPECT_LT(st.sky_fraction, 0.55);
}

TEST(SkyMask, RejectsBadOptionsAndCameras) {
  const core::CameraModel cam(core::Intrinsics::from_hfov(64, 48, deg2rad(40)),
                              Eigen::Matrix3d::Identity());
  SkyMaskOptions bad;
  bad.cell_px = 1;
  EXPECT_FALSE(SkyMasker::create(cam, bad));
  core::Intrinsics k;
  k.width = 0;
  EXPECT_FALSE(SkyMasker::create(core::CameraModel(k, Eigen::Matrix3d::Identity())));
}

TEST(SkyMask, FullResolutionEightMegapixelFrameAgreesOnASubsample) {
  const core::Intrinsics k = core::Intrinsics::from_hfov(3296, 2472, deg2rad(60));
  const core::CameraModel cam(k, core::R_CB_from_mount(core::EulerZYX::from_deg(0, 0, -25)));
  auto masker = SkyMasker::create(cam);
  ASSERT_TRUE(masker);
  const HorizonProfile prof = jagged_profile(0.1);
  cv::Mat mask;
  const Eigen::Matrix3d R_BN = core::R_BN_from_euler(core::EulerZYX::from_deg(12, 3, 80));
  const SkyMaskStats st = masker->compute(prof, R_BN, mask);
  ASSERT_EQ(mask.cols, 3296);
  ASSERT_EQ(mask.rows, 2472);
  EXPECT_GT(st.sky_fraction, 0.1);
  EXPECT_GT(st.terrain_fraction, 0.1);
  EXPECT_LT(st.exact_pixels, mask.total() / 5);
  const Eigen::Matrix3d R_NC = R_BN.transpose() * cam.R_CB().transpose();
  int far_mismatch = 0;
  for (int v = 0; v < mask.rows; v += 7) {
    for (int u = 0; u < mask.cols; u += 5) {
      const Eigen::Vector3d d = R_NC * *cam.pixel_to_ray(Eigen::Vector2d(u, v));
      const double el = std::atan2(-d.z(), std::hypot(d.x(), d.y()));
      const double b = prof.boundary_at(std::atan2(d.y(), d.x()));
      const double m = SkyMaskOptions{}.margin_rad;
      const std::uint8_t want = el > b + m ? kMaskSky : el < b - m ? kMaskTerrain : kMaskMargin;
      const double dist = std::min(std::abs(el - b - m), std::abs(el - b + m));
      const double slope = boundary_slope(prof, std::atan2(d.y(), d.x()));
      if (mask.at<std::uint8_t>(v, u) != want && dist > 1.3e-5 * (1.0 + slope)) {
        ++far_mismatch;
        std::printf("8MP far mismatch at %d,%d: el %.6f b %.6f want %d got %d dist %.2e\n", u, v,
                    el, b, want, mask.at<std::uint8_t>(v, u), dist);
      }
    }
  }
  EXPECT_EQ(far_mismatch, 0);
}

}  // namespace
}  // namespace aotrack::terrain
