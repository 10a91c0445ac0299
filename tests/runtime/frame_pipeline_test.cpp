#include "runtime/frame_pipeline.h"

#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

namespace aotrack::runtime {
namespace {

constexpr std::int64_t kMs = 1'000'000;

struct Payload {
  int value = 0;
  bool morph_ran = false;
  bool diff_ran = false;
  bool fused = false;
};
using Frame = PipelineFrame<Payload>;

// Records what every stage saw. Stage order checks use the serial stages only.
struct Recorder {
  std::mutex m;
  std::vector<std::uint64_t> flare_order, track_order, sink_order, input_drops;
  std::vector<FrameFate> sink_fates;
  std::vector<bool> sink_degraded;
};

PipelineStages<Payload> make_stages(Recorder& rec) {
  PipelineStages<Payload> s;
  s.decode = [](Frame& f, std::string& err) {
    if (f.data.value < 0) {
      err = "corrupt frame";
      return false;
    }
    return true;
  };
  s.flare = [&rec](Frame& f) { rec.flare_order.push_back(f.ticket.source_index); };
  s.detect_morph = [](Frame& f) { f.data.morph_ran = true; };
  s.detect_diff = [](Frame& f) { f.data.diff_ran = true; };
  s.fuse = [](Frame& f) { f.data.fused = f.data.morph_ran; };
  s.track = [&rec](Frame& f) {
    EXPECT_TRUE(f.data.fused);
    rec.track_order.push_back(f.ticket.source_index);
  };
  s.sink = [&rec](const Frame& f) {
    std::lock_guard<std::mutex> l(rec.m);
    rec.sink_order.push_back(f.ticket.source_index);
    rec.sink_fates.push_back(f.ticket.fate);
    rec.sink_degraded.push_back(f.ticket.degraded);
  };
  s.dropped_at_input = [&rec](const FrameTicket& t) {
    std::lock_guard<std::mutex> l(rec.m);
    rec.input_drops.push_back(t.source_index);
  };
  return s;
}

std::vector<std::uint64_t> iota_vec(std::uint64_t n) {
  std::vector<std::uint64_t> v(n);
  for (std::uint64_t i = 0; i < n; ++i) v[i] = i;
  return v;
}

TEST(FramePipeline, SequentialModeRunsEveryStageInOrder) {
  core::ManualClock clock(1000 * kMs);
  Recorder rec;
  PipelineConfig cfg;
  cfg.sequential = true;
  FramePipeline<Payload> p(cfg, make_stages(rec), clock);
  for (std::uint64_t i = 0; i < 10; ++i) EXPECT_TRUE(p.submit({}, clock.now(), i));
  EXPECT_EQ(rec.sink_order, iota_vec(10));
  EXPECT_EQ(rec.track_order, iota_vec(10));
  const PipelineReport r = p.report();
  EXPECT_EQ(r.completed, 10u);
  EXPECT_EQ(r.stages[static_cast<int>(Stage::kDiff)].ran, 10u);
  EXPECT_EQ(r.end_to_end.count, 10u);
}

TEST(FramePipeline, ThreadedModeKeepsOrderAndRunsBothDetectors) {
  core::ManualClock clock(1000 * kMs);
  Recorder rec;
  PipelineConfig cfg;
  cfg.threads = 2;
  cfg.max_in_flight = 3;
  cfg.input_queue_capacity = 256;
  auto stages = make_stages(rec);
  stages.track = [&rec](Frame& f) {
    EXPECT_TRUE(f.data.morph_ran);
    EXPECT_TRUE(f.data.diff_ran);
    rec.track_order.push_back(f.ticket.source_index);
  };
  FramePipeline<Payload> p(cfg, stages, clock);
  for (std::uint64_t i = 0; i < 200; ++i) p.submit({}, clock.now(), i);
  p.drain();
  EXPECT_EQ(rec.flare_order, iota_vec(200));
  EXPECT_EQ(rec.track_order, iota_vec(200));
  EXPECT_EQ(rec.sink_order, iota_vec(200));
  const PipelineReport r = p.report();
  EXPECT_EQ(r.finished, 200u);
  EXPECT_EQ(r.completed, 200u);
  EXPECT_EQ(r.in_flight, 0);
  EXPECT_LE(r.stages[0].waiting_max, cfg.max_in_flight);
}

TEST(FramePipeline, LateFrameIsDroppedAtTheSinkAndCounted) {
  core::ManualClock clock(1000 * kMs);
  Recorder rec;
  PipelineConfig cfg;
  cfg.sequential = true;
  cfg.deadline_ns = 100 * kMs;
  auto stages = make_stages(rec);
  // Frame 3's flare stage is slow: 150 ms on the injected clock.
  stages.flare = [&](Frame& f) {
    rec.flare_order.push_back(f.ticket.source_index);
    if (f.ticket.source_index == 3) clock.advance(150 * kMs);
  };
  FramePipeline<Payload> p(cfg, stages, clock);
  for (std::uint64_t i = 0; i < 6; ++i) {
    p.submit({}, clock.now(), i);
    clock.advance(10 * kMs);
  }
  EXPECT_EQ(rec.sink_order, iota_vec(6));
  EXPECT_EQ(rec.sink_fates[3], FrameFate::kLate);
  EXPECT_EQ(std::count(rec.sink_fates.begin(), rec.sink_fates.end(), FrameFate::kLate), 1);
  // Never half-processed: the tracker did not see frame 3.
  EXPECT_EQ(rec.track_order, (std::vector<std::uint64_t>{0, 1, 2, 4, 5}));
  const PipelineReport r = p.report();
  EXPECT_EQ(r.dropped_late, 1u);
  EXPECT_EQ(r.completed, 5u);
  // Both detectors noticed it (each checks); the drop is counted once.
  EXPECT_EQ(r.stages[static_cast<int>(Stage::kMorph)].late, 1u);
  EXPECT_EQ(r.stages[static_cast<int>(Stage::kDiff)].late, 1u);
}

TEST(FramePipeline, RefusesAtAdmissionAFrameWithLessTimeLeftThanTheServiceTime) {
  core::ManualClock clock(1000 * kMs);
  Recorder rec;
  PipelineConfig cfg;
  cfg.threads = 2;
  cfg.deadline_ns = 100 * kMs;
  cfg.degrade_slack_ns = 0;
  std::atomic<int> decoded{0};
  auto stages = make_stages(rec);
  stages.decode = [&](Frame&, std::string&) {
    ++decoded;
    return true;
  };
  // Every frame takes 60 ms on the injected clock from admission to the sink.
  stages.flare = [&](Frame& f) {
    rec.flare_order.push_back(f.ticket.source_index);
    clock.advance(60 * kMs);
  };
  FramePipeline<Payload> p(cfg, stages, clock);
  p.submit({}, clock.now(), 0);  // 100 ms left: admitted, completes; service time 60 ms
  p.drain();
  p.submit({}, clock.now() - 50 * kMs, 1);  // 50 ms left < 60 ms: refused, no work done
  p.drain();
  p.submit({}, clock.now() - 30 * kMs, 2);  // 70 ms left: admitted, completes
  p.drain();
  EXPECT_EQ(rec.sink_order, iota_vec(3));
  EXPECT_EQ(rec.sink_fates, (std::vector<FrameFate>{FrameFate::kCompleted, FrameFate::kLate,
                                                    FrameFate::kCompleted}));
  EXPECT_EQ(decoded.load(), 2);
  EXPECT_EQ(rec.flare_order, (std::vector<std::uint64_t>{0, 2}));
  const PipelineReport r = p.report();
  EXPECT_EQ(r.refused_admission, 1u);
  EXPECT_EQ(r.dropped_late, 1u);
  EXPECT_EQ(r.stages[static_cast<int>(Stage::kDecode)].late, 1u);
}

TEST(FramePipeline, AdmissionIsOpenWhileTheServiceTimeExceedsTheDeadline) {
  core::ManualClock clock(1000 * kMs);
  Recorder rec;
  PipelineConfig cfg;
  cfg.threads = 2;
  cfg.deadline_ns = 100 * kMs;
  cfg.degrade_slack_ns = 0;
  auto stages = make_stages(rec);
  // Frame 0 is slow in the tracker (after every deadline check but the tracker's own): it
  // completes at 120 ms, a service time above the deadline.
  stages.track = [&](Frame& f) {
    rec.track_order.push_back(f.ticket.source_index);
    if (f.ticket.source_index == 0) clock.advance(120 * kMs);
  };
  FramePipeline<Payload> p(cfg, stages, clock);
  p.submit({}, clock.now(), 0);
  p.drain();
  p.submit({}, clock.now() - 50 * kMs, 1);  // admitted: the estimate cannot be met by anyone
  p.drain();
  EXPECT_EQ(rec.sink_fates, (std::vector<FrameFate>(2, FrameFate::kCompleted)));
  EXPECT_EQ(p.report().refused_admission, 0u);
}

TEST(FramePipeline, DegradesBySkippingDifferencingBeforeDropping) {
  core::ManualClock clock(0);
  Recorder rec;
  PipelineConfig cfg;
  cfg.sequential = true;
  cfg.deadline_ns = 100 * kMs;
  cfg.degrade_slack_ns = 50 * kMs;
  auto stages = make_stages(rec);
  stages.flare = [&](Frame& f) {
    if (f.ticket.source_index == 1) clock.advance(60 * kMs);  // 40 ms left < 50 ms slack
  };
  FramePipeline<Payload> p(cfg, stages, clock);
  for (std::uint64_t i = 0; i < 3; ++i) p.submit({}, clock.now(), i);
  EXPECT_EQ(rec.sink_fates, (std::vector<FrameFate>(3, FrameFate::kCompleted)));
  EXPECT_EQ(rec.sink_degraded, (std::vector<bool>{false, true, false}));
  const PipelineReport r = p.report();
  EXPECT_EQ(r.degraded, 1u);
  EXPECT_EQ(r.stages[static_cast<int>(Stage::kDiff)].ran, 2u);
}

TEST(FramePipeline, DecodeFailureReachesTheSinkAsFailed) {
  core::ManualClock clock(0);
  Recorder rec;
  PipelineConfig cfg;
  cfg.sequential = true;
  FramePipeline<Payload> p(cfg, make_stages(rec), clock);
  p.submit({0}, 0, 0);
  p.submit({-1}, 0, 1);
  p.submit({0}, 0, 2);
  EXPECT_EQ(rec.sink_fates[1], FrameFate::kFailed);
  EXPECT_EQ(p.report().failed, 1u);
  EXPECT_EQ(rec.track_order, (std::vector<std::uint64_t>{0, 2}));
}

// A stage that throws (as OpenCV does on an input it cannot take) fails that frame only: it is
// counted as failed and as the stage's error, the sink sees why, and the next frames run. Both
// modes, and each kind of stage: serial (flare), concurrent (a detector), parallel (fusion).
TEST(FramePipeline, AStageExceptionFailsTheFrameNotTheProcess) {
  for (const bool sequential : {true, false}) {
    for (const Stage thrower : {Stage::kFlare, Stage::kMorph, Stage::kFusion}) {
      core::ManualClock clock(0);
      Recorder rec;
      std::vector<std::string> failures;
      PipelineStages<Payload> st = make_stages(rec);
      auto maybe_throw = [thrower](Stage s, const Frame& f) {
        if (s == thrower && f.data.value == 7) throw std::runtime_error("inv_scale_x > 0");
      };
      st.flare = [&rec, maybe_throw](Frame& f) {
        maybe_throw(Stage::kFlare, f);
        rec.flare_order.push_back(f.ticket.source_index);
      };
      st.detect_morph = [maybe_throw](Frame& f) {
        maybe_throw(Stage::kMorph, f);
        f.data.morph_ran = true;
      };
      st.fuse = [maybe_throw](Frame& f) {
        maybe_throw(Stage::kFusion, f);
        f.data.fused = f.data.morph_ran;
      };
      st.sink = [&rec, &failures](const Frame& f) {
        std::lock_guard<std::mutex> l(rec.m);
        rec.sink_fates.push_back(f.ticket.fate);
        failures.push_back(f.ticket.failure);
      };
      PipelineConfig cfg;
      cfg.sequential = sequential;
      {
        FramePipeline<Payload> p(cfg, st, clock);
        for (int i = 0; i < 3; ++i) p.submit({i == 1 ? 7 : 0}, 0, static_cast<std::uint64_t>(i));
        p.drain();
        const PipelineReport r = p.report();
        SCOPED_TRACE(std::string(stage_name(thrower)) + (sequential ? " sequential" : " threaded"));
        EXPECT_EQ(r.failed, 1u);
        EXPECT_EQ(r.completed, 2u);
        EXPECT_EQ(r.stages[static_cast<int>(thrower)].errors, 1u);
        ASSERT_EQ(rec.sink_fates.size(), 3u);
        EXPECT_EQ(rec.sink_fates[1], FrameFate::kFailed);
        EXPECT_EQ(failures[1], std::string(stage_name(thrower)) + ": inv_scale_x > 0");
        EXPECT_EQ(rec.track_order, (std::vector<std::uint64_t>{0, 2}));
      }
    }
  }
}

// Holds the decode stage until released, so the input queue fills deterministically.
struct Gate {
  std::mutex m;
  std::condition_variable cv;
  bool open = false;
  int entered = 0;
  void wait() {
    std::unique_lock<std::mutex> l(m);
    ++entered;
    cv.notify_all();
    cv.wait(l, [&] { return open; });
  }
  void wait_entered(int n) {
    std::unique_lock<std::mutex> l(m);
    cv.wait(l, [&] { return entered >= n; });
  }
  void release() {
    std::lock_guard<std::mutex> l(m);
    open = true;
    cv.notify_all();
  }
};

void run_drop_policy(DropPolicy policy, std::vector<std::uint64_t> expected_dropped) {
  core::ManualClock clock(0);
  Recorder rec;
  Gate gate;
  PipelineConfig cfg;
  cfg.threads = 2;
  cfg.max_in_flight = 1;
  cfg.input_queue_capacity = 2;
  cfg.drop_policy = policy;
  auto stages = make_stages(rec);
  stages.decode = [&gate](Frame& f, std::string&) {
    if (f.ticket.source_index == 0) gate.wait();
    return true;
  };
  FramePipeline<Payload> p(cfg, stages, clock);
  p.submit({}, 0, 0);
  gate.wait_entered(1);  // frame 0 is inside decode; the queue (capacity 2) is empty
  EXPECT_TRUE(p.submit({}, 0, 1));
  EXPECT_TRUE(p.submit({}, 0, 2));
  const bool accepted = p.submit({}, 0, 3);  // queue full
  EXPECT_EQ(accepted, policy == DropPolicy::kDropOldest);
  gate.release();
  p.drain();
  EXPECT_EQ(rec.input_drops, expected_dropped);
  const PipelineReport r = p.report();
  EXPECT_EQ(r.dropped_input, 1u);
  EXPECT_EQ(r.finished, 3u);
  EXPECT_EQ(r.input_depth_max, 2);
}

TEST(FramePipeline, DropNewestRejectsTheNewFrame) { run_drop_policy(DropPolicy::kDropNewest, {3}); }
TEST(FramePipeline, DropOldestDiscardsTheOldestWaitingFrame) {
  run_drop_policy(DropPolicy::kDropOldest, {1});
}

TEST(FramePipeline, ThreadedLatenessInvariants) {
  // Slow stages on the injected clock in threaded mode: whatever the interleaving, every
  // accepted frame reaches the sink exactly once, in order, and late frames never reach track.
  core::ManualClock clock(0);
  Recorder rec;
  PipelineConfig cfg;
  cfg.threads = 2;
  cfg.max_in_flight = 2;
  cfg.input_queue_capacity = 64;
  cfg.deadline_ns = 100 * kMs;
  auto stages = make_stages(rec);
  stages.detect_morph = [&clock](Frame& f) {
    f.data.morph_ran = true;
    if (f.ticket.source_index % 7 == 3) clock.advance(120 * kMs);
  };
  FramePipeline<Payload> p(cfg, stages, clock);
  for (std::uint64_t i = 0; i < 60; ++i) p.submit({}, clock.now(), i);
  p.drain();
  EXPECT_EQ(rec.sink_order, iota_vec(60));
  const PipelineReport r = p.report();
  EXPECT_EQ(r.finished, 60u);
  EXPECT_EQ(r.completed + r.dropped_late, 60u);
  EXPECT_GE(r.dropped_late, 1u);
  EXPECT_EQ(rec.track_order.size(), r.completed);
}

TEST(PipelineConfig, ValidationNamesTheField) {
  PipelineConfig c;
  EXPECT_TRUE(c.validate().empty());
  c.max_in_flight = 0;
  c.deadline_ns = 10;
  const std::string e = c.validate();
  EXPECT_NE(e.find("max_in_flight"), std::string::npos);
  EXPECT_NE(e.find("deadline_ns"), std::string::npos);
}

}  // namespace
}  // namespace aotrack::runtime
