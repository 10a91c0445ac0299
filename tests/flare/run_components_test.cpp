#include "flare/run_components.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>

namespace aotrack::flare {
namespace {

// The labels of RunComponents painted back into an image (0 = background, component k = k + 1).
cv::Mat paint(const RunComponents& rc, cv::Size size) {
  cv::Mat out(size, CV_32SC1, cv::Scalar(0));
  for (const PixelRun& r : rc.runs()) {
    for (int c = r.c0; c < r.c1; ++c) out.at<int>(r.row, c) = r.label + 1;
  }
  return out;
}

// OpenCV's labels renumbered by the raster order of each component's first pixel.
cv::Mat opencv_in_raster_order(const cv::Mat& bin) {
  cv::Mat labels;
  const int n = cv::connectedComponents(bin, labels, 8, CV_32S);
  std::vector<int> order(static_cast<std::size_t>(n), -1);
  order[0] = 0;
  int next = 1;
  for (int r = 0; r < labels.rows; ++r) {
    for (int c = 0; c < labels.cols; ++c) {
      int& o = order[static_cast<std::size_t>(labels.at<int>(r, c))];
      if (o < 0) o = next++;
      labels.at<int>(r, c) = o;
    }
  }
  return labels;
}

void expect_same_as_opencv(const cv::Mat& bin) {
  RunComponents rc;
  const int n = rc.label(bin);
  cv::Mat cv_labels;
  EXPECT_EQ(n + 1, cv::connectedComponents(bin, cv_labels, 8, CV_32S));
  const cv::Mat ours = paint(rc, bin.size());
  const cv::Mat theirs = opencv_in_raster_order(bin);
  EXPECT_EQ(cv::countNonZero(ours != theirs), 0);
}

TEST(RunComponents, MatchesOpenCvOnRandomSparseImages) {
  std::mt19937 rng(7);
  for (const double density : {0.01, 0.1, 0.3, 0.6}) {
    for (const cv::Size size : {cv::Size(37, 23), cv::Size(150, 61), cv::Size(9, 300)}) {
      cv::Mat bin(size, CV_8UC1);
      std::bernoulli_distribution set(density);
      for (int r = 0; r < bin.rows; ++r) {
        for (int c = 0; c < bin.cols; ++c) bin.at<std::uint8_t>(r, c) = set(rng) ? 255 : 0;
      }
      SCOPED_TRACE(testing::Message() << "density " << density << " size " << size);
      expect_same_as_opencv(bin);
    }
  }
}

TEST(RunComponents, JoinsDiagonalNeighboursAndMergesUShapes) {
  cv::Mat bin(12, 20, CV_8UC1, cv::Scalar(0));
  // A diagonal line of single pixels: one component.
  for (int i = 0; i < 6; ++i) bin.at<std::uint8_t>(i, i) = 1;
  // A U whose arms start as two components and meet at the bottom.
  cv::rectangle(bin, cv::Rect(10, 2, 2, 8), cv::Scalar(7), cv::FILLED);
  cv::rectangle(bin, cv::Rect(15, 2, 2, 8), cv::Scalar(7), cv::FILLED);
  cv::rectangle(bin, cv::Rect(10, 9, 7, 2), cv::Scalar(7), cv::FILLED);
  // Two pixels touching only at a corner across rows, at the image's right edge.
  bin.at<std::uint8_t>(0, 19) = 255;
  bin.at<std::uint8_t>(1, 18) = 255;
  // A pixel touching nothing.
  bin.at<std::uint8_t>(11, 0) = 255;
  RunComponents rc;
  EXPECT_EQ(rc.label(bin), 4);
  expect_same_as_opencv(bin);
  // Numbered by first pixel: the diagonal (0, 0), the corner pair (0, 19), the U (2, 10), the
  // lone pixel (11, 0).
  const cv::Mat ours = paint(rc, bin.size());
  EXPECT_EQ(ours.at<int>(5, 5), 1);
  EXPECT_EQ(ours.at<int>(1, 18), 2);
  EXPECT_EQ(ours.at<int>(10, 16), 3);
  EXPECT_EQ(ours.at<int>(2, 16), 3);
  EXPECT_EQ(ours.at<int>(11, 0), 4);
}

TEST(RunComponents, EmptyAndFullImages) {
  RunComponents rc;
  EXPECT_EQ(rc.label(cv::Mat(5, 17, CV_8UC1, cv::Scalar(0))), 0);
  EXPECT_TRUE(rc.runs().empty());
  EXPECT_EQ(rc.label(cv::Mat(5, 17, CV_8UC1, cv::Scalar(255))), 1);
  EXPECT_EQ(rc.runs().size(), 5U);
  // Views into a larger image: only the view's pixels count.
  cv::Mat big(10, 40, CV_8UC1, cv::Scalar(255));
  big(cv::Rect(0, 0, 40, 10)).col(20).setTo(0);
  EXPECT_EQ(rc.label(big(cv::Rect(15, 2, 10, 5))), 2);
}

}  // namespace
}  // namespace aotrack::flare
