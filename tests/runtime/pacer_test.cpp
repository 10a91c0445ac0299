#include "runtime/pacer.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace aotrack::runtime {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(Pacer, RealTimeMapsRecordedOntoWallTime) {
  core::ManualClock clock(5'000 * kMs);
  ManualSleeper sleeper(clock);
  Pacer p(clock, sleeper, 1.0);
  p.start(1'000 * kMs);
  EXPECT_EQ(p.wall_for(1'100 * kMs), 5'100 * kMs);
  EXPECT_EQ(p.wait_until(1'250 * kMs), 5'250 * kMs);
  EXPECT_EQ(clock.now(), 5'250 * kMs);
  // An event already due does not move time backwards.
  EXPECT_EQ(p.wait_until(1'200 * kMs), 5'200 * kMs);
  EXPECT_EQ(clock.now(), 5'250 * kMs);
}

TEST(Pacer, SpeedFactorAndAsFastAsPossible) {
  core::ManualClock clock(0);
  ManualSleeper sleeper(clock);
  Pacer fast(clock, sleeper, 4.0);
  fast.start(0);
  EXPECT_EQ(fast.wait_until(400 * kMs), 100 * kMs);
  Pacer max(clock, sleeper, 0.0);
  max.start(0);
  const core::UtcNs before = clock.now();
  EXPECT_EQ(max.wait_until(10'000 * kMs), before);  // never waits
  EXPECT_EQ(clock.now(), before);
}

TEST(RealSleeper, ReturnsAtOnceForAPastTime) {
  core::SystemClock clock;
  RealSleeper s;
  const core::UtcNs t = clock.now();
  s.sleep_until(t - kMs);
  EXPECT_GE(clock.now(), t);
}

// A long wait is cut into slices with the caller's work between them, and the caller can end it.
TEST(Pacer, SlicedWaitRunsBetweenSlicesAndStopsWhenAsked) {
  core::ManualClock clock(0);
  ManualSleeper sleeper(clock);
  Pacer p(clock, sleeper, 1.0);
  p.start(0);
  int ticks = 0;
  EXPECT_EQ(p.wait_until(2'100 * kMs, 500 * kMs, [&] { return ++ticks > 0; }), 2'100 * kMs);
  EXPECT_EQ(ticks, 5);  // 500, 1000, 1500, 2000, 2100 ms
  EXPECT_EQ(clock.now(), 2'100 * kMs);
  ticks = 0;
  p.wait_until(10'000 * kMs, 500 * kMs, [&] { return ++ticks < 3; });
  EXPECT_EQ(ticks, 3);
  EXPECT_EQ(clock.now(), 3'600 * kMs);  // stopped after the third slice
}

// A wait for a day ends as soon as a stop is requested from another thread (the replay across a
// 24 h gap in the frame times, interrupted by SIGTERM). Were the wake-up lost, the test would hang
// until ctest's timeout.
TEST(StopSignal, WakesARealTimeWaitAtOnce) {
  StopSignal stop;
  RealSleeper sleeper(&stop);
  core::SystemClock clock;
  const core::UtcNs in_a_day = clock.now() + 86'400'000 * kMs;
  std::thread requester([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    stop.request();
  });
  sleeper.sleep_until(in_a_day);
  requester.join();
  EXPECT_TRUE(stop.requested());
  EXPECT_LT(clock.now(), in_a_day);
  // Once requested, waits return at once and say so.
  EXPECT_TRUE(stop.wait_until(in_a_day));
}

TEST(StopSignal, AWaitWithoutAStopRunsToItsTime) {
  StopSignal stop;
  core::SystemClock clock;
  const core::UtcNs soon = clock.now() + 20 * kMs;
  EXPECT_FALSE(stop.wait_until(soon));
  EXPECT_GE(clock.now(), soon);
}

}  // namespace
}  // namespace aotrack::runtime
