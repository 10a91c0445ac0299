// The ghost's circle from its rim: a ghost the haze cut, a whole one, and blobs without a rim.
#include "flare/ghost_rim.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>

#include "flare/flare_candidates.h"

namespace aotrack::flare {
namespace {

void add_noise(cv::Mat& img, double sigma, unsigned seed) {
  cv::Mat n(img.size(), CV_16SC1);
  cv::RNG rng(seed);
  rng.fill(n, cv::RNG::NORMAL, 0.0, sigma);
  cv::Mat wide;
  img.convertTo(wide, CV_16S);
  wide += n;
  wide.convertTo(img, CV_8U);
}

// Table I's H at 8 MP: dark terrain below a horizon with bright haze above it, and a ghost of
// radius 66 just under the horizon. The threshold's local mean, raised by the haze, loses the
// ghost's upper part: the component's centroid lies well below the ghost's centre.
cv::Mat ghost_under_the_haze() {
  cv::Mat img(700, 700, CV_8UC1, cv::Scalar(40));
  img.rowRange(0, 300).setTo(cv::Scalar(150));
  cv::Mat ghost = cv::Mat::zeros(img.size(), CV_8UC1);
  cv::circle(ghost, {350, 368}, 66, cv::Scalar(30), cv::FILLED, cv::LINE_AA);
  img += ghost;
  add_noise(img, 2.0, 7);
  return img;
}

// The largest component whose centroid lies within `near_px` of `at`.
FlareCandidate largest_component(const cv::Mat& img, int block, const Eigen::Vector2d& at,
                                 double near_px) {
  CandidateExtractor ex;
  CandidateParams p;
  p.block = block;
  p.max_area = 1e6;
  std::vector<FlareCandidate> cands;
  std::vector<ExclusionDisc> excl;
  ex.extract_image(img, 1.0, p, cands, excl, 5.5);
  FlareCandidate best;
  for (const auto& c : cands) {
    if ((c.centre_px - at).norm() < near_px && c.area_px > best.area_px) best = c;
  }
  return best;
}

TEST(GhostRim, FindsTheCentreOfAGhostTheHazeCut) {
  const cv::Mat img = ghost_under_the_haze();
  const FlareCandidate c = largest_component(img, 81, {350.0, 368.0}, 66.0);
  ASSERT_GT(c.area_px, 1000.0);
  // The premise: the threshold lost the upper part.
  ASSERT_GT(c.centre_px.y() - 368.0, 20.0);
  GhostRimFitter fitter;
  const auto fit = fitter.fit(img, c.centre_px, c.radius_px);
  ASSERT_TRUE(fit.has_value());
  EXPECT_NEAR(fit->centre_px.x(), 350.0, 2.0);
  EXPECT_NEAR(fit->centre_px.y(), 368.0, 2.0);
  EXPECT_NEAR(fit->radius_px, 66.0, 2.5);
  EXPECT_LT(fit->rms_px, 2.0);
}

TEST(GhostRim, AgreesWithTheMomentsOnAWholeGhost) {
  cv::Mat img(400, 400, CV_8UC1, cv::Scalar(60));
  cv::circle(img, {190, 215}, 30, cv::Scalar(85), cv::FILLED, cv::LINE_AA);
  add_noise(img, 2.0, 11);
  const FlareCandidate c = largest_component(img, 121, {190.0, 215.0}, 30.0);
  ASSERT_GT(c.area_px, 1000.0);
  GhostRimFitter fitter;
  const auto fit = fitter.fit(img, c.centre_px, c.radius_px);
  ASSERT_TRUE(fit.has_value());
  EXPECT_LT((fit->centre_px - c.centre_px).norm(), 1.5);
  EXPECT_NEAR(fit->radius_px, 30.0, 1.5);
}

// A polygonal aperture's ghost (the simulator's are hexagons): still one circle, its rim
// points within a few percent of the radius.
TEST(GhostRim, FitsAHexagonalGhost) {
  cv::Mat img(400, 400, CV_8UC1, cv::Scalar(50));
  std::vector<cv::Point> hex;
  for (int k = 0; k < 6; ++k) {
    const double a = CV_PI / 6.0 + k * CV_PI / 3.0;
    hex.emplace_back(static_cast<int>(200 + 45 * std::cos(a)),
                     static_cast<int>(200 + 45 * std::sin(a)));
  }
  cv::fillConvexPoly(img, hex, cv::Scalar(80), cv::LINE_AA);
  add_noise(img, 2.0, 3);
  GhostRimFitter fitter;
  const auto fit = fitter.fit(img, {205.0, 210.0}, 40.0);
  ASSERT_TRUE(fit.has_value());
  EXPECT_LT((fit->centre_px - Eigen::Vector2d(200, 200)).norm(), 2.0);
  EXPECT_GT(fit->radius_px, 0.866 * 45 - 1.0);
  EXPECT_LT(fit->radius_px, 45.0 + 1.0);
}

// No rim: a smooth bump (a cloud's bright core) and a bright band have no circle.
TEST(GhostRim, ASmoothBumpOrABandHasNoRim) {
  GhostRimFitter fitter;
  cv::Mat bump(400, 400, CV_32FC1);
  for (int r = 0; r < bump.rows; ++r) {
    for (int c = 0; c < bump.cols; ++c) {
      const double d2 = (r - 200.0) * (r - 200.0) + (c - 200.0) * (c - 200.0);
      bump.at<float>(r, c) = static_cast<float>(60.0 + 40.0 * std::exp(-d2 / (2.0 * 80.0 * 80.0)));
    }
  }
  cv::Mat img;
  bump.convertTo(img, CV_8U);
  add_noise(img, 2.0, 5);
  EXPECT_FALSE(fitter.fit(img, {200.0, 200.0}, 40.0).has_value());

  cv::Mat band(400, 400, CV_8UC1, cv::Scalar(50));
  band.rowRange(180, 220).setTo(cv::Scalar(90));
  add_noise(band, 2.0, 9);
  EXPECT_FALSE(fitter.fit(band, {200.0, 200.0}, 40.0).has_value());
}

TEST(GhostRim, RejectsBadInput) {
  GhostRimFitter fitter;
  EXPECT_FALSE(fitter.fit(cv::Mat(), {10.0, 10.0}, 5.0).has_value());
  EXPECT_FALSE(fitter.fit(cv::Mat(100, 100, CV_32FC1, cv::Scalar(0)), {50, 50}, 10.0).has_value());
  EXPECT_FALSE(fitter.fit(cv::Mat(100, 100, CV_8UC1, cv::Scalar(0)), {50, 50}, 0.0).has_value());
  // Far outside the image: no patch.
  EXPECT_FALSE(fitter.fit(cv::Mat(100, 100, CV_8UC1, cv::Scalar(0)), {-500, 50}, 10.0).has_value());
}

}  // namespace
}  // namespace aotrack::flare
