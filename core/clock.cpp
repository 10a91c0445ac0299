#include "core/clock.h"

#include <chrono>

namespace aotrack::core {

UtcNs SystemClock::now() const {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace aotrack::core
