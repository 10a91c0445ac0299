#include "runtime/pacer.h"

#include <cerrno>
#include <ctime>

namespace aotrack::runtime {

void RealSleeper::sleep_until(core::UtcNs wall) {
  if (stop_ != nullptr) {
    stop_->wait_until(wall);
    return;
  }
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(wall / core::kNsPerSecond);
  ts.tv_nsec = static_cast<long>(wall % core::kNsPerSecond);
  if (ts.tv_nsec < 0) {
    ts.tv_nsec += core::kNsPerSecond;
    --ts.tv_sec;
  }
  while (clock_nanosleep(CLOCK_REALTIME, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace aotrack::runtime
