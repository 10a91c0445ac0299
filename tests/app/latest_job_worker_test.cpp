// The preview encoders' mailbox: every offered job is either done or refused (never queued, never
// lost without a count), one job runs at a time, and a pending job is finished at stop. Labelled
// tsan: offers race the worker.
#include "app/latest_job_worker.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <thread>

namespace aotrack::app {
namespace {

TEST(LatestJobWorker, EveryJobIsDoneOrRefusedAndNoneQueues) {
  std::atomic<int> done{0}, sum{0}, in_work{0}, overlap{0};
  int accepted = 0, refused = 0, accepted_sum = 0;
  {
    LatestJobWorker<int> w;
    w.start([&](int& v) {
      if (in_work.fetch_add(1) != 0) ++overlap;
      ::usleep(200);
      sum += v;
      ++done;
      in_work.fetch_sub(1);
    });
    for (int i = 1; i <= 2000; ++i) {
      if (w.offer(i)) {
        ++accepted;
        accepted_sum += i;
      } else {
        ++refused;
      }
    }
    w.stop();                  // the pending job, if any, is done first
    EXPECT_FALSE(w.offer(1));  // stopped: refused
  }
  EXPECT_EQ(accepted + refused, 2000);
  EXPECT_GT(accepted, 0);
  EXPECT_GT(refused, 0);  // offered far faster than done
  EXPECT_EQ(done.load(), accepted);
  EXPECT_EQ(sum.load(), accepted_sum);
  EXPECT_EQ(overlap.load(), 0);  // one job at a time
}

}  // namespace
}  // namespace aotrack::app
