// The morphological sky detector on drawn frames: detection rate against range, false detections
// in cloud, terrain and flare scenes (with and without the flare mask), strip invariance, buffer
// reuse and input errors.
#include "detectors/morphological_detector.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <map>

#include "tests/detectors/synthetic_scene.h"

namespace aotrack::detectors {
namespace {

using test::SceneSpec;

core::CameraModel camera_for(int w, int h) {
  // 0.48 mrad per pixel, as the AOT camera.
  const double fx = 1.0 / 0.48e-3;
  core::Intrinsics k;
  k.width = w;
  k.height = h;
  k.fx = k.fy = fx;
  k.cx = 0.5 * (w - 1);
  k.cy = 0.5 * (h - 1);
  return core::CameraModel(k, Eigen::Matrix3d::Identity());
}

// Whether some detection lies within `radius` px of `p`.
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

TEST(MorphologicalDetector, DetectionRateAgainstRangeAndFalseDetectionsInClearSky) {
  const MorphologicalDetector det{MorphologicalParams{}};
  MorphologicalState st;
  const std::vector<double> ranges = {1000, 2000, 3000, 4000, 5000, 6000, 8000, 10000};
  std::map<double, double> rate;
  int false_total = 0;
  int frames = 0;
  for (double range : ranges) {
    int hits = 0;
    int total = 0;
    for (unsigned f = 0; f < 8; ++f) {
      SceneSpec s;
      s.seed = 100 + f + static_cast<unsigned>(range);
      cv::Mat img;
      cv::Mat sky;
      test::draw_background(s, img, sky);
      cv::RNG rng(s.seed);
      std::vector<cv::Point2d> truth;
      for (int gy = 0; gy < 2; ++gy) {
        for (int gx = 0; gx < 4; ++gx) {
          const cv::Point2d p(80 + gx * 160 + rng.uniform(-20.0, 20.0),
                              120 + gy * 240 + rng.uniform(-20.0, 20.0));
          const double bg = img.at<float>(static_cast<int>(p.y), static_cast<int>(p.x));
          test::draw_aircraft(img, p, test::span_px_at(range), bg - test::contrast_at(range, 60.0),
                              rng.uniform(0.0, 3.14));
          truth.push_back(p);
        }
      }
      const cv::Mat frame = test::finish_frame(img, s.noise_sigma_dn, s.seed);
      std::vector<core::Detection> dets;
      const core::CameraModel cam = camera_for(frame.cols, frame.rows);
      ASSERT_TRUE(det.detect(frame, cv::Mat(), cv::Mat(), cam, st, dets).ok());
      const double radius = std::max(4.0, 0.6 * test::span_px_at(range));
      for (const auto& p : truth) {
        hits += found(dets, p, radius) ? 1 : 0;
        ++total;
      }
      false_total += count_far_from(dets, truth, radius);
      ++frames;
    }
    rate[range] = static_cast<double>(hits) / total;
    std::printf("range %6.0f m  span %5.1f px  contrast %4.1f DN  detected %5.1f %%\n", range,
                test::span_px_at(range), test::contrast_at(range, 60.0), 100.0 * rate[range]);
  }
  std::printf("false detections per frame (clear sky): %.3f\n",
              static_cast<double>(false_total) / frames);
  for (double r : {2000.0, 3000.0, 4000.0}) EXPECT_GE(rate[r], 0.95) << r;
  // At 1 km the aircraft (21 px) is larger than the element's lines in both directions at
  // some headings; the line pair then sees only its parts (the differencing detector is meant
  // for it at that size).
  EXPECT_GE(rate[1000], 0.85);
  EXPECT_LE(static_cast<double>(false_total) / frames, 0.25);
  // The rate falls with range: far targets are smaller than a pixel and fade into the haze.
  EXPECT_LT(rate[10000], rate[2000]);
}

TEST(MorphologicalDetector, CloudEdgesGiveFewFalseDetections) {
  const MorphologicalDetector det{MorphologicalParams{}};
  MorphologicalState st;
  int false_total = 0;
  const int frames = 8;
  for (int f = 0; f < frames; ++f) {
    SceneSpec s;
    s.clouds = true;
    s.seed = 500 + static_cast<unsigned>(f);
    cv::Mat img;
    cv::Mat sky;
    test::draw_background(s, img, sky);
    const cv::Mat frame = test::finish_frame(img, s.noise_sigma_dn, s.seed);
    std::vector<core::Detection> dets;
    ASSERT_TRUE(det.detect(frame, cv::Mat(), cv::Mat(), camera_for(s.width, s.height), st, dets)
                    .ok());
    false_total += static_cast<int>(dets.size());
  }
  std::printf("false detections per frame (cloud scene): %.3f\n",
              static_cast<double>(false_total) / frames);
  // Small cloudlets next to the clouds remain (they are blobs of the element's size); the
  // clutter ring removes the protrusions and edge fragments.
  EXPECT_LE(static_cast<double>(false_total) / frames, 4.0);
}

// Thin horizontal cloud strips (bright, soft-edged, wavy) with sky gaps between them, and
// distant aircraft in the gaps. The strips and the gaps are thinner than the element, so a
// rectangle's top-hats respond along them; the line pair does not, and the isolation test
// drops what is left of the strips' ends and wisps.
void draw_strips(cv::Mat& img, cv::RNG& rng, std::vector<int>& gap_rows) {
  int y = 30;
  while (y < img.rows - 40) {
    const double thick = rng.uniform(5.0, 13.0);
    const double bright = rng.uniform(50.0, 90.0);
    const int x0 = rng.uniform(-100, 200);
    const int x1 = rng.uniform(img.cols - 200, img.cols + 100);
    const double wave = rng.uniform(0.01, 0.03);
    for (int x = std::max(0, x0); x < std::min(img.cols, x1); ++x) {
      const double c = y + 3.0 * std::sin(wave * x);
      const double t = thick * (0.7 + 0.3 * std::sin(0.013 * x + y));
      for (int yy = static_cast<int>(c - t); yy <= static_cast<int>(c + t); ++yy) {
        if (yy < 0 || yy >= img.rows) continue;
        const double a = std::max(0.0, 1.0 - std::abs(yy - c) / t);
        img.at<float>(yy, x) += static_cast<float>(bright * std::min(1.0, 2.0 * a));
      }
    }
    // Alternately a narrow gap (narrower than the element) and a wide one with an aircraft.
    const bool wide = gap_rows.size() % 2 == 0;
    const int gap = wide ? rng.uniform(22, 34) : rng.uniform(5, 11);
    gap_rows.push_back(wide ? y + static_cast<int>(thick) + gap / 2 : -1);
    y += static_cast<int>(2 * thick) + gap;
  }
}

TEST(MorphologicalDetector, AircraftBetweenThinCloudStripsAreDetected) {
  MorphologicalParams rect_params;
  rect_params.close_element = rect_params.open_element = {ElementShape::kRect, 15, 15};
  int hits = 0;
  int hits_rect = 0;
  int total = 0;
  int false_total = 0;
  const int frames = 6;
  for (int f = 0; f < frames; ++f) {
    SceneSpec s;
    s.seed = 900 + static_cast<unsigned>(f);
    cv::Mat img;
    cv::Mat sky;
    test::draw_background(s, img, sky);
    cv::RNG rng(s.seed);
    std::vector<int> gaps;
    draw_strips(img, rng, gaps);
    std::vector<cv::Point2d> truth;
    for (const int row : gaps) {
      if (row < 0) continue;
      const cv::Point2d p(rng.uniform(60.0, s.width - 60.0), row);
      const double range = rng.uniform(1500.0, 3000.0);
      const double bg = img.at<float>(static_cast<int>(p.y), static_cast<int>(p.x));
      test::draw_aircraft(img, p, test::span_px_at(range), bg - test::contrast_at(range, 60.0),
                          rng.uniform(-0.3, 0.3));
      truth.push_back(p);
    }
    const cv::Mat frame = test::finish_frame(img, s.noise_sigma_dn, s.seed);
    const core::CameraModel cam = camera_for(frame.cols, frame.rows);
    MorphologicalState st;
    std::vector<core::Detection> dets;
    std::vector<core::Detection> dets_rect;
    ASSERT_TRUE(MorphologicalDetector{MorphologicalParams{}}
                    .detect(frame, cv::Mat(), cv::Mat(), cam, st, dets)
                    .ok());
    ASSERT_TRUE(MorphologicalDetector{rect_params}
                    .detect(frame, cv::Mat(), cv::Mat(), cam, st, dets_rect)
                    .ok());
    for (const auto& p : truth) {
      hits += found(dets, p, 5.0) ? 1 : 0;
      hits_rect += found(dets_rect, p, 5.0) ? 1 : 0;
      ++total;
    }
    false_total += count_far_from(dets, truth, 5.0);
  }
  std::printf("between strips: detected %d of %d (rectangle element: %d); false per frame %.2f\n",
              hits, total, hits_rect, static_cast<double>(false_total) / frames);
  EXPECT_GE(hits, 0.9 * total);
  EXPECT_LE(static_cast<double>(false_total) / frames, 1.0);
}

TEST(MorphologicalDetector, SearchesOnlyTheSkyAboveTexturedTerrain) {
  const MorphologicalDetector det{MorphologicalParams{}};
  MorphologicalState st;
  SceneSpec s;
  s.terrain = true;
  s.seed = 77;
  cv::Mat img;
  cv::Mat sky;
  test::draw_background(s, img, sky);
  // Ground clutter: small bright and dark features (roofs, cars, trees) on the terrain.
  cv::RNG rng(5);
  for (int i = 0; i < 40; ++i) {
    const cv::Point2d p(rng.uniform(20.0, 620.0), rng.uniform(330.0, 460.0));
    if (p.y < test::horizon_at(s, p.x) + 10) continue;
    test::draw_aircraft(img, p, rng.uniform(3.0, 7.0), rng.uniform(0, 2) == 0 ? 10.0 : 160.0);
  }
  const cv::Point2d target(400, 120);
  test::draw_aircraft(img, target, 6.0, 120.0);
  const cv::Mat frame = test::finish_frame(img, s.noise_sigma_dn, s.seed);
  const core::CameraModel cam = camera_for(s.width, s.height);

  std::vector<core::Detection> without_mask;
  ASSERT_TRUE(det.detect(frame, cv::Mat(), cv::Mat(), cam, st, without_mask).ok());
  std::vector<core::Detection> with_mask;
  auto rep = det.detect(frame, sky, cv::Mat(), cam, st, with_mask);
  ASSERT_TRUE(rep.ok());
  std::printf("terrain scene: %zu detections without the sky mask, %zu with it\n",
              without_mask.size(), with_mask.size());
  EXPECT_GT(without_mask.size(), 10u) << "the ground clutter should respond when searched";
  EXPECT_TRUE(found(with_mask, target, 4.0));
  EXPECT_EQ(count_far_from(with_mask, {target}, 4.0), 0);
  for (const auto& d : with_mask) {
    EXPECT_LT(d.centroid_px.y(), test::horizon_at(s, d.centroid_px.x()));
  }
  EXPECT_NEAR(rep->sky_fraction, cv::countNonZero(sky) / static_cast<double>(sky.total()), 0.05);
  // The searched pixels: the sky eroded by the margin (computed on the boundary band only) and
  // the frame's edge band, exactly.
  const MorphologicalParams p;
  cv::Mat expect;
  const int m = 2 * p.sky_margin_px + 1;
  cv::erode(sky, expect, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(m, m)));
  const int e = p.open_element.width_px / 2;
  expect.colRange(0, e).setTo(0);
  expect.colRange(expect.cols - e, expect.cols).setTo(0);
  expect.rowRange(0, e).setTo(0);
  expect.rowRange(expect.rows - e, expect.rows).setTo(0);
  EXPECT_EQ(cv::norm(st.valid, expect, cv::NORM_INF), 0);
}

TEST(MorphologicalDetector, FlareMaskRemovesFlareDetectionsAndKeepsTheAircraft) {
  const MorphologicalDetector det{MorphologicalParams{}};
  MorphologicalState st;
  SceneSpec s;
  s.seed = 9;
  cv::Mat img;
  cv::Mat sky;
  test::draw_background(s, img, sky);
  const auto ghosts =
      test::draw_flare_chain(img, 0.7, {-200, -120, -60, 60, 110, 170}, 5.0, 40.0);
  const cv::Point2d target(520, 400);
  test::draw_aircraft(img, target, 5.0, 110.0);
  const cv::Mat frame = test::finish_frame(img, s.noise_sigma_dn, s.seed);
  cv::Mat flare_mask = cv::Mat::zeros(frame.size(), CV_8UC1);
  for (const auto& g : ghosts) cv::circle(flare_mask, g, 14, cv::Scalar(255), -1);
  const core::CameraModel cam = camera_for(s.width, s.height);

  std::vector<core::Detection> off;
  ASSERT_TRUE(det.detect(frame, cv::Mat(), cv::Mat(), cam, st, off).ok());
  std::vector<core::Detection> on;
  ASSERT_TRUE(det.detect(frame, cv::Mat(), flare_mask, cam, st, on).ok());
  int flares_off = 0;
  int flares_on = 0;
  for (const auto& g : ghosts) {
    flares_off += found(off, g, 8.0) ? 1 : 0;
    flares_on += found(on, g, 8.0) ? 1 : 0;
  }
  std::printf("flare scene: %d of %zu ghosts detected without the mask, %d with it\n", flares_off,
              ghosts.size(), flares_on);
  EXPECT_GE(flares_off, static_cast<int>(ghosts.size()) - 1);
  EXPECT_EQ(flares_on, 0);
  EXPECT_TRUE(found(off, target, 4.0));
  EXPECT_TRUE(found(on, target, 4.0));
  for (const auto& d : off) {
    if (found({d}, target, 4.0)) {
      EXPECT_EQ(d.polarity, core::Polarity::kDark);
    }
  }
}

TEST(MorphologicalDetector, SameDetectionsForAnyStripCountAndBuffersAreReused) {
  SceneSpec s;
  s.clouds = true;
  s.seed = 31;
  cv::Mat img;
  cv::Mat sky;
  test::draw_background(s, img, sky);
  for (int i = 0; i < 5; ++i) test::draw_aircraft(img, {100.0 + 100 * i, 200.0 + 7 * i}, 4.0, 100);
  const cv::Mat frame = test::finish_frame(img, s.noise_sigma_dn, s.seed);
  const core::CameraModel cam = camera_for(s.width, s.height);
  std::vector<std::vector<core::Detection>> results;
  for (int strips : {1, 3, 16}) {
    MorphologicalParams p;
    p.strips = strips;
    const MorphologicalDetector det{p};
    MorphologicalState st;
    std::vector<core::Detection> d;
    ASSERT_TRUE(det.detect(frame, cv::Mat(), cv::Mat(), cam, st, d).ok());
    results.push_back(d);
    // Second call: same buffers (no reallocation in the steady state), same output.
    const uchar* black = st.black.data;
    const uchar* white = st.white.data;
    std::vector<core::Detection> d2;
    ASSERT_TRUE(det.detect(frame, cv::Mat(), cv::Mat(), cam, st, d2).ok());
    EXPECT_EQ(st.black.data, black);
    EXPECT_EQ(st.white.data, white);
    ASSERT_EQ(d2.size(), d.size());
  }
  ASSERT_GE(results[0].size(), 5u);
  for (std::size_t k = 1; k < results.size(); ++k) {
    ASSERT_EQ(results[k].size(), results[0].size());
    for (std::size_t i = 0; i < results[0].size(); ++i) {
      EXPECT_EQ(results[k][i].centroid_px, results[0][i].centroid_px);
      EXPECT_EQ(results[k][i].score, results[0][i].score);
    }
  }
}

TEST(MorphologicalDetector, DetectionFieldsAreConsistent) {
  SceneSpec s;
  s.seed = 5;
  cv::Mat img;
  cv::Mat sky;
  test::draw_background(s, img, sky);
  const cv::Point2d target(321.3, 207.6);
  test::draw_aircraft(img, target, 9.0, 80.0);
  const cv::Mat frame = test::finish_frame(img, 1.0, s.seed);
  const core::CameraModel cam = camera_for(s.width, s.height);
  const MorphologicalDetector det{MorphologicalParams{}};
  MorphologicalState st;
  std::vector<core::Detection> dets;
  ASSERT_TRUE(det.detect(frame, cv::Mat(), cv::Mat(), cam, st, dets).ok());
  ASSERT_EQ(dets.size(), 1u);
  const core::Detection& d = dets[0];
  EXPECT_NEAR(d.centroid_px.x(), target.x, 1.0);
  EXPECT_NEAR(d.centroid_px.y(), target.y, 1.0);
  EXPECT_EQ(d.polarity, core::Polarity::kDark);
  EXPECT_EQ(d.detector, core::DetectorId::kMorphological);
  EXPECT_GT(d.contrast, 40.0);
  EXPECT_GT(d.score, 10.0);
  EXPECT_GE(d.size_px, 6.0);
  EXPECT_LE(d.size_px, 14.0);
  EXPECT_NEAR(d.ray_cam.norm(), 1.0, 1e-12);
  const auto expected_ray = cam.pixel_to_ray(d.centroid_px);
  ASSERT_TRUE(expected_ray.has_value());
  EXPECT_NEAR((d.ray_cam - *expected_ray).norm(), 0.0, 1e-12);
  EXPECT_GE(d.pixel.x(), d.box.x);
  EXPECT_LT(d.pixel.x(), d.box.x + d.box.width);
}

// Targets of every size against a clear sky: an aircraft from a few pixels to a sixth of the
// frame is detected once, near its centre; without the pyramid only the small ones are.
TEST(MorphologicalDetector, ThePyramidDetectsLargeTargetsOnce) {
  SceneSpec s;
  s.width = 1280;
  s.height = 960;
  const core::CameraModel cam = camera_for(s.width, s.height);
  MorphologicalParams no_pyramid;
  no_pyramid.pyramid_levels = 0;
  const MorphologicalDetector with{MorphologicalParams{}}, without{no_pyramid};
  for (const double span : {6.0, 20.0, 45.0, 100.0, 200.0}) {
    s.seed = 11 + static_cast<unsigned>(span);
    cv::Mat img, sky;
    test::draw_background(s, img, sky);
    const cv::Point2d target(601.7, 433.2);
    test::draw_aircraft(img, target, span, 60.0, 0.2);
    const cv::Mat frame = test::finish_frame(img, 1.5, s.seed);
    MorphologicalState st;
    std::vector<core::Detection> dets;
    auto r = with.detect(frame, cv::Mat(), cv::Mat(), cam, st, dets);
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(r->levels_run, 3) << "1280 px: levels 1-3 (level 4 would be 80 px wide)";
    EXPECT_EQ(dets.size(), 1u) << "span " << span;
    EXPECT_TRUE(found(dets, target, std::max(3.0, 0.15 * span))) << "span " << span;
    for (const auto& d : dets) {
      EXPECT_GE(d.size_px, 0.3 * span) << "span " << span;
      EXPECT_NEAR(d.ray_cam.norm(), 1.0, 1e-12);
    }
    MorphologicalState st0;
    std::vector<core::Detection> dets0;
    ASSERT_TRUE(without.detect(frame, cv::Mat(), cv::Mat(), cam, st0, dets0).ok());
    EXPECT_EQ(found(dets0, target, std::max(3.0, 0.15 * span)), span < 30.0) << "span " << span;
  }
}

TEST(MorphologicalDetector, RejectsBadInputsWithNamedErrors) {
  const MorphologicalDetector det{MorphologicalParams{}};
  MorphologicalState st;
  std::vector<core::Detection> dets;
  const core::CameraModel cam = camera_for(64, 48);
  auto r1 = det.detect(cv::Mat(48, 64, CV_8UC3), cv::Mat(), cv::Mat(), cam, st, dets);
  ASSERT_FALSE(r1.ok());
  EXPECT_NE(r1.error().message.find("image"), std::string::npos);
  auto r2 = det.detect(cv::Mat(40, 64, CV_8UC1, cv::Scalar(100)), cv::Mat(), cv::Mat(), cam, st,
                       dets);
  ASSERT_FALSE(r2.ok());
  EXPECT_NE(r2.error().message.find("camera"), std::string::npos);
  auto r3 = det.detect(cv::Mat(48, 64, CV_8UC1, cv::Scalar(100)), cv::Mat(10, 10, CV_8UC1),
                       cv::Mat(), cam, st, dets);
  ASSERT_FALSE(r3.ok());
  EXPECT_NE(r3.error().message.find("sky mask"), std::string::npos);
  MorphologicalParams bad;
  bad.close_element.width_px = 4;
  bad.noise.k_sigma = 0;
  const auto errors = bad.validate();
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_NE(errors[0].find("close_element.width_px"), std::string::npos);
  EXPECT_NE(errors[1].find("noise.k_sigma"), std::string::npos);
  MorphologicalParams no_size_test;
  no_size_test.max_size_factor = 0;
  const auto e2 = no_size_test.validate();
  ASSERT_EQ(e2.size(), 1u);
  EXPECT_NE(e2[0].find("pyramid_levels"), std::string::npos);
}

}  // namespace
}  // namespace aotrack::detectors
