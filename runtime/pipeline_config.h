#pragma once
// Configuration and bookkeeping types of the frame pipeline runtime (runtime/frame_pipeline.h).

#include <array>
#include <atomic>
#include <cstdint>
#include <string>

#include "core/time.h"
#include "runtime/latency_histogram.h"

namespace aotrack::runtime {

// What to do with a new frame when the input queue is full.
enum class DropPolicy {
  kDropNewest,  // reject the new frame
  kDropOldest,  // discard the oldest waiting frame and queue the new one (freshest data wins)
};

struct PipelineConfig {
  int threads = 2;                         // TBB arena size: worker threads for the stages
  int max_in_flight = 2;                   // frames inside the stages at once
  int input_queue_capacity = 4;            // frames waiting to enter (lock-free bounded queue)
  std::int64_t deadline_ns = 100'000'000;  // per frame, from its capture time
  DropPolicy drop_policy = DropPolicy::kDropOldest;
  // Degrade before dropping: skip differencing for a frame that has less than this left before
  // its deadline when it reaches the detectors. 0 disables degrading.
  std::int64_t degrade_slack_ns = 0;
  bool sequential = false;  // deterministic mode: every stage runs in submit() on the caller

  // Every violated constraint, named with its allowed range; empty when valid.
  std::string validate() const;
};

enum class Stage : int { kDecode = 0, kFlare, kMorph, kDiff, kFusion, kTrack, kCount };
constexpr int kStageCount = static_cast<int>(Stage::kCount);
const char* stage_name(Stage s);

enum class FrameFate {
  kCompleted,  // every stage ran (differencing possibly skipped: degraded)
  kLate,       // a stage found it past its deadline; later stages did not run
  kFailed,     // decode failed, or a stage threw; later stages did not run
};
const char* fate_name(FrameFate f);

// Per-frame bookkeeping that travels with the payload.
struct FrameTicket {
  std::uint64_t seq = 0;           // order of entry into the stages, contiguous from 0
  std::uint64_t source_index = 0;  // index given by the source (frame number)
  core::UtcNs capture_utc = 0;
  core::UtcNs deadline_utc = 0;
  core::UtcNs admitted_utc = 0;  // when it left the input queue for the stages (threaded mode)
  bool degraded = false;         // differencing skipped to meet the deadline
  FrameFate fate = FrameFate::kCompleted;
  Stage late_at = Stage::kCount;  // stage that found the frame late
  std::string failure;            // why, when kFailed ("<stage>: <reason>")
};

// Always-on counters. All members are safe to read while the pipeline runs.
struct StageCounters {
  LatencyHistogram latency;              // time inside the stage
  std::atomic<std::uint64_t> ran{0};     // frames processed
  std::atomic<std::uint64_t> late{0};    // frames found past their deadline here
  std::atomic<std::uint64_t> errors{0};  // frames on which the stage threw (then failed)
  std::atomic<std::int64_t> waiting{0};  // frames sent to the stage and not yet started
  std::atomic<std::int64_t> waiting_max{0};
};

struct PipelineCounters {
  std::array<StageCounters, kStageCount> stages;
  LatencyHistogram end_to_end;  // capture -> sink, frames that completed
  std::atomic<std::uint64_t> submitted{0};
  std::atomic<std::uint64_t> accepted{0};       // entered the input queue
  std::atomic<std::uint64_t> dropped_input{0};  // dropped at the input queue (policy)
  std::atomic<std::uint64_t> dropped_late{0};   // dropped at the sink point as late
  std::atomic<std::uint64_t> failed{0};
  std::atomic<std::uint64_t> completed{0};
  std::atomic<std::uint64_t> degraded{0};
  // Of dropped_late: refused when leaving the input queue, since less time was left than the
  // recent service time (admission to sink) of completed frames.
  std::atomic<std::uint64_t> refused_admission{0};
  std::atomic<std::int64_t> service_ema_ns{0};  // that service time, moving average (1/8)
  std::atomic<std::uint64_t> finished{0};       // reached the sink (completed + late + failed)
  std::atomic<std::int64_t> input_depth_max{0};
};

// A plain copy of the counters for reporting.
struct StageReport {
  std::string name;
  LatencySummary latency;
  std::uint64_t ran = 0;
  std::uint64_t late = 0;
  std::uint64_t errors = 0;
  std::int64_t waiting = 0;
  std::int64_t waiting_max = 0;
};
struct PipelineReport {
  std::array<StageReport, kStageCount> stages;
  LatencySummary end_to_end;
  std::uint64_t submitted = 0, accepted = 0, dropped_input = 0, dropped_late = 0, failed = 0,
                completed = 0, degraded = 0, refused_admission = 0, finished = 0;
  std::int64_t input_depth = 0, input_depth_max = 0, in_flight = 0;
};
PipelineReport make_report(const PipelineCounters& c, std::int64_t input_depth,
                           std::int64_t in_flight);

// Keeps a running maximum.
inline void update_max(std::atomic<std::int64_t>& m, std::int64_t v) {
  std::int64_t prev = m.load(std::memory_order_relaxed);
  while (v > prev && !m.compare_exchange_weak(prev, v, std::memory_order_relaxed)) {
  }
}

}  // namespace aotrack::runtime
