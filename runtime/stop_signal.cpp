#include "runtime/stop_signal.h"

#include <chrono>

namespace aotrack::runtime {

void StopSignal::request() {
  {
    std::lock_guard<std::mutex> l(m_);
    stop_ = true;
  }
  cv_.notify_all();
}

bool StopSignal::requested() const {
  std::lock_guard<std::mutex> l(m_);
  return stop_;
}

bool StopSignal::wait_until(core::UtcNs wall) const {
  // system_clock is CLOCK_REALTIME, the scale of core::SystemClock; libstdc++ waits on it with
  // pthread_cond_clockwait, so a clock step does not stretch the wait.
  const std::chrono::system_clock::time_point until{
      std::chrono::duration_cast<std::chrono::system_clock::duration>(
          std::chrono::nanoseconds(wall))};
  std::unique_lock<std::mutex> l(m_);
  return cv_.wait_until(l, until, [this] { return stop_; });
}

}  // namespace aotrack::runtime
