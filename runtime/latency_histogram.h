#pragma once
// A lock-free log-linear latency histogram (16 sub-buckets per power of two, ~4% resolution)
// for always-on per-stage statistics. record() is wait-free and may be called from any thread.

#include <array>
#include <atomic>
#include <cstdint>

namespace aotrack::runtime {

struct LatencySummary {
  std::uint64_t count = 0;
  std::int64_t p50_ns = 0;
  std::int64_t p90_ns = 0;
  std::int64_t p99_ns = 0;
  std::int64_t max_ns = 0;
  double mean_ns = 0.0;
};

class LatencyHistogram {
 public:
  LatencyHistogram() = default;
  LatencyHistogram(const LatencyHistogram&) = delete;
  LatencyHistogram& operator=(const LatencyHistogram&) = delete;

  // Negative values count as 0.
  void record(std::int64_t ns);
  // Quantile q in [0, 1]: the upper edge of the bucket holding it (exact max for q = 1).
  std::int64_t quantile(double q) const;
  LatencySummary summary() const;
  std::uint64_t count() const { return count_.load(std::memory_order_relaxed); }

  static constexpr int kSubBits = 4;
  static constexpr int kBuckets = (64 - kSubBits) * (1 << kSubBits) + (1 << kSubBits);
  static int bucket_of(std::uint64_t v);
  static std::uint64_t bucket_upper(int b);

 private:
  std::array<std::atomic<std::uint64_t>, kBuckets> buckets_{};
  std::atomic<std::uint64_t> count_{0};
  std::atomic<std::uint64_t> sum_{0};
  std::atomic<std::int64_t> max_{0};
};

}  // namespace aotrack::runtime
