// A background thread's priority: raised nice value for that thread alone, never lowered back.
#include "runtime/thread_priority.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <thread>

namespace aotrack::runtime {
namespace {

int my_nice() { return ::getpriority(PRIO_PROCESS, static_cast<id_t>(::syscall(SYS_gettid))); }

TEST(ThreadPriority, RaisesTheCallingThreadsNiceValueOnly) {
  const int before = my_nice();
  ASSERT_LT(before, kBackgroundNice) << "the test runs at background priority already";
  int inside = 0, after_lower_request = 0;
  bool ok = false, ok_again = false;
  std::thread t([&] {
    ok = lower_this_thread_priority();
    inside = my_nice();
    ok_again = lower_this_thread_priority(before);  // asks for less: nothing changes
    after_lower_request = my_nice();
  });
  t.join();
  EXPECT_TRUE(ok);
  EXPECT_EQ(inside, kBackgroundNice);
  EXPECT_TRUE(ok_again);
  EXPECT_EQ(after_lower_request, kBackgroundNice);
  EXPECT_EQ(my_nice(), before);  // the calling thread of the test is untouched
}

}  // namespace
}  // namespace aotrack::runtime
