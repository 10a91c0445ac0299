#pragma once
// A stop request that wakes whoever waits for it: the replay pacer's wait across a gap in the
// recorded times ends the moment SIGINT/SIGTERM arrives, however long the gap. Thread-safe;
// request() may come from any thread (the signal-watching one), once or many times.

#include <condition_variable>
#include <mutex>

#include "core/clock.h"

namespace aotrack::runtime {

class StopSignal {
 public:
  void request();
  bool requested() const;
  // Waits until CLOCK_REALTIME reaches `wall` or a stop is requested; true when it stopped.
  bool wait_until(core::UtcNs wall) const;

 private:
  mutable std::mutex m_;
  mutable std::condition_variable cv_;
  bool stop_ = false;
};

}  // namespace aotrack::runtime
