#include "runtime/latency_histogram.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <thread>
#include <vector>

namespace aotrack::runtime {
namespace {

TEST(LatencyHistogram, BucketsAreMonotoneAndCoverTheirValues) {
  for (std::uint64_t v : {0ull, 1ull, 15ull, 16ull, 17ull, 31ull, 32ull, 33ull, 1000ull,
                          123456789ull, 1ull << 40, ~0ull}) {
    const int b = LatencyHistogram::bucket_of(v);
    ASSERT_LT(b, LatencyHistogram::kBuckets);
    EXPECT_GE(LatencyHistogram::bucket_upper(b), v);
    if (b > 0) {
      EXPECT_LT(LatencyHistogram::bucket_upper(b - 1), v) << v;
    }
  }
}

TEST(LatencyHistogram, QuantilesWithinResolution) {
  LatencyHistogram h;
  std::mt19937_64 rng(1);
  std::lognormal_distribution<double> d(15.0, 1.0);  // ~3 ms median
  std::vector<std::int64_t> xs;
  for (int i = 0; i < 20000; ++i) {
    xs.push_back(static_cast<std::int64_t>(d(rng)));
    h.record(xs.back());
  }
  std::sort(xs.begin(), xs.end());
  for (double q : {0.5, 0.9, 0.99}) {
    const double exact = static_cast<double>(xs[static_cast<std::size_t>(q * xs.size()) - 1]);
    EXPECT_NEAR(static_cast<double>(h.quantile(q)) / exact, 1.0, 0.07) << q;
  }
  EXPECT_EQ(h.quantile(1.0), xs.back());
  EXPECT_EQ(h.summary().max_ns, xs.back());
  EXPECT_EQ(h.count(), 20000u);
}

TEST(LatencyHistogram, ConcurrentRecordsAreAllCounted) {
  LatencyHistogram h;
  std::vector<std::thread> ts;
  for (int t = 0; t < 4; ++t) {
    ts.emplace_back([&h, t] {
      for (int i = 0; i < 10000; ++i) h.record(i + t);
    });
  }
  for (auto& t : ts) t.join();
  EXPECT_EQ(h.count(), 40000u);
  EXPECT_EQ(h.summary().max_ns, 10002);
}

TEST(LatencyHistogram, EmptyAndNegative) {
  LatencyHistogram h;
  EXPECT_EQ(h.quantile(0.5), 0);
  h.record(-5);
  EXPECT_EQ(h.quantile(0.5), 0);
}

}  // namespace
}  // namespace aotrack::runtime
