// The lens flare window of eq. (1) and its strip: exactly the window's pixels, copied unchanged,
// at every angle; its bounding box; the flare mask's discs.
#include "flare/flare_window.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <random>

#include "core/angles.h"
#include "flare/flare_result.h"

namespace aotrack::flare {
namespace {

using core::deg2rad;

cv::Mat random_image(int w, int h, unsigned seed) {
  cv::Mat img(h, w, CV_8UC1);
  cv::RNG rng(seed);
  rng.fill(img, cv::RNG::UNIFORM, 0, 256);
  return img;
}

TEST(FlareWindow, OffsetIsTheDistanceFromTheLineOfEquation1) {
  FlareWindow win{deg2rad(30.0), {100.0, 80.0}, 20.0, 200, 160};
  // On the line: c + t (cos a, -sin a); across: + r (sin a, cos a).
  for (double t : {-50.0, 0.0, 70.0}) {
    for (double r : {-9.0, 0.0, 9.5}) {
      const Eigen::Vector2d p = win.c + t * win.dir() + r * win.normal();
      EXPECT_NEAR(win.offset(p), r, 1e-9);
      EXPECT_NEAR(win.along(p), t, 1e-9);
    }
  }
  // eq. (1) in image coordinates about c (x right, y down, so that alpha turns
  // counter-clockwise as displayed): y = -tan(a) x + r / cos(a) is the line at offset r.
  const double a = win.alpha_rad;
  for (double x : {-40.0, 37.0}) {
    for (double r : {-6.0, 0.0, 9.0}) {
      const double y = -std::tan(a) * x + r / std::cos(a);
      EXPECT_NEAR(win.offset(win.c + Eigen::Vector2d(x, y)), r, 1e-9);
    }
  }
}

TEST(WindowStrip, HoldsExactlyTheWindowPixelsUnchangedAtEveryAngle) {
  const int w = 320;
  const int h = 240;
  const cv::Mat img = random_image(w, h, 3);
  WindowStrip strip;
  for (double deg = 0.0; deg < 180.0; deg += 7.5) {
    const FlareWindow win{deg2rad(deg), {0.5 * (w - 1), 0.5 * (h - 1)}, 24.0, w, h};
    strip.extract(img, win);
    ASSERT_GT(strip.cols(), 0);
    cv::Mat seen(h, w, CV_8UC1, cv::Scalar(0));
    for (int r = 0; r < strip.rows(); ++r) {
      for (int c = 0; c < strip.cols(); ++c) {
        if (strip.valid().at<std::uint8_t>(r, c) == 0) continue;
        const Eigen::Vector2d p = strip.to_image(r, c);
        const int u = static_cast<int>(p.x());
        const int v = static_cast<int>(p.y());
        ASSERT_TRUE(u >= 0 && u < w && v >= 0 && v < h) << deg;
        EXPECT_EQ(strip.pixels().at<std::uint8_t>(r, c), img.at<std::uint8_t>(v, u));
        EXPECT_EQ(seen.at<std::uint8_t>(v, u), 0) << "pixel twice at " << deg << " deg";
        seen.at<std::uint8_t>(v, u) = 1;
        // Within half a pixel (the rounding of each line's offset) of the window.
        EXPECT_LE(std::abs(win.offset(p)), 0.5 * win.width_px + 1.0) << deg;
      }
    }
    // Every pixel well inside the window is in the strip.
    long inside = 0;
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        if (std::abs(win.offset({u, v})) <= 0.5 * win.width_px - 1.0) {
          ++inside;
          EXPECT_EQ(seen.at<std::uint8_t>(v, u), 1)
              << "missing (" << u << ", " << v << ") at " << deg << " deg";
        }
      }
    }
    EXPECT_GE(strip.valid_count(), inside);
    // The strip holds about the window's area, not the image's.
    EXPECT_LT(strip.valid_count(), 1.25 * (inside + 2.0 * std::hypot(w, h)));
  }
}

// The bounding box holds every window pixel and no more rows or columns than they span.
TEST(FlareWindow, BoundingBoxIsTheSmallestRectangleOfItsPixels) {
  for (double alpha_deg : {0.0, 12.0, 35.0, 45.0, 90.0, 118.0, 160.0, 179.5}) {
    for (const Eigen::Vector2d& c : {Eigen::Vector2d(99.5, 74.5), Eigen::Vector2d(20, 140)}) {
      const FlareWindow win{core::deg2rad(alpha_deg), c, 30.0, 200, 150};
      int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
      for (int v = 0; v < 150; ++v) {
        for (int u = 0; u < 200; ++u) {
          if (!win.contains({u, v})) continue;
          x0 = std::min(x0, u);
          y0 = std::min(y0, v);
          x1 = std::max(x1, u);
          y1 = std::max(y1, v);
        }
      }
      const cv::Rect box = win.bounding_box();
      ASSERT_GE(x1, 0) << alpha_deg;
      EXPECT_LE(box.x, x0) << alpha_deg;
      EXPECT_LE(box.y, y0) << alpha_deg;
      EXPECT_GE(box.x + box.width - 1, x1) << alpha_deg;
      EXPECT_GE(box.y + box.height - 1, y1) << alpha_deg;
      EXPECT_LE(x0 - box.x + (box.x + box.width - 1 - x1), 2) << alpha_deg;  // tight to 1 px
      EXPECT_LE(y0 - box.y + (box.y + box.height - 1 - y1), 2) << alpha_deg;
    }
  }
  const FlareWindow away{0.0, {100, -500}, 30.0, 200, 150};  // a horizontal band above the image
  EXPECT_TRUE(away.bounding_box().empty());
}

TEST(WindowStrip, AWindowOutsideTheImageIsEmpty) {
  const cv::Mat img = random_image(100, 80, 1);
  WindowStrip strip;
  strip.extract(img, FlareWindow{deg2rad(90.0), {-500.0, 40.0}, 20.0, 100, 80});
  EXPECT_EQ(strip.cols(), 0);
  EXPECT_EQ(strip.valid_count(), 0);
}

TEST(FlareMask, ContainsAndRendersItsDiscs) {
  FlareMask mask;
  mask.width = 64;
  mask.height = 48;
  mask.discs.push_back({{20.0, 10.0}, 5.0});
  mask.discs.push_back({{50.5, 30.25}, 3.0});
  EXPECT_TRUE(mask.contains({20.0, 14.9}));
  EXPECT_FALSE(mask.contains({20.0, 15.2}));
  EXPECT_TRUE(mask.contains({52.0, 31.0}));
  cv::Mat out;
  render_flare_mask(mask, out);
  ASSERT_EQ(out.type(), CV_8UC1);
  ASSERT_EQ(out.size(), cv::Size(64, 48));
  int disagree = 0;
  for (int v = 0; v < 48; ++v) {
    for (int u = 0; u < 64; ++u) {
      const bool in = mask.contains({u, v});
      // Rasterisation may differ from the exact disc on the boundary only.
      const bool near_edge =
          std::abs((Eigen::Vector2d(u, v) - Eigen::Vector2d(20, 10)).norm() - 5) < 1 ||
          std::abs((Eigen::Vector2d(u, v) - Eigen::Vector2d(50.5, 30.25)).norm() - 3) < 1;
      if (in != (out.at<std::uint8_t>(v, u) == 255) && !near_edge) ++disagree;
    }
  }
  EXPECT_EQ(disagree, 0);
  EXPECT_GT(cv::countNonZero(out), 80);
}

}  // namespace
}  // namespace aotrack::flare
