// A detected object's own extent: a small aircraft's faint wings count (the detectors' boxes
// keep only its dark fuselage), background noise does not, and an object that runs into its
// surroundings (a cloud edge, the image border) is not measured.
#include "detectors/target_extent.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <random>

namespace aotrack::detectors {
namespace {

cv::Mat noisy_sky(std::uint32_t seed) {
  cv::Mat img(200, 200, CV_8UC1);
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(90.0, 1.5);
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x)
      img.at<std::uint8_t>(y, x) = cv::saturate_cast<std::uint8_t>(n(rng));
  }
  return img;
}

core::Detection detection_at(int x, int y, int w, int h) {
  core::Detection d;
  d.box = {x, y, w, h};
  d.size_px = std::max(w, h);
  d.polarity = core::Polarity::kDark;
  return d;
}

TEST(TargetExtent, CountsTheFaintWingsTheDetectorsBoxLeavesOut) {
  cv::Mat img = noisy_sky(1);
  // Wings: 11 px at 10 DN (about 7 noise sigmas) below the sky; fuselage: 2x2 at 28 DN below.
  img(cv::Rect(95, 101, 11, 1)) -= cv::Scalar(10);
  img(cv::Rect(99, 100, 2, 2)) -= cv::Scalar(28);
  std::vector<core::Detection> d{detection_at(99, 100, 2, 2)};
  measure_extents(img, d);
  EXPECT_EQ(d[0].extent_px, 11.0);
}

TEST(TargetExtent, BrightObjectsToo) {
  cv::Mat img = noisy_sky(2);
  img(cv::Rect(60, 60, 7, 5)) += cv::Scalar(40);
  core::Detection b = detection_at(61, 61, 3, 3);
  b.polarity = core::Polarity::kBright;
  std::vector<core::Detection> d{b};
  measure_extents(img, d);
  EXPECT_EQ(d[0].extent_px, 7.0);
}

TEST(TargetExtent, NotMeasuredWhereTheObjectRunsIntoItsSurroundingsOrTheBorder) {
  cv::Mat img = noisy_sky(3);
  img(cv::Rect(0, 120, 200, 30)) -= cv::Scalar(30);             // a dark band (terrain, a cloud)
  std::vector<core::Detection> d{detection_at(100, 118, 3, 3),  // on the band's edge
                                 detection_at(1, 10, 3, 3)};    // at the image's edge
  img(cv::Rect(1, 10, 3, 3)) -= cv::Scalar(30);
  measure_extents(img, d);
  EXPECT_EQ(d[0].extent_px, 0.0);
  EXPECT_EQ(d[1].extent_px, 0.0);
}

}  // namespace
}  // namespace aotrack::detectors
