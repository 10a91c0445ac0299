// Range from the apparent size and a size prior, time to collision from the size's growth: on an
// ideal closing target both are recovered; with noise the truth stays within two sigma; nothing
// is claimed for a target below the blur or one that does not close.
#include "tracking/range_estimate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace aotrack::tracking {
namespace {

constexpr double kFocalPx = 2000.0;
constexpr core::UtcNs kT0 = 1'700'000'000'000'000'000LL;

// A target of span `span` closing at `speed` from `r0` at t0, sampled at 10 Hz for `n` frames,
// its size rounded to whole pixels plus noise of `noise_px`.
std::deque<SizeSample> closing(double span, double r0, double speed, int n, double noise_px,
                               std::mt19937& rng, const RangeConfig& cfg) {
  std::normal_distribution<double> noise(0.0, noise_px);
  std::deque<SizeSample> s;
  for (int k = 0; k < n; ++k) {
    const double r = r0 - speed * 0.1 * k;
    const double px = std::max(0.0, std::round(span * kFocalPx / r) + noise(rng));
    s.push_back({kT0 + k * 100'000'000LL, px / kFocalPx, cfg.size_noise_px / kFocalPx});
    prune_size_samples(s, cfg);
  }
  return s;
}

TEST(RangeEstimate, RecoversRangeAndTimeToCollisionOfAnIdealClosingTarget) {
  RangeConfig cfg;
  std::mt19937 rng(1);
  // 11 m at 800 m closing at 100 m/s: 27.5 px growing by about 3.5 px/s.
  const auto s = closing(11.0, 1000.0, 100.0, 21, 0.0, rng, cfg);
  const core::UtcNs now = s.back().utc_ns;
  const auto e = estimate_range(s, now, cfg);
  ASSERT_TRUE(e);
  const double truth = 1000.0 - 100.0 * 2.0;
  EXPECT_NEAR(e->range_m, truth, 0.03 * truth);
  EXPECT_NEAR(e->range_sigma_m, 0.3 * e->range_m, 0.02 * e->range_m);  // the prior dominates
  ASSERT_TRUE(e->ttc_s);
  EXPECT_NEAR(*e->ttc_s, 8.0, 1.0);
  EXPECT_GT(*e->ttc_sigma_s, 0.0);
}

TEST(RangeEstimate, TheTruthStaysWithinTwoSigmaUnderNoiseAndAWrongPrior) {
  RangeConfig cfg;
  std::mt19937 rng(7);
  int within = 0, ttc_within = 0, with_ttc = 0;
  const int trials = 200;
  for (int k = 0; k < trials; ++k) {
    // Spans of 8..15 m (the prior says 11 m), ranges 400..1500 m, closing at 80..150 m/s.
    std::uniform_real_distribution<double> span(8.0, 15.0), r0(600.0, 1700.0), v(80.0, 150.0);
    const double sp = span(rng), r = r0(rng), speed = v(rng);
    const auto s = closing(sp, r, speed, 21, 0.7, rng, cfg);
    const auto e = estimate_range(s, s.back().utc_ns, cfg);
    ASSERT_TRUE(e);
    const double truth = r - speed * 2.0;
    within += std::abs(e->range_m - truth) <= 2.0 * e->range_sigma_m;
    if (e->ttc_s) {
      ++with_ttc;
      ttc_within += std::abs(*e->ttc_s - truth / speed) <= 2.0 * *e->ttc_sigma_s;
    }
  }
  EXPECT_GE(within, trials * 90 / 100);
  EXPECT_GE(with_ttc, trials / 2);
  EXPECT_GE(ttc_within, with_ttc * 85 / 100);
}

TEST(RangeEstimate, NothingForABlurSizedTargetAndNoTimeToCollisionWithoutClosure) {
  RangeConfig cfg;
  std::mt19937 rng(3);
  // 11 m at 12 km: 1.8 px, below min_size_px.
  const auto far = closing(11.0, 12000.0, 100.0, 21, 0.0, rng, cfg);
  EXPECT_FALSE(estimate_range(far, far.back().utc_ns, cfg));
  // Constant range: a range, but no time to collision.
  const auto steady = closing(11.0, 900.0, 0.0, 21, 0.5, rng, cfg);
  const auto e = estimate_range(steady, steady.back().utc_ns, cfg);
  ASSERT_TRUE(e);
  EXPECT_NEAR(e->range_m, 900.0, 0.1 * 900.0);
  EXPECT_FALSE(e->ttc_s);
  // Samples older than the window are not used: a track that stopped being measured says nothing.
  EXPECT_FALSE(estimate_range(steady, steady.back().utc_ns + 5'000'000'000LL, cfg));
  EXPECT_FALSE(estimate_range({}, kT0, cfg));
}

}  // namespace
}  // namespace aotrack::tracking
