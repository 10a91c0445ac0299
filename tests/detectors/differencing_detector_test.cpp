// The differencing detector on frame pairs of a rotating camera: moving intruders against sky
// and terrain, terrain parallax, lens flares with and without the flare fill, detection rate
// against range. Its registration has its own test (frame_registration_test.cpp).
#include "detectors/differencing_detector.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <optional>

#include "detectors/infinite_homography.h"
#include "tests/detectors/rotating_scene.h"

namespace aotrack::detectors {
namespace {

using test::RotatingScene;
using test::SceneSpec;

bool found(const std::vector<core::Detection>& dets, cv::Point2d p, double radius) {
  for (const auto& d : dets) {
    if (std::hypot(d.centroid_px.x() - p.x, d.centroid_px.y() - p.y) <= radius) return true;
  }
  return false;
}

int count_far_from(const std::vector<core::Detection>& dets, const std::vector<cv::Point2d>& ps,
                   double radius) {
  int n = 0;
  for (const auto& d : dets) {
    bool near = false;
    for (const auto& p : ps) {
      near = near || std::hypot(d.centroid_px.x() - p.x, d.centroid_px.y() - p.y) <= radius;
    }
    if (!near) ++n;
  }
  return n;
}

// Rotation between the frames (0.1 s at a few deg/s) and an IMU error on top of it.
const Eigen::Matrix3d kTrueR = test::small_rotation(0.004, -0.006, 0.003);
const Eigen::Matrix3d kImuError = test::small_rotation(0.0012, 0.0015, 0.0004);

struct PairResult {
  std::vector<core::Detection> dets;
  DifferencingReport report;
};

// A pair with intruders moving between the frames; returns the detections on the second frame.
PairResult run_pair(const RotatingScene& scene, double parallax_px,
                    const std::vector<cv::Point2d>& intruders_prev,
                    const std::vector<cv::Point2d>& intruders_cur, double span_px,
                    double contrast_dn, const DifferencingParams& p, unsigned seed,
                    const Eigen::Matrix3d& imu_error = kImuError, cv::Mat* cur_flare_mask = nullptr,
                    cv::Mat* prev_flare_mask = nullptr, bool draw_flares = false) {
  cv::Mat a, b, sky_a, sky_b;
  scene.view(Eigen::Matrix3d::Identity(), 0.0, a, sky_a);
  scene.view(kTrueR, parallax_px, b, sky_b);
  auto draw = [&](cv::Mat& img, const std::vector<cv::Point2d>& ps) {
    for (const auto& q : ps) {
      const double bg = img.at<float>(static_cast<int>(q.y), static_cast<int>(q.x));
      test::draw_aircraft(img, q, span_px, bg - contrast_dn, 0.4);
    }
  };
  draw(a, intruders_prev);
  draw(b, intruders_cur);
  if (draw_flares) {
    // Ghosts fixed to the lens: the chain turns with the roll between the frames.
    const std::vector<double> along = {-180, -110, -50, 70, 140};
    const auto ga = test::draw_flare_chain(a, 0.8, along, 6.0, 45.0);
    const auto gb = test::draw_flare_chain(b, 0.8 + 0.03, along, 6.5, 55.0);
    if (cur_flare_mask != nullptr && prev_flare_mask != nullptr) {
      *prev_flare_mask = cv::Mat::zeros(a.size(), CV_8UC1);
      *cur_flare_mask = cv::Mat::zeros(b.size(), CV_8UC1);
      for (const auto& g : ga) cv::circle(*prev_flare_mask, g, 14, cv::Scalar(255), -1);
      for (const auto& g : gb) cv::circle(*cur_flare_mask, g, 14, cv::Scalar(255), -1);
    }
  }
  DiffFrame prev{test::finish_frame(a, scene.spec.noise_sigma_dn, seed), cv::Mat(), cv::Mat(), 1};
  DiffFrame cur{test::finish_frame(b, scene.spec.noise_sigma_dn, seed + 1), cv::Mat(),
                scene.spec.terrain ? sky_b : cv::Mat(), 2};
  if (cur_flare_mask != nullptr && prev_flare_mask != nullptr && !cur_flare_mask->empty()) {
    prev.flare_mask = *prev_flare_mask;
    cur.flare_mask = *cur_flare_mask;
  }
  const DifferencingDetector det{p};
  DifferencingState st;
  PairResult out;
  auto r = det.detect(cur, prev, scene.camera, imu_error * kTrueR, st, out.dets);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  if (r.ok()) out.report = *r;
  return out;
}

TEST(DifferencingDetector, FindsMovingIntrudersAgainstSkyAndTerrainWithParallax) {
  SceneSpec s;
  s.clouds = true;
  s.terrain = true;
  s.seed = 8;
  const RotatingScene scene(s);
  // Two in the sky, two against the ground; they move 6 px between the frames.
  const std::vector<cv::Point2d> cur = {{150, 100}, {470, 160}, {200, 380}, {500, 420}};
  std::vector<cv::Point2d> prev;
  const Eigen::Matrix3d H = infinite_homography(scene.camera, kTrueR);
  for (const auto& c : cur) {
    // The previous position, in previous-frame pixels, 6 px away along +x in the current frame.
    const Eigen::Vector2d q = apply_homography(H.inverse(), {c.x - 6.0, c.y});
    prev.emplace_back(q.x(), q.y());
  }
  const PairResult r = run_pair(scene, 1.0, prev, cur, 5.0, 45.0, DifferencingParams{}, 31);
  std::printf("sky+terrain, parallax 1 px: %zu detections, %d false; clutter tiles %d; %s\n",
              r.dets.size(), count_far_from(r.dets, cur, 5.0), r.report.counts.clutter_tiles,
              r.report.registration.method.c_str());
  for (const auto& c : cur) EXPECT_TRUE(found(r.dets, c, 5.0)) << c;
  EXPECT_LE(count_far_from(r.dets, cur, 5.0), 2);
  for (const auto& d : r.dets) {
    if (found({d}, cur[0], 5.0)) {
      EXPECT_EQ(d.detector, core::DetectorId::kDifferencing);
      EXPECT_EQ(d.polarity, core::Polarity::kDark);
    }
  }
}

TEST(DifferencingDetector, TerrainParallaxDoesNotFloodTheDetections) {
  SceneSpec s;
  s.terrain = true;
  s.terrain_texture_dn = 40;
  s.seed = 12;
  const RotatingScene scene(s);
  // Three intruders against the ground, moving 8 px between the frames.
  const std::vector<cv::Point2d> cur = {{120, 360}, {330, 410}, {540, 370}};
  std::vector<cv::Point2d> prev;
  const Eigen::Matrix3d H = infinite_homography(scene.camera, kTrueR);
  for (const auto& c : cur) {
    const Eigen::Vector2d q = apply_homography(H.inverse(), {c.x, c.y - 8.0});
    prev.emplace_back(q.x(), q.y());
  }
  std::map<double, int> false_tol1;
  std::map<double, int> found_tol1;
  for (double parallax : {0.0, 1.0, 2.0, 4.0}) {
    DifferencingParams tol0;
    tol0.tolerance_px = 0;
    const PairResult r1 = run_pair(scene, parallax, prev, cur, 6.0, 45.0, DifferencingParams{}, 40);
    const PairResult r0 = run_pair(scene, parallax, prev, cur, 6.0, 45.0, tol0, 40);
    int f1 = 0;
    int f0 = 0;
    for (const auto& c : cur) {
      f1 += found(r1.dets, c, 5.0) ? 1 : 0;
      f0 += found(r0.dets, c, 5.0) ? 1 : 0;
    }
    false_tol1[parallax] = count_far_from(r1.dets, cur, 5.0);
    found_tol1[parallax] = f1;
    std::printf(
        "parallax %.0f px: tolerance 1 px: %d/3 intruders, %d false; tolerance 0: %d/3, "
        "%d false\n",
        parallax, f1, false_tol1[parallax], f0, count_far_from(r0.dets, cur, 5.0));
  }
  // No flood at any parallax; the price is sensitivity against strongly textured ground as the
  // parallax grows beyond the tolerance (the thresholds rise with the difference noise).
  for (const auto& [parallax, n] : false_tol1) EXPECT_LE(n, 2) << "parallax " << parallax;
  EXPECT_EQ(found_tol1[0.0], 3);
  EXPECT_GE(found_tol1[1.0], 2);
}

// The flare tests' scene: one intruder that moved 8 px against the background between frames.
struct FlareScene {
  RotatingScene scene{[] {
    SceneSpec s;
    s.seed = 14;
    return s;
  }()};
  std::vector<cv::Point2d> cur = {{560, 80}};
  std::vector<cv::Point2d> prev = [this] {
    const Eigen::Matrix3d H = infinite_homography(scene.camera, kTrueR);
    const Eigen::Vector2d q = apply_homography(H.inverse(), {cur[0].x - 8.0, cur[0].y});
    return std::vector<cv::Point2d>{{q.x(), q.y()}};
  }();
};

TEST(DifferencingDetector, FlareFillRemovesFlaresThatMoveWithTheAttitude) {
  const FlareScene f;
  const RotatingScene& scene = f.scene;
  const std::vector<cv::Point2d>& cur = f.cur;
  const std::vector<cv::Point2d>& prev = f.prev;
  cv::Mat cur_mask;
  cv::Mat prev_mask;
  const PairResult off = run_pair(scene, 0, prev, cur, 5, 40, DifferencingParams{}, 50, kImuError,
                                  nullptr, nullptr, true);
  const PairResult on = run_pair(scene, 0, prev, cur, 5, 40, DifferencingParams{}, 50, kImuError,
                                 &cur_mask, &prev_mask, true);
  const int false_off = count_far_from(off.dets, cur, 5.0);
  const int false_on = count_far_from(on.dets, cur, 5.0);
  std::printf("flares: %d false detections without the flare fill, %d with it (filled %.2f %%)\n",
              false_off, false_on, 100.0 * on.report.flare_filled_fraction);
  EXPECT_GE(false_off, 3);
  EXPECT_EQ(false_on, 0);
  EXPECT_TRUE(found(off.dets, cur[0], 5.0));
  EXPECT_TRUE(found(on.dets, cur[0], 5.0));
  EXPECT_GT(on.report.flare_filled_fraction, 0.0);
}

// The flare mask removes what lies under it and changes nothing else: the registration sees the
// same pixels with it as without it, so an intruder far from the flares is detected exactly as
// without the filter (Table I's M at 8 MP lost three marginal detections to the registration's
// shift when it left the masks' pixels out).
TEST(DifferencingDetector, TheFlareMaskChangesNothingAwayFromItsFlares) {
  const FlareScene f;
  const RotatingScene& scene = f.scene;
  const std::vector<cv::Point2d>& cur = f.cur;
  const std::vector<cv::Point2d>& prev = f.prev;
  const auto run = [&](bool with_masks, bool register_outside) {
    DifferencingParams p;
    p.register_outside_flares = register_outside;
    cv::Mat cur_mask;
    cv::Mat prev_mask;
    return run_pair(scene, 0, prev, cur, 5, 40, p, 50, kImuError, with_masks ? &cur_mask : nullptr,
                    with_masks ? &prev_mask : nullptr, true);
  };
  const PairResult off = run(false, false);
  const PairResult on = run(true, false);
  ASSERT_GT(on.report.flare_filled_fraction, 0.0);
  EXPECT_EQ(on.report.registration.H, off.report.registration.H);
  const auto at_intruder = [&](const PairResult& r) -> std::optional<core::Detection> {
    for (const auto& d : r.dets) {
      if ((d.centroid_px - Eigen::Vector2d(cur[0].x, cur[0].y)).norm() <= 5.0) return d;
    }
    return std::nullopt;
  };
  const auto d_off = at_intruder(off);
  const auto d_on = at_intruder(on);
  ASSERT_TRUE(d_off.has_value());
  ASSERT_TRUE(d_on.has_value());
  EXPECT_EQ(d_on->centroid_px, d_off->centroid_px);
  EXPECT_EQ(d_on->score, d_off->score);
  // Leaving the masks' pixels out of the registration moves it.
  const PairResult outside = run(true, true);
  EXPECT_NE(outside.report.registration.H, off.report.registration.H);
}

TEST(DifferencingDetector, DetectionRateAgainstRangeForACrossingIntruder) {
  SceneSpec s;
  s.clouds = true;
  s.seed = 60;
  const RotatingScene scene(s);
  const Eigen::Matrix3d H = infinite_homography(scene.camera, kTrueR);
  std::map<double, double> rate;
  int false_total = 0;
  int frames = 0;
  for (double range : {1000.0, 2000.0, 3000.0, 4000.0, 6000.0, 8000.0}) {
    // A crossing at 60 m/s seen 0.1 s apart: 6 m of motion, in pixels at this range.
    const double motion_px = 6.0 / (range * 0.48e-3);
    int hits = 0;
    int total = 0;
    for (unsigned f = 0; f < 3; ++f) {
      std::vector<cv::Point2d> cur;
      std::vector<cv::Point2d> prev;
      cv::RNG rng(f + static_cast<unsigned>(range));
      for (int i = 0; i < 6; ++i) {
        const cv::Point2d c(70 + 100 * i + rng.uniform(-10.0, 10.0), rng.uniform(60.0, 420.0));
        const Eigen::Vector2d q = apply_homography(H.inverse(), {c.x - motion_px, c.y});
        cur.push_back(c);
        prev.emplace_back(q.x(), q.y());
      }
      const PairResult r = run_pair(scene, 0, prev, cur, test::span_px_at(range),
                                    test::contrast_at(range, 60.0), DifferencingParams{}, 200 + f);
      const double radius = std::max(4.0, 0.6 * test::span_px_at(range));
      for (const auto& c : cur) {
        hits += found(r.dets, c, radius) ? 1 : 0;
        ++total;
      }
      false_total += count_far_from(r.dets, cur, radius);
      ++frames;
    }
    rate[range] = static_cast<double>(hits) / total;
    std::printf("range %6.0f m  span %5.1f px  motion %4.1f px  detected %5.1f %%\n", range,
                test::span_px_at(range), motion_px, 100.0 * rate[range]);
  }
  std::printf("false detections per frame (cloud scene, differencing): %.2f\n",
              static_cast<double>(false_total) / frames);
  EXPECT_GE(rate[2000.0], 0.9);
  EXPECT_GE(rate[3000.0], 0.8);
  EXPECT_LE(static_cast<double>(false_total) / frames, 1.0);
}

TEST(DifferencingDetector, FusedMinMaxDifferenceEqualsTheOpenCvOperations) {
  cv::RNG rng(3);
  cv::Mat cur(97, 131, CV_8UC1);
  cv::Mat prev(97, 131, CV_8UC1);
  rng.fill(cur, cv::RNG::UNIFORM, 0, 256);
  rng.fill(prev, cv::RNG::UNIFORM, 0, 256);
  cv::Mat valid(97, 131, CV_8UC1, cv::Scalar(255));
  valid(cv::Rect(10, 20, 30, 15)).setTo(0);
  for (int r : {0, 1, 2}) {
    cv::Mat ad, br, dk, rs;
    ad.create(cur.size(), CV_8UC1);
    br.create(cur.size(), CV_8UC1);
    dk.create(cur.size(), CV_8UC1);
    rs.create(cur.size(), CV_8UC1);
    std::vector<std::uint8_t> rows;
    min_max_difference(cur, prev, valid, r, 0, 50, true, true, ad, br, dk, rs, rows);
    min_max_difference(cur, prev, valid, r, 50, 97, true, true, ad, br, dk, rs, rows);
    const cv::Mat k = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * r + 1, 2 * r + 1));
    cv::Mat mx, mn, ref_ad, ref_br, ref_dk, ref_rs;
    cv::dilate(prev, mx, k);
    cv::erode(prev, mn, k);
    cv::absdiff(cur, prev, ref_ad);
    cv::subtract(cur, mx, ref_br);
    cv::subtract(mn, cur, ref_dk);
    ref_br.setTo(0, valid == 0);
    ref_dk.setTo(0, valid == 0);
    cv::max(ref_br, ref_dk, ref_rs);
    EXPECT_EQ(cv::norm(ad, ref_ad, cv::NORM_INF), 0) << r;
    EXPECT_EQ(cv::norm(br, ref_br, cv::NORM_INF), 0) << r;
    EXPECT_EQ(cv::norm(dk, ref_dk, cv::NORM_INF), 0) << r;
    EXPECT_EQ(cv::norm(rs, ref_rs, cv::NORM_INF), 0) << r;
  }
}

TEST(DifferencingDetector, RejectsMismatchedFrames) {
  const DifferencingDetector det{DifferencingParams{}};
  DifferencingState st;
  std::vector<core::Detection> dets;
  const core::CameraModel cam = test::aot_like_camera(64, 48);
  DiffFrame a{cv::Mat(48, 64, CV_8UC1, cv::Scalar(10)), cv::Mat(), cv::Mat(), 1};
  DiffFrame b{cv::Mat(40, 64, CV_8UC1, cv::Scalar(10)), cv::Mat(), cv::Mat(), 2};
  auto r = det.detect(a, b, cam, Eigen::Matrix3d::Identity(), st, dets);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("previous image"), std::string::npos);
  DifferencingParams bad;
  bad.tolerance_px = 9;
  bad.registration.fine_width_px = 8;
  EXPECT_EQ(bad.validate().size(), 2u);
}

}  // namespace
}  // namespace aotrack::detectors
