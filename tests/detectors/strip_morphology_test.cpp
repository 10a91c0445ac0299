// Strip-parallel morphology must equal cv::morphologyEx bit for bit, whatever the strip count,
// element or region.
#include "detectors/strip_morphology.h"

#include <gtest/gtest.h>
#include <oneapi/tbb/task_arena.h>

#include <opencv2/imgproc.hpp>

namespace aotrack::detectors {
namespace {

// A textured test frame: noise, a gradient, blobs and lines (extreme values included).
cv::Mat test_frame(int w, int h, unsigned seed) {
  cv::RNG rng(seed);
  cv::Mat img(h, w, CV_8UC1);
  rng.fill(img, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(img, img, cv::Size(5, 5), 1.5);
  for (int i = 0; i < 40; ++i) {
    cv::circle(img, {rng.uniform(0, w), rng.uniform(0, h)}, rng.uniform(1, 9),
               cv::Scalar(rng.uniform(0, 2) * 255), -1);
    cv::line(img, {rng.uniform(0, w), rng.uniform(0, h)}, {rng.uniform(0, w), rng.uniform(0, h)},
             cv::Scalar(rng.uniform(0, 256)), 1);
  }
  return img;
}

cv::Mat reference(const cv::Mat& src, int op, const cv::Mat& k) {
  cv::Mat ref;
  cv::morphologyEx(src, ref, op, k);
  return ref;
}

int count_diff(const cv::Mat& a, const cv::Mat& b, const cv::Rect& r) {
  cv::Mat d;
  cv::compare(a(r), b(r), d, cv::CMP_NE);
  return cv::countNonZero(d);
}

TEST(StripMorphology, BitIdenticalToSerialForEveryOpElementAndStripCount) {
  const cv::Mat img = test_frame(331, 257, 7);
  const int ops[] = {cv::MORPH_ERODE, cv::MORPH_DILATE,  cv::MORPH_OPEN,
                     cv::MORPH_CLOSE, cv::MORPH_TOPHAT, cv::MORPH_BLACKHAT};
  const StructuringElement elements[] = {{ElementShape::kRect, 15, 15},
                                         {ElementShape::kRect, 3, 9},
                                         {ElementShape::kEllipse, 11, 11},
                                         {ElementShape::kCross, 7, 5}};
  StripMorphology sm;
  for (const auto& e : elements) {
    const cv::Mat k = make_structuring_element(e);
    for (int op : ops) {
      const cv::Mat ref = reference(img, op, k);
      for (int strips : {1, 2, 3, 7, 16, 64, 257}) {
        cv::Mat out;
        sm.apply(img, out, op, k, strips);
        EXPECT_EQ(count_diff(out, ref, {0, 0, img.cols, img.rows}), 0)
            << "op " << op << " element " << e.width_px << "x" << e.height_px << " strips "
            << strips;
      }
    }
  }
}

TEST(StripMorphology, RegionEqualsWholeImageResultInsideAndLeavesTheRestAlone) {
  const cv::Mat img = test_frame(400, 300, 11);
  const cv::Mat k = make_structuring_element({ElementShape::kRect, 15, 15});
  StripMorphology sm;
  for (int op : {cv::MORPH_TOPHAT, cv::MORPH_BLACKHAT, cv::MORPH_ERODE}) {
    const cv::Mat ref = reference(img, op, k);
    for (const cv::Rect r : {cv::Rect(0, 0, 400, 1), cv::Rect(0, 120, 400, 37),
                             cv::Rect(33, 5, 100, 290), cv::Rect(390, 290, 50, 50)}) {
      cv::Mat out(img.size(), CV_8UC1, cv::Scalar(77));
      sm.apply(img, out, op, k, 5, r);
      const cv::Rect clipped = r & cv::Rect(0, 0, img.cols, img.rows);
      EXPECT_EQ(count_diff(out, ref, clipped), 0) << "op " << op;
      cv::Mat outside = (out != 77);
      outside(clipped).setTo(0);
      EXPECT_EQ(cv::countNonZero(outside), 0) << "pixels outside the region were written";
    }
  }
}

TEST(StripMorphology, LinePairEqualsTheCompositionOfSerialCalls) {
  const cv::Mat img = test_frame(331, 257, 5);
  for (const auto& [w, h] : {std::pair{15, 15}, std::pair{9, 21}, std::pair{3, 3}}) {
    const cv::Mat hk = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(w, 1));
    const cv::Mat vk = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(1, h));
    cv::Mat ref_b;
    cv::min(reference(img, cv::MORPH_CLOSE, hk), reference(img, cv::MORPH_CLOSE, vk), ref_b);
    ref_b -= img;
    cv::Mat ref_w;
    cv::max(reference(img, cv::MORPH_OPEN, hk), reference(img, cv::MORPH_OPEN, vk), ref_w);
    ref_w = img - ref_w;
    StripMorphology sm;
    for (int strips : {1, 3, 16, 257}) {
      for (const cv::Rect r : {cv::Rect(0, 0, img.cols, img.rows), cv::Rect(20, 40, 200, 77)}) {
        cv::Mat b(img.size(), CV_8UC1, cv::Scalar(77));
        cv::Mat wt(img.size(), CV_8UC1, cv::Scalar(77));
        sm.apply_line_pair(img, b, cv::MORPH_BLACKHAT, hk, vk, strips, r);
        sm.apply_line_pair(img, wt, cv::MORPH_TOPHAT, hk, vk, strips, r);
        EXPECT_EQ(count_diff(b, ref_b, r), 0) << w << "x" << h << " strips " << strips;
        EXPECT_EQ(count_diff(wt, ref_w, r), 0) << w << "x" << h << " strips " << strips;
        cv::Mat outside = (b != 77);
        outside(r).setTo(0);
        EXPECT_EQ(cv::countNonZero(outside), 0) << "pixels outside the region were written";
      }
    }
  }
  // A horizontal strip thinner than the element gives the rectangle's top-hat a response along
  // its length and the line pair's none; a dot gives both the same.
  cv::Mat scene(64, 96, CV_8UC1, cv::Scalar(100));
  scene.rowRange(20, 24).setTo(180);
  scene.at<std::uint8_t>(45, 48) = 160;
  const cv::Mat rect = make_structuring_element({ElementShape::kRect, 15, 15});
  StripMorphology sm;
  cv::Mat by_rect;
  cv::Mat by_lines;
  sm.apply(scene, by_rect, cv::MORPH_TOPHAT, rect, 2);
  sm.apply_line_pair(scene, by_lines, cv::MORPH_TOPHAT,
                     cv::getStructuringElement(cv::MORPH_RECT, cv::Size(15, 1)),
                     cv::getStructuringElement(cv::MORPH_RECT, cv::Size(1, 15)), 2,
                     cv::Rect(0, 0, scene.cols, scene.rows));
  EXPECT_EQ(by_rect.at<std::uint8_t>(21, 48), 80);
  EXPECT_EQ(by_lines.at<std::uint8_t>(21, 48), 0);
  EXPECT_EQ(by_rect.at<std::uint8_t>(45, 48), 60);
  EXPECT_EQ(by_lines.at<std::uint8_t>(45, 48), 60);
}

TEST(StripMorphology, FullSizeFrameTwoThreadsBitIdentical) {
  // One 8 MP-class frame at the AOT size under a 2-thread arena (the daemon's configuration).
  const cv::Mat img = test_frame(2448, 2048, 3);
  const cv::Mat k = make_structuring_element({ElementShape::kRect, 15, 15});
  const cv::Mat ref_b = reference(img, cv::MORPH_BLACKHAT, k);
  const cv::Mat ref_w = reference(img, cv::MORPH_TOPHAT, k);
  oneapi::tbb::task_arena arena(2);
  StripMorphology sm;
  cv::Mat b;
  cv::Mat w;
  arena.execute([&] {
    sm.apply(img, b, cv::MORPH_BLACKHAT, k, 16);
    sm.apply(img, w, cv::MORPH_TOPHAT, k, 16);
  });
  const cv::Rect all(0, 0, img.cols, img.rows);
  EXPECT_EQ(count_diff(b, ref_b, all), 0);
  EXPECT_EQ(count_diff(w, ref_w, all), 0);
  // And a second call reuses the buffers with the same result.
  cv::Mat b2;
  arena.execute([&] { sm.apply(img, b2, cv::MORPH_BLACKHAT, k, 16); });
  EXPECT_EQ(count_diff(b2, ref_b, all), 0);
}

}  // namespace
}  // namespace aotrack::detectors
