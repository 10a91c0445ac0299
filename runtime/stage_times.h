#pragma once
// Wall time of named steps, summed over the calls: what each step of a sequential run costs on
// average (the evaluation's per-stage figures). The real-time pipeline's stage latencies are
// its LatencyHistograms (runtime/frame_pipeline.h); both clocks live here, in runtime/.
// Thread-safe: steps of different frames may record concurrently.

#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>

namespace aotrack::runtime {

struct StageTime {
  double total_ms = 0.0;
  std::int64_t calls = 0;
  double mean_ms() const { return calls ? total_ms / static_cast<double>(calls) : 0.0; }
};

class StageTimes {
 public:
  using Clock = std::chrono::steady_clock;

  // The time from `start` to now, for `stage`.
  void record_since(const std::string& stage, Clock::time_point start) {
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    std::lock_guard<std::mutex> lock(mutex_);
    StageTime& t = times_[stage];
    t.total_ms += ms;
    ++t.calls;
  }
  std::map<std::string, StageTime> snapshot() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return times_;
  }

 private:
  mutable std::mutex mutex_;
  std::map<std::string, StageTime> times_;
};

}  // namespace aotrack::runtime
