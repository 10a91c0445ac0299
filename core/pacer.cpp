#include "core/pacer.h"

#include <cerrno>
#include <ctime>

namespace aotrack::core {

void RealSleeper::sleep_until(UtcNs wall) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(wall / kNsPerSecond);
  ts.tv_nsec = static_cast<long>(wall % kNsPerSecond);
  if (ts.tv_nsec < 0) {
    ts.tv_nsec += kNsPerSecond;
    --ts.tv_sec;
  }
  while (clock_nanosleep(CLOCK_REALTIME, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace aotrack::core
