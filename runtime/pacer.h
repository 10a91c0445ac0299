#pragma once
// Replay pacing: maps recorded times onto the wall clock at a speed factor and waits until each
// is due. Waiting goes through a Sleeper so tests advance a core::ManualClock instead of sleeping.

#include <algorithm>
#include <cstdint>
#include <functional>

#include "core/clock.h"
#include "runtime/stop_signal.h"

namespace aotrack::runtime {

class Sleeper {
 public:
  virtual ~Sleeper() = default;
  // Returns once `clock.now() >= wall` (or at once if it already is).
  virtual void sleep_until(core::UtcNs wall) = 0;
};

// Waits on CLOCK_REALTIME (the core::SystemClock's scale). With a StopSignal the wait ends
// early when a stop is requested (the caller checks it before its next step).
class RealSleeper final : public Sleeper {
 public:
  explicit RealSleeper(const StopSignal* stop = nullptr) : stop_(stop) {}
  void sleep_until(core::UtcNs wall) override;

 private:
  const StopSignal* stop_;
};

// For tests: "sleeping" moves the manual clock forward to the wake-up time.
class ManualSleeper final : public Sleeper {
 public:
  explicit ManualSleeper(core::ManualClock& clock) : clock_(clock) {}
  void sleep_until(core::UtcNs wall) override {
    if (clock_.now() < wall) clock_.set(wall);
  }

 private:
  core::ManualClock& clock_;
};

class Pacer {
 public:
  // speed: 1 = real time, 2 = twice as fast, 0 = as fast as possible (never waits).
  Pacer(const core::Clock& clock, Sleeper& sleeper, double speed)
      : clock_(clock), sleeper_(sleeper), speed_(speed) {}

  // Anchors recorded time t0 to the current wall time.
  void start(core::UtcNs recorded_t0) {
    recorded_t0_ = recorded_t0;
    wall_t0_ = clock_.now();
  }
  // The wall time at which recorded time t is due (now, for as-fast-as-possible).
  core::UtcNs wall_for(core::UtcNs recorded) const {
    if (speed_ <= 0) return clock_.now();
    return wall_t0_ +
           static_cast<core::UtcNs>(static_cast<double>(recorded - recorded_t0_) / speed_);
  }
  // Waits until recorded time t is due and returns that wall time. With `between`, the wait is
  // cut into slices of at most `slice_ns`, and `between` runs after each (a long gap in the
  // recorded times must not starve a service loop); it returns false to stop waiting early.
  core::UtcNs wait_until(core::UtcNs recorded, core::UtcNs slice_ns = 0,
                         const std::function<bool()>& between = {}) {
    const core::UtcNs w = wall_for(recorded);
    if (speed_ <= 0) return w;
    if (!between || slice_ns <= 0) {
      sleeper_.sleep_until(w);
      return w;
    }
    while (clock_.now() < w) {
      sleeper_.sleep_until(std::min(w, clock_.now() + slice_ns));
      if (!between()) break;
    }
    return w;
  }
  double speed() const { return speed_; }

 private:
  const core::Clock& clock_;
  Sleeper& sleeper_;
  double speed_;
  core::UtcNs recorded_t0_ = 0;
  core::UtcNs wall_t0_ = 0;
};

}  // namespace aotrack::runtime
