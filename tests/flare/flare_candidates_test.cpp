// Candidate measurement: the mask radius of a ghost that an edge of the threshold cut.
#include "flare/flare_candidates.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace aotrack::flare {
namespace {

// The components of a dark image with one bright shape, measured at full resolution.
std::vector<FlareCandidate> measure(const cv::Mat& img) {
  CandidateExtractor ex;
  CandidateParams p;
  p.smooth = 1;
  p.max_area = 1e6;
  p.block = 301;  // wider than the shapes: the local mean stays at the background
  std::vector<FlareCandidate> cands;
  std::vector<ExclusionDisc> excl;
  ex.extract_image(img, 1.0, p, cands, excl, 5.5);
  return cands;
}

// How many of 32 points on the circle (centre, radius) lie outside the disc (c, r).
int outside(const Eigen::Vector2d& centre, double radius, const Eigen::Vector2d& c, double r) {
  int n = 0;
  for (int k = 0; k < 32; ++k) {
    const double a = 2.0 * M_PI * k / 32.0;
    n += (centre + radius * Eigen::Vector2d(std::cos(a), std::sin(a)) - c).norm() > r ? 1 : 0;
  }
  return n;
}

TEST(FlareCandidates, AWholeDiscNeedsNoAllowance) {
  cv::Mat img(400, 400, CV_8UC1, cv::Scalar(40));
  cv::circle(img, {200, 200}, 50, cv::Scalar(90), cv::FILLED);
  const auto cands = measure(img);
  ASSERT_EQ(cands.size(), 1U);
  EXPECT_NEAR(cands[0].radius_px, 50.0, 2.0);
  EXPECT_NEAR(cands[0].mask_radius_px, cands[0].radius_px, 2.0);
  EXPECT_EQ(outside({200, 200}, 49.0, cands[0].centre_px, cands[0].mask_radius_px), 0);
}

// A ghost whose upper half the threshold lost (over the bright haze at the horizon, Table I's H
// at 8 MP): the lower half's centroid lies 0.42 R below the ghost's centre, and a disc of the
// measured radius about it leaves the ghost's upper rim out; the mask radius covers it.
TEST(FlareCandidates, TheMaskRadiusCoversAHalfDisc) {
  cv::Mat img(400, 400, CV_8UC1, cv::Scalar(40));
  cv::circle(img, {200, 200}, 50, cv::Scalar(90), cv::FILLED);
  img.rowRange(0, 200).setTo(cv::Scalar(40));
  const auto cands = measure(img);
  ASSERT_EQ(cands.size(), 1U);
  const FlareCandidate& c = cands[0];
  EXPECT_NEAR(c.centre_px.y(), 200.0 + 4.0 * 50.0 / (3.0 * M_PI), 2.0);
  EXPECT_NEAR(c.radius_px, 50.0, 3.0);  // the width along the cut is kept
  EXPECT_GT(outside({200, 200}, 49.0, c.centre_px, c.radius_px), 8);
  EXPECT_EQ(outside({200, 200}, 49.0, c.centre_px, c.mask_radius_px), 0);
  EXPECT_LT(c.mask_radius_px, 1.6 * c.radius_px);
}

}  // namespace
}  // namespace aotrack::flare
