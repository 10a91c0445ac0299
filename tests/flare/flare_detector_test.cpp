// The lens flare stage on synthetic frames with a known line (issue 5 acceptance): convergence
// from initial errors of several degrees, rejection of blooming and the sun disk, and the
// image-only fallback without meta.
#include "flare/flare_detector.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <optional>

#include "core/angles.h"
#include "tests/flare/synthetic_flare_frame.h"

namespace aotrack::flare {
namespace {

using core::deg2rad;
using core::rad2deg;

double alpha_error_deg(const FlareResult& r, const test::SyntheticScene& s) {
  return rad2deg(core::line_angle_diff(r.alpha_rad, s.alpha_rad));
}

// A detector that declares line-consistent candidates from one frame (no verifier), from cfg.
FlareDetector make_detector(FlareConfig cfg = {}) {
  cfg.declare_unverified = true;
  auto d = FlareDetector::create(cfg);
  EXPECT_TRUE(d.ok()) << d.error().message;
  return std::move(d).value();
}

TEST(FlareDetector, RejectsAnInvalidConfigNamingTheKey) {
  FlareConfig cfg;
  cfg.window_width_px = -1;
  cfg.threshold_block_px = 40;
  auto d = FlareDetector::create(cfg);
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.error().message.find("window_width_px"), std::string::npos);
  EXPECT_NE(d.error().message.find("threshold_block_px"), std::string::npos);
}

TEST(FlareDetector, RejectsAWrongImageTypeOrSize) {
  test::SyntheticScene s;
  s.width = 640;
  s.height = 480;
  auto det = make_detector();
  const cv::Mat colour(480, 640, CV_8UC3, cv::Scalar::all(0));
  EXPECT_FALSE(det.detect(colour, s.camera(), std::nullopt, nullptr).ok());
  const cv::Mat small(240, 320, CV_8UC1, cv::Scalar::all(0));
  EXPECT_FALSE(det.detect(small, s.camera(), std::nullopt, nullptr).ok());
}

TEST(FlareDetector, SunBasedLineOnTargetConvergesAtOnce) {
  test::SyntheticScene s;
  s.ghosts = test::ghost_chain();
  const cv::Mat img = test::render_scene(s);
  auto det = make_detector();
  auto r = det.detect(img, s.camera(), test::sun_with_error(s, 0.0), nullptr);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->method, FlareMethod::kSun);
  EXPECT_TRUE(r->converged);
  EXPECT_EQ(r->iterations, 1);
  EXPECT_LT(alpha_error_deg(*r, s), 0.3);
  // Every ghost is reported, each within 2 px of where it was drawn.
  ASSERT_EQ(r->flares.size(), s.ghosts.size());
  for (const auto& g : s.ghosts) {
    double best = 1e9;
    for (const auto& f : r->flares) best = std::min(best, (f.centre_px - s.ghost_px(g)).norm());
    EXPECT_LT(best, 2.0) << "ghost at m = " << g.m;
  }
  EXPECT_EQ(r->mask.discs.size(), r->flares.size());
  for (const auto& g : s.ghosts) EXPECT_TRUE(r->mask.contains(s.ghost_px(g)));
}

TEST(FlareDetector, NoSearchWhenTheSunIsFarOutsideTheFieldOfView) {
  test::SyntheticScene s;
  s.ghosts = test::ghost_chain();
  const cv::Mat img = test::render_scene(s);
  // The same frame, its sun now behind the camera on the same line (as in level flight with
  // the sun behind the aircraft): a lens makes no ghosts of it, so nothing is declared.
  flare::SunInCamera behind = test::sun_with_error(s, 0.0);
  behind.dir_cam = Eigen::Vector3d(-behind.dir_cam.x(), -behind.dir_cam.y(), -0.5).normalized();
  behind.image = s.camera().project(behind.dir_cam);
  behind.line = s.camera().flare_line(behind.dir_cam);
  auto det = make_detector();
  auto r = det.detect(img, s.camera(), behind, nullptr);
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r->searched);
  ASSERT_TRUE(r->sun_outside_fov_deg.has_value());
  EXPECT_GT(*r->sun_outside_fov_deg, 90.0);
  EXPECT_TRUE(r->flares.empty());
  EXPECT_TRUE(r->mask.discs.empty());
  EXPECT_TRUE(r->candidates.empty());
  EXPECT_LT(alpha_error_deg(*r, s), 0.01);  // the predicted line is still reported
  // In the field of view the same ghosts are found; and with the limit at 180 deg always.
  auto in_view = det.detect(img, s.camera(), test::sun_with_error(s, 0.0), nullptr);
  ASSERT_TRUE(in_view.ok());
  EXPECT_TRUE(in_view->searched);
  EXPECT_LE(*in_view->sun_outside_fov_deg, 30.0);
  EXPECT_EQ(in_view->flares.size(), s.ghosts.size());
  FlareConfig always;
  always.max_sun_outside_fov_deg = 180.0;
  auto det_always = make_detector(always);
  auto r_always = det_always.detect(img, s.camera(), behind, nullptr);
  ASSERT_TRUE(r_always.ok());
  EXPECT_TRUE(r_always->searched);
  EXPECT_EQ(r_always->flares.size(), s.ghosts.size());
}

TEST(FlareDetector, RefinementConvergesFromInitialErrorsOfSeveralDegrees) {
  auto det = make_detector();
  for (double alpha_true : {20.0, 63.0, 101.0, 148.0}) {
    test::SyntheticScene s;
    s.alpha_rad = deg2rad(alpha_true);
    s.ghosts = test::ghost_chain();
    s.seed = static_cast<unsigned>(alpha_true);
    const cv::Mat img = test::render_scene(s);
    for (double err : {-4.0, -2.5, 2.5, 4.0}) {
      auto r = det.detect(img, s.camera(), test::sun_with_error(s, deg2rad(err)), nullptr);
      ASSERT_TRUE(r.ok());
      EXPECT_NEAR(rad2deg(core::line_angle_diff(r->alpha_initial_rad, s.alpha_rad)), std::abs(err),
                  1e-6);
      EXPECT_TRUE(r->converged) << "alpha " << alpha_true << " error " << err;
      EXPECT_GE(r->iterations, 2) << "an error of " << err << " deg needs a refinement step";
      EXPECT_LT(alpha_error_deg(*r, s), 0.5) << "alpha " << alpha_true << " error " << err;
    }
  }
}

// A yaw error of a few degrees turns the predicted line by 10-15 deg when the sun is near the
// image centre: the window about it misses the ghosts. The sweep about the prediction finds the
// line again; without it (sun_search_range_deg = 0) the refinement fails on these cases.
TEST(FlareDetector, SweepAboutThePredictionRecoversALargeLineError) {
  FlareConfig narrow_cfg;
  narrow_cfg.sun_search_range_deg = 0.0;
  auto narrow = make_detector(narrow_cfg);
  auto det = make_detector();
  int narrow_failures = 0;
  int cases = 0;
  for (double alpha_true : {30.0, 117.0}) {
    test::SyntheticScene s;
    s.alpha_rad = deg2rad(alpha_true);
    s.sun_distance_px = 1000;  // the sun in the image, ~1000 px from its centre
    // No ghost near the centre: at 12 deg off, every one lies 90+ px from the predicted line,
    // outside the 120 px window.
    s.ghosts = {{0.45, 16, 30}, {-0.45, 20, 28}, {-0.7, 12, 40}, {0.7, 9, 45}, {0.9, 14, 35}};
    s.seed = static_cast<unsigned>(alpha_true) + 3;
    const cv::Mat img = test::render_scene(s);
    for (double err : {-15.0, -12.0, 12.0, 15.0}) {
      ++cases;
      const auto sun = test::sun_with_error(s, deg2rad(err));
      ASSERT_TRUE(sun.image.in_image);
      auto r = det.detect(img, s.camera(), sun, nullptr);
      ASSERT_TRUE(r.ok());
      EXPECT_EQ(r->method, FlareMethod::kSun);
      EXPECT_TRUE(r->converged) << "alpha " << alpha_true << " error " << err;
      EXPECT_LT(alpha_error_deg(*r, s), 0.5) << "alpha " << alpha_true << " error " << err;
      EXPECT_GE(r->flares.size(), 4u);
      auto n = narrow.detect(img, s.camera(), sun, nullptr);
      ASSERT_TRUE(n.ok());
      EXPECT_FALSE(n->widened);
      if (!n->converged || alpha_error_deg(*n, s) > 2.0) {
        ++narrow_failures;
        EXPECT_TRUE(r->widened) << "alpha " << alpha_true << " error " << err;
      }
    }
  }
  std::printf("window about the prediction alone failed in %d of %d cases\n", narrow_failures,
              cases);
  EXPECT_GE(narrow_failures, cases / 2);
}

// Adds a smooth dome a (1 - r^2 / R^2) inside radius R about p (a cloud puff: concave, so the
// adaptive threshold finds its whole middle).
void add_dome(cv::Mat& img, const Eigen::Vector2d& p, double radius, double a) {
  for (int y = std::max(0, static_cast<int>(p.y() - radius));
       y <= std::min(img.rows - 1, static_cast<int>(p.y() + radius)); ++y) {
    for (int x = std::max(0, static_cast<int>(p.x() - radius));
         x <= std::min(img.cols - 1, static_cast<int>(p.x() + radius)); ++x) {
      const double r2 = (Eigen::Vector2d(x, y) - p).squaredNorm() / (radius * radius);
      if (r2 >= 1.0) continue;
      auto& v = img.at<std::uint8_t>(y, x);
      v = static_cast<std::uint8_t>(std::min(255.0, v + a * (1.0 - r2)));
    }
  }
}

// Bright clutter that one edge of the window cuts (cloud puffs beside the line) leaves
// candidates whose centroids the cut pulls into the window; at full weight they drag the line
// toward them pass after pass (3.6 deg at alpha = 100 here). At the default cut_fit_weight (0.25)
// they barely move it. Printed: the errors both ways.
TEST(FlareDetector, ClutterCutByTheWindowEdgeDoesNotDragTheLine) {
  FlareConfig full_cfg;
  full_cfg.cut_fit_weight = 1.0;
  auto full = make_detector(full_cfg);
  auto def = make_detector();
  int dragged = 0;
  int cases = 0;
  for (double alpha_true : {35.0, 100.0}) {
    for (double side : {-1.0, 1.0}) {
      test::SyntheticScene s;
      s.alpha_rad = deg2rad(alpha_true);
      s.sun_distance_px = 2200;
      s.ghosts = test::ghost_chain();
      s.seed = static_cast<unsigned>(alpha_true + side);
      // Cloud puffs beside the line: smooth domes 40 px in radius, brightest in the middle,
      // centred 50 px to one side, so that the edge of the 120 px window cuts each one.
      cv::Mat img = test::render_scene(s);
      const Eigen::Vector2d d(std::cos(s.alpha_rad), -std::sin(s.alpha_rad));
      const Eigen::Vector2d n(std::sin(s.alpha_rad), std::cos(s.alpha_rad));
      for (double along : {200.0, 330.0, 460.0, 590.0, 720.0, 850.0}) {
        add_dome(img, s.c() + along * d + side * 50.0 * n, 40.0, 90.0);
      }
      const auto sun = test::sun_with_error(s, 0.0);
      auto a = full.detect(img, s.camera(), sun, nullptr);
      auto b = def.detect(img, s.camera(), sun, nullptr);
      ASSERT_TRUE(a.ok() && b.ok());
      ++cases;
      const double e_full = alpha_error_deg(*a, s);
      const double e_def = alpha_error_deg(*b, s);
      std::printf("alpha %.0f side %+.0f: error %.2f deg at full weight, %.2f deg at %.2f\n",
                  alpha_true, side, e_full, e_def, def.config().cut_fit_weight);
      if (e_full > 1.0) ++dragged;
      EXPECT_LT(e_def, 0.5) << "alpha " << alpha_true << " side " << side;
    }
  }
  // The case is real: at full weight the clutter drags the line in most of them.
  EXPECT_GE(dragged, cases / 2);
}

// A yaw error moves the predicted sun image sideways by about the error's angle; with the sun
// near the image centre that turns the predicted line by several times the error. The sun's disk,
// found near the prediction (sun_snap_deg), gives the line back; without the disk, or with the
// snap off, the window about the predicted line is searched as before.
TEST(FlareDetector, ObservedSunDiskCorrectsAYawError) {
  FlareConfig off_cfg;
  off_cfg.sun_snap_deg = 0.0;
  off_cfg.sun_search_range_deg = 0.0;
  auto off = make_detector(off_cfg);
  FlareConfig on_cfg = off_cfg;
  on_cfg.sun_snap_deg = 6.0;
  auto on = make_detector(on_cfg);
  int off_failures = 0;
  int cases = 0;
  for (double alpha_true : {40.0, 125.0}) {
    test::SyntheticScene s;
    s.alpha_rad = deg2rad(alpha_true);
    s.sun_distance_px = 350;    // a 4 deg yaw error (~200 px) turns the line by 20-35 deg
    s.sun_disk_radius_px = 65;  // area 13 300 px^2: above the 10 000 px^2 of a sun disk
    s.ghosts = {{-0.8, 20, 28}, {-1.2, 12, 40}, {-1.6, 9, 45}, {-2.0, 14, 35}, {-2.5, 16, 30}};
    s.seed = static_cast<unsigned>(alpha_true);
    const cv::Mat img = test::render_scene(s);
    const double fx = s.camera().intrinsics().fx;
    for (double yaw_err : {-4.0, 4.0}) {
      ++cases;
      const Eigen::Vector2d predicted =
          s.sun_px() + Eigen::Vector2d(fx * std::tan(deg2rad(yaw_err)), 0.0);
      const auto sun = test::sun_at_pixel(s, predicted);
      const std::string where =
          "alpha " + std::to_string(alpha_true) + " yaw error " + std::to_string(yaw_err);
      auto r = on.detect(img, s.camera(), sun, nullptr);
      ASSERT_TRUE(r.ok());
      EXPECT_TRUE(r->sun_observed) << where;
      ASSERT_TRUE(r->sun_px.has_value());
      EXPECT_LT((*r->sun_px - s.sun_px()).norm(), 3.0) << where;
      EXPECT_TRUE(r->converged) << where;
      EXPECT_LT(alpha_error_deg(*r, s), 0.5) << where;
      EXPECT_GE(r->flares.size(), 4u) << where;
      auto o = off.detect(img, s.camera(), sun, nullptr);
      ASSERT_TRUE(o.ok());
      EXPECT_FALSE(o->sun_observed);
      if (alpha_error_deg(*o, s) > 3.0) ++off_failures;
    }
    // No disk in the image (the sun behind a cloud): the prediction is kept.
    s.sun_disk_radius_px = 0;
    const cv::Mat hidden = test::render_scene(s);
    const auto sun = test::sun_at_pixel(s, s.sun_px() + Eigen::Vector2d(0.07 * fx, 0.0));
    auto r = on.detect(hidden, s.camera(), sun, nullptr);
    ASSERT_TRUE(r.ok());
    EXPECT_FALSE(r->sun_observed);
    EXPECT_NEAR(rad2deg(core::line_angle_diff(r->alpha_initial_rad, sun.line.alpha_rad)), 0.0,
                1e-9);
  }
  std::printf("without the observed sun %d of %d cases ended > 3 deg off\n", off_failures, cases);
  EXPECT_GE(off_failures, cases / 2);
}

// A large faint ghost (here 110 px in radius at 8 grey levels, as the simulator's biggest ones)
// holds the full-resolution box mean inside it; only its rim's pieces, if anything, stand out
// there. The coarse pass finds it whole. A brightness step across the line (the brighter sky
// above a horizon) must not become one: the wide window's edges cut it.
TEST(FlareDetector, CoarsePassFindsALargeFaintGhost) {
  test::SyntheticScene s;
  s.alpha_rad = deg2rad(80.0);
  s.sun_distance_px = 1000.0;
  s.ghosts = {{0.4, 12, 40}, {-0.3, 14, 40}, {-0.7, 110, 8}, {-1.1, 10, 45}};
  cv::Mat img = test::render_scene(s);
  img.rowRange(0, 600) += cv::Scalar(12);  // a brighter band above row 600, across the line
  const Eigen::Vector2d big = s.ghost_px(s.ghosts[2]);
  FlareConfig off_cfg;
  off_cfg.coarse_downsample = 1;
  auto off = make_detector(off_cfg);
  auto on = make_detector();
  const auto sun = test::sun_with_error(s, deg2rad(1.0));
  const auto near_big = [&](const FlareResult& r) {
    for (const auto& f : r.flares) {
      if ((f.centre_px - big).norm() < 15.0 && std::abs(f.radius_px - 110.0) < 25.0) return true;
    }
    return false;
  };
  auto r = on.detect(img, s.camera(), sun, nullptr);
  ASSERT_TRUE(r.ok());
  EXPECT_LT(alpha_error_deg(*r, s), 0.5);
  EXPECT_TRUE(near_big(*r)) << "the large faint ghost at " << big.transpose();
  for (const auto& f : r->flares) {
    const bool at_ghost = std::any_of(s.ghosts.begin(), s.ghosts.end(), [&](const auto& g) {
      return (f.centre_px - s.ghost_px(g)).norm() <= g.radius_px;
    });
    EXPECT_TRUE(at_ghost) << "a flare off every ghost at " << f.centre_px.transpose()
                          << " radius " << f.radius_px;
  }
  auto o = off.detect(img, s.camera(), sun, nullptr);
  ASSERT_TRUE(o.ok());
  EXPECT_FALSE(near_big(*o)) << "found without the coarse pass: the test shows nothing";
}

// Table I's H at 8 MP: a 66 px ghost just under a horizon with bright haze above it. The haze
// raises the threshold's local mean over the ghost's upper part, and the component's centroid
// lies below the ghost's centre; the declared flare is the circle of its rim.
TEST(FlareDetector, AGhostTheHazeCutIsDeclaredWhereItsRimIs) {
  test::SyntheticScene s;
  s.alpha_rad = deg2rad(80.0);
  s.sun_distance_px = 1000.0;
  s.ghosts = {{0.4, 12, 40}, {-0.3, 14, 40}, {-0.5, 66, 25}, {-1.1, 10, 45}};
  cv::Mat img = test::render_scene(s);
  const Eigen::Vector2d big = s.ghost_px(s.ghosts[2]);
  img.rowRange(0, static_cast<int>(big.y()) - 68) += cv::Scalar(80);
  const auto sun = test::sun_with_error(s, deg2rad(0.5));
  const auto declared_at = [&](const FlareResult& r) -> std::optional<Flare> {
    for (const auto& f : r.flares) {
      if ((f.centre_px - big).norm() < 66.0) return f;
    }
    return std::nullopt;
  };
  auto det = make_detector();
  auto r = det.detect(img, s.camera(), sun, nullptr);
  ASSERT_TRUE(r.ok());
  const auto f = declared_at(*r);
  ASSERT_TRUE(f.has_value()) << "no flare at the ghost " << big.transpose();
  EXPECT_LT((f->centre_px - big).norm(), 4.0) << f->centre_px.transpose();
  EXPECT_NEAR(f->radius_px, 66.0, 4.0);
  EXPECT_LT(f->mask_radius_px, 75.0);

  FlareConfig moments_cfg;
  moments_cfg.rim_fit_min_radius_px = 0.0;
  auto moments = make_detector(moments_cfg);
  auto m = moments.detect(img, s.camera(), sun, nullptr);
  ASSERT_TRUE(m.ok());
  const auto g = declared_at(*m);
  ASSERT_TRUE(g.has_value());
  EXPECT_GT((g->centre_px - big).norm(), 15.0) << "the haze cut nothing: the test shows nothing";
}

TEST(FlareDetector, ReportsNotConvergedWithoutCandidates) {
  test::SyntheticScene s;  // no ghosts
  s.width = 1648;
  s.height = 1236;
  s.sun_distance_px = 1000;
  const cv::Mat img = test::render_scene(s);
  auto det = make_detector();
  auto r = det.detect(img, s.camera(), test::sun_with_error(s, deg2rad(2.0)), nullptr);
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r->converged);
  EXPECT_TRUE(r->flares.empty());
  EXPECT_NEAR(rad2deg(core::line_angle_diff(r->alpha_rad, r->alpha_initial_rad)), 0.0, 1e-9);
}

// Table I's M: a faint ghost 5.8 px in radius at 1648 px, ~10 grey levels above noise of
// sigma 3. Thresholded raw, the noise riddles it and the opening removes most of what is left;
// averaged over the small box first (threshold_smooth_px) it is one blob.
TEST(FlareDetector, AFaintSmallGhostIsFoundOnTheSmoothedImage) {
  auto found_in = [](int smooth_px) {
    int found = 0;
    for (unsigned seed = 1; seed <= 20; ++seed) {
      test::SyntheticScene s;
      s.width = 1648;
      s.height = 1236;
      s.sun_distance_px = 1100;
      s.noise_sigma = 3.0;
      s.seed = seed;
      s.ghosts = {{0.31, 5.8, 10.0}, {-0.45, 10, 30}, {0.6, 8, 40}};
      FlareConfig cfg;
      cfg.threshold_smooth_px = smooth_px;
      cfg.declare_unverified = true;
      auto det = FlareDetector::create(cfg);
      EXPECT_TRUE(det.ok());
      auto r =
          det->detect(test::render_scene(s), s.camera(), test::sun_with_error(s, 0.0), nullptr);
      EXPECT_TRUE(r.ok());
      for (const auto& f : r->flares) {
        if ((f.centre_px - s.ghost_px(s.ghosts[0])).norm() < 4.0) {
          ++found;
          break;
        }
      }
    }
    return found;
  };
  EXPECT_GE(found_in(FlareConfig{}.threshold_smooth_px), 18);  // 20 of 20 when written
  EXPECT_LE(found_in(1), 12);                                  // 9 of 20
}

TEST(FlareDetector, RejectsBloomingAndTheSunDisk) {
  test::SyntheticScene s;
  s.alpha_rad = deg2rad(50.0);
  s.sun_distance_px = 900.0;  // sun in the image, upper right
  s.sun_disk_radius_px = 70.0;
  s.ghosts = {{-0.3, 12, 40}, {-0.6, 16, 35}, {-0.9, 10, 45}, {0.45, 14, 40}};
  // Blooming: a large saturated smear across the line, beyond the last ghost on the far side.
  const Eigen::Vector2d bloom = s.c() + 1.2 * (s.c() - s.sun_px());
  const Eigen::Vector2d across(std::sin(s.alpha_rad), std::cos(s.alpha_rad));
  for (double t : {-90.0, -30.0, 30.0, 90.0}) s.blobs.push_back({bloom + t * across, 45.0, 300.0});
  const cv::Mat img = test::render_scene(s);
  auto det = make_detector();
  for (const bool with_meta : {true, false}) {
    auto r = with_meta ? det.detect(img, s.camera(), test::sun_with_error(s, deg2rad(1.5)), nullptr)
                       : det.detect(img, s.camera(), std::nullopt, nullptr);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r->method, with_meta ? FlareMethod::kSun : FlareMethod::kSunInFrame);
    EXPECT_LT(alpha_error_deg(*r, s), 0.5) << "meta " << with_meta;
    for (const auto& f : r->flares) {
      EXPECT_GT((f.centre_px - s.sun_px()).norm(), s.sun_disk_radius_px * 1.6)
          << "a flare declared on the sun disk at " << f.centre_px.transpose();
      EXPECT_GT((f.centre_px - bloom).norm(), 140.0)
          << "a flare declared on the blooming at " << f.centre_px.transpose();
    }
    EXPECT_EQ(r->flares.size(), s.ghosts.size()) << "meta " << with_meta;
    ASSERT_TRUE(r->sun_px.has_value());
    EXPECT_LT((*r->sun_px - s.sun_px()).norm(), with_meta ? 40.0 : 5.0);
    EXPECT_GT(r->sun_radius_px, 0.5 * s.sun_disk_radius_px);
  }
}

// At half and at full 8 MP resolution (the global candidates at 1/2 and at 1/4 of them).
// The paper's image-only search (image_needs_light_source off): the line of a chain whose sun
// lies outside the frame.
TEST(FlareDetector, FallbackFindsTheLineWithoutMeta) {
  FlareConfig cfg;
  cfg.image_needs_light_source = false;
  auto det = make_detector(cfg);
  for (double alpha_true : {8.0, 47.0, 92.0, 133.0, 171.0, 64.0}) {
    const double scale = alpha_true == 64.0 ? 2.0 : 1.0;  // the last one at 3296 x 2472
    test::SyntheticScene s;
    s.width = static_cast<int>(1648 * scale);
    s.height = static_cast<int>(1236 * scale);
    s.alpha_rad = deg2rad(alpha_true);
    s.sun_distance_px = 1300 * scale;  // outside the frame: no sun blob
    s.ghosts = test::ghost_chain(0.6 * scale);
    s.seed = 7 + static_cast<unsigned>(alpha_true);
    // Two isolated bright spots off the line (e.g. a lit roof): they must not win the sweep.
    s.blobs.push_back({s.c() + scale * Eigen::Vector2d(-500, 400), 7 * scale, 45});
    s.blobs.push_back({s.c() + scale * Eigen::Vector2d(450, 420), 6 * scale, 45});
    const cv::Mat img = test::render_scene(s);
    auto r = det.detect(img, s.camera(), std::nullopt, nullptr);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r->method, FlareMethod::kImage);
    EXPECT_TRUE(r->converged);
    EXPECT_LT(alpha_error_deg(*r, s), 0.5) << "alpha " << alpha_true;
    EXPECT_FALSE(r->sun_px.has_value());
  }
}

// By default, without meta and without the sun's disk in the frame, nothing is searched: a
// chain of bright spots through the centre is no evidence of ghosts without a light source (on
// real frames it was an aircraft's lights and the texture of its fuselage).
TEST(FlareDetector, WithoutMetaAFrameWithoutTheSunDeclaresNoFlare) {
  auto det = make_detector();
  test::SyntheticScene s;
  s.alpha_rad = deg2rad(47.0);
  s.sun_distance_px = 1300;
  s.ghosts = test::ghost_chain(0.6);
  auto r = det.detect(test::render_scene(s), s.camera(), std::nullopt, nullptr);
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r->searched);
  EXPECT_TRUE(r->no_light_source);
  EXPECT_TRUE(r->flares.empty());
  EXPECT_TRUE(r->mask.discs.empty());
  // The same chain with the sun's disk in the frame is searched and declared.
  s.sun_distance_px = 500;
  s.sun_disk_radius_px = 90;
  auto with_sun = det.detect(test::render_scene(s), s.camera(), std::nullopt, nullptr);
  ASSERT_TRUE(with_sun.ok());
  EXPECT_TRUE(with_sun->searched);
  EXPECT_FALSE(with_sun->no_light_source);
  EXPECT_EQ(with_sun->method, FlareMethod::kSunInFrame);
  EXPECT_FALSE(with_sun->flares.empty());
}

TEST(FlareDetector, ProcessesOnlyTheWindowOnTheSunPath) {
  // A bright ghost far outside the window changes nothing on the sun path.
  test::SyntheticScene s;
  s.width = 1648;
  s.height = 1236;
  s.sun_distance_px = 1000;
  s.ghosts = test::ghost_chain(0.6);
  const cv::Mat a = test::render_scene(s);
  s.blobs.push_back(
      {s.c() + 400.0 * Eigen::Vector2d(std::sin(s.alpha_rad), std::cos(s.alpha_rad)), 10, 80});
  const cv::Mat b = test::render_scene(s);
  auto det = make_detector();
  auto ra = det.detect(a, s.camera(), test::sun_with_error(s, 0.0), nullptr);
  auto rb = det.detect(b, s.camera(), test::sun_with_error(s, 0.0), nullptr);
  ASSERT_TRUE(ra.ok() && rb.ok());
  EXPECT_DOUBLE_EQ(ra->alpha_rad, rb->alpha_rad);
  EXPECT_EQ(ra->candidates.size(), rb->candidates.size());
}

}  // namespace
}  // namespace aotrack::flare
