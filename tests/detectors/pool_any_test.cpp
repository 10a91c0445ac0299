// pool_any (detectors/pool_any.h): a mask pooled to a pyramid level, 255 where any
// full-resolution pixel of the level pixel's block is set, against a direct reference, for odd
// sizes and every level the registration uses.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "detectors/pool_any.h"

namespace aotrack::detectors {
namespace {

cv::Mat reference_pool(const cv::Mat& mask, int level, cv::Size size) {
  const int f = 1 << level;
  cv::Mat out(size, CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      bool any = false;
      for (int sy = y * f; sy < std::min(mask.rows, y * f + f); ++sy) {
        for (int sx = x * f; sx < std::min(mask.cols, x * f + f); ++sx) {
          any = any || mask.at<std::uint8_t>(sy, sx) != 0;
        }
      }
      out.at<std::uint8_t>(y, x) = any ? 255 : 0;
    }
  }
  return out;
}

TEST(PoolAny, EqualsTheBlockwiseOrAtEveryLevel) {
  cv::RNG rng(11);
  std::vector<std::uint8_t> row;
  cv::Mat out;
  for (const cv::Size full : {cv::Size(257, 131), cv::Size(640, 480), cv::Size(99, 7)}) {
    cv::Mat mask(full, CV_8UC1);
    rng.fill(mask, cv::RNG::UNIFORM, 0, 256);
    cv::threshold(mask, mask, 250, 255, cv::THRESH_BINARY);      // sparse, ~2 % set
    mask.at<std::uint8_t>(full.height - 1, full.width - 1) = 7;  // any non-zero counts
    for (int level = 0; level <= 5; ++level) {
      // The pyramid level's size (cv::pyrDown rounds up).
      cv::Size s = full;
      for (int l = 0; l < level; ++l) s = cv::Size((s.width + 1) / 2, (s.height + 1) / 2);
      pool_any(mask, level, s, out, row);
      const cv::Mat ref = reference_pool(mask, level, s);
      ASSERT_EQ(out.size(), s);
      EXPECT_EQ(cv::countNonZero(out != ref), 0) << full << " level " << level;
    }
  }
}

}  // namespace
}  // namespace aotrack::detectors
