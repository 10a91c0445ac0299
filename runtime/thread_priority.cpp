#include "runtime/thread_priority.h"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>

namespace aotrack::runtime {

bool lower_this_thread_priority(int nice) {
  // PRIO_PROCESS with a thread id addresses that thread alone (Linux, setpriority(2) NOTES).
  const auto tid = static_cast<id_t>(::syscall(SYS_gettid));
  errno = 0;
  const int now = ::getpriority(PRIO_PROCESS, tid);
  if (errno != 0) return false;
  if (now >= nice) return true;
  return ::setpriority(PRIO_PROCESS, tid, nice) == 0;
}

}  // namespace aotrack::runtime
