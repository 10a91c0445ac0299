// The image-only horizon on drawn frames: a straight sea horizon with sun glint below it, a tilted
// plain, and a frame without ground.
#include "detectors/horizon_estimate.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

namespace aotrack::detectors {
namespace {

// Sky (bright, smooth) above row y0 + slope x, sea or ground (darker, textured) below; glint:
// a band of columns where the water below the horizon is brighter than the sky, speckled.
cv::Mat scene(double y0, double slope, cv::Range glint, unsigned seed) {
  cv::Mat img(600, 800, CV_8UC1);
  cv::RNG rng(seed);
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      const bool sky = y < y0 + slope * x;
      double v = sky ? 170 - 0.05 * y : 70 + rng.gaussian(12.0);
      if (!sky && x >= glint.start && x < glint.end) v = 200 + rng.gaussian(40.0);
      img.at<std::uint8_t>(y, x) = cv::saturate_cast<std::uint8_t>(v + rng.gaussian(1.5));
    }
  }
  return img;
}

// Whether the mask keeps sky out from below the true horizon and keeps most of the sky above it.
void expect_horizon(const cv::Mat& mask, double y0, double slope, int margin) {
  int wrong_sky = 0, sky_kept = 0, sky_total = 0;
  for (int y = 0; y < mask.rows; ++y) {
    for (int x = 0; x < mask.cols; ++x) {
      const double h = y0 + slope * x;
      const bool m = mask.at<std::uint8_t>(y, x) != 0;
      if (y >= h && m) ++wrong_sky;
      if (y < h - margin - 8) {
        ++sky_total;
        sky_kept += m;
      }
    }
  }
  EXPECT_EQ(wrong_sky, 0);
  EXPECT_GT(sky_kept, 0.97 * sky_total);
}

TEST(HorizonEstimate, ASeaHorizonWithGlintBelowItIsTheLine) {
  const cv::Mat img = scene(300.0, 0.0, cv::Range(250, 450), 3);
  cv::Mat mask;
  const HorizonEstimate e = estimate_sky_mask(img, mask, 8);
  EXPECT_EQ(mask.size(), img.size());
  EXPECT_GE(e.line_fraction, 0.6);
  EXPECT_EQ(e.method, "line");
  EXPECT_NEAR(e.row_at_centre, 300.0, 6.0);
  expect_horizon(mask, 300.0, 0.0, 8);
}

TEST(HorizonEstimate, ATiltedPlainIsATiltedLine) {
  const cv::Mat img = scene(200.0, 0.2, cv::Range(0, 0), 4);
  cv::Mat mask;
  const HorizonEstimate e = estimate_sky_mask(img, mask, 8);
  EXPECT_EQ(e.method, "line");
  EXPECT_NEAR(e.slope, 0.2, 0.02);
  expect_horizon(mask, 200.0, 0.2, 8);
}

// Glint over most of the width: the columns no longer agree on one line, but those that do
// still keep the sky from reaching below it.
TEST(HorizonEstimate, WideGlintStaysOutOfTheSky) {
  const cv::Mat img = scene(320.0, 0.0, cv::Range(150, 600), 5);
  cv::Mat mask;
  const HorizonEstimate e = estimate_sky_mask(img, mask, 8);
  EXPECT_GE(e.line_fraction, 0.3);
  expect_horizon(mask, 320.0, 0.0, 8);
}

TEST(HorizonEstimate, AFrameWithoutGroundIsAllSky) {
  cv::Mat img(480, 640, CV_8UC1);
  cv::RNG rng(6);
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      img.at<std::uint8_t>(y, x) =
          cv::saturate_cast<std::uint8_t>(160 - 0.03 * y + rng.gaussian(1.5));
    }
  }
  cv::Mat mask;
  const HorizonEstimate e = estimate_sky_mask(img, mask, 8);
  EXPECT_EQ(e.sky_fraction, 1.0);
  EXPECT_EQ(cv::countNonZero(mask), static_cast<int>(img.total()));
}

// A sky darkening smoothly downward by 30 DN over the frame (looking up near the sun) has the
// same above-minus-below difference at every row, and no step anywhere: no horizon.
TEST(HorizonEstimate, ASmoothSkyGradientIsNoHorizon) {
  cv::Mat img(240, 320, CV_8UC1);
  cv::RNG rng(7);
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      img.at<std::uint8_t>(y, x) =
          cv::saturate_cast<std::uint8_t>(170 - y / 8.0 + rng.gaussian(2.0));
    }
  }
  cv::Mat mask;
  const HorizonEstimate e = estimate_sky_mask(img, mask, 8);
  EXPECT_EQ(e.sky_fraction, 1.0) << e.method;
}

}  // namespace
}  // namespace aotrack::detectors
