#include "runtime/latency_histogram.h"

#include <algorithm>
#include <bit>
#include <cmath>

namespace aotrack::runtime {

int LatencyHistogram::bucket_of(std::uint64_t v) {
  constexpr std::uint64_t kSub = 1u << kSubBits;
  if (v < kSub) return static_cast<int>(v);
  const int msb = 63 - std::countl_zero(v);  // >= kSubBits
  const int shift = msb - kSubBits;
  const auto sub = static_cast<int>((v >> shift) & (kSub - 1));
  return (shift + 1) * static_cast<int>(kSub) + sub;
}

std::uint64_t LatencyHistogram::bucket_upper(int b) {
  constexpr int kSub = 1 << kSubBits;
  if (b < kSub) return static_cast<std::uint64_t>(b);
  const int shift = b / kSub - 1;
  const auto sub = static_cast<std::uint64_t>(b % kSub);
  const std::uint64_t lower = (static_cast<std::uint64_t>(kSub) + sub) << shift;
  return lower + ((std::uint64_t{1} << shift) - 1);
}

void LatencyHistogram::record(std::int64_t ns) {
  const std::uint64_t v = ns < 0 ? 0 : static_cast<std::uint64_t>(ns);
  buckets_[static_cast<std::size_t>(bucket_of(v))].fetch_add(1, std::memory_order_relaxed);
  count_.fetch_add(1, std::memory_order_relaxed);
  sum_.fetch_add(v, std::memory_order_relaxed);
  std::int64_t prev = max_.load(std::memory_order_relaxed);
  const auto sv = static_cast<std::int64_t>(v);
  while (sv > prev && !max_.compare_exchange_weak(prev, sv, std::memory_order_relaxed)) {
  }
}

std::int64_t LatencyHistogram::quantile(double q) const {
  const std::uint64_t n = count();
  if (n == 0) return 0;
  const std::int64_t mx = max_.load(std::memory_order_relaxed);
  if (q >= 1.0) return mx;
  const auto rank = static_cast<std::uint64_t>(std::ceil(std::clamp(q, 0.0, 1.0) * n));
  std::uint64_t seen = 0;
  for (int b = 0; b < kBuckets; ++b) {
    seen += buckets_[static_cast<std::size_t>(b)].load(std::memory_order_relaxed);
    if (seen >= std::max<std::uint64_t>(rank, 1)) {
      return std::min<std::int64_t>(static_cast<std::int64_t>(bucket_upper(b)), mx);
    }
  }
  return mx;
}

LatencySummary LatencyHistogram::summary() const {
  LatencySummary s;
  s.count = count();
  s.p50_ns = quantile(0.50);
  s.p90_ns = quantile(0.90);
  s.p99_ns = quantile(0.99);
  s.max_ns = max_.load(std::memory_order_relaxed);
  s.mean_ns = s.count ? static_cast<double>(sum_.load(std::memory_order_relaxed)) / s.count : 0.0;
  return s;
}

}  // namespace aotrack::runtime
