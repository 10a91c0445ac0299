#pragma once
// Time sources for the pipeline runtime. Stages take time from an injected Clock, so tests
// advance time by hand instead of sleeping.

#include <atomic>

#include "core/time.h"

namespace aotrack::core {

class Clock {
 public:
  virtual ~Clock() = default;
  // Current UTC time. Thread-safe.
  virtual UtcNs now() const = 0;
};

// The system's real-time clock (CLOCK_REALTIME), the same scale as frame capture times.
class SystemClock final : public Clock {
 public:
  UtcNs now() const override;
};

// A clock that only moves when told to. Thread-safe.
class ManualClock final : public Clock {
 public:
  explicit ManualClock(UtcNs start = 0) : t_(start) {}
  UtcNs now() const override { return t_.load(std::memory_order_acquire); }
  void set(UtcNs t) { t_.store(t, std::memory_order_release); }
  void advance(std::int64_t dt_ns) { t_.fetch_add(dt_ns, std::memory_order_acq_rel); }

 private:
  std::atomic<UtcNs> t_;
};

}  // namespace aotrack::core
