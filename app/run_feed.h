#pragma once
// The two ways `aotrack run` feeds frames into its pipeline: a recorded flight replayed on its
// own clock (with its meta streams beside the frames), or a live camera. Both run on the calling
// thread (the capture thread) and return when the input ends, a stop is requested, the frame
// limit is reached, or the live source fails for good.

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "app/rate_limited_log.h"
#include "capture/frame_source.h"
#include "core/clock.h"
#include "pipeline/frame_chain.h"
#include "pipeline/shared_meta_feed.h"
#include "runtime/frame_pipeline.h"
#include "runtime/stop_signal.h"
#include "sequence/replay_schedule.h"
#include "sequence/sequence_loader.h"

namespace aotrack::app {

struct FeedContext {
  runtime::FramePipeline<pipeline::FrameSet>& pipeline;
  const pipeline::FrameChain& chain;
  pipeline::SharedMetaFeed& meta;
  const core::Clock& clock;
  RateLimitedLog& log;
  std::function<bool()> stop_requested;
  std::function<void()> service_tick;         // SIGHUP reload, watchdog: called between inputs
  std::int64_t max_frames = 0;                // 0: no limit
  const runtime::StopSignal* stop = nullptr;  // wakes the replay's waits at once (optional)
};

struct FeedResult {
  std::uint64_t frames_submitted = 0;
  bool stopped_early = false;  // a stop request ended it
  std::string failure;         // non-empty: the source failed for good (the message says why)
};

// Replay at `speed` (1 = real time, 0 = as fast as possible: waits for room in the input queue
// instead of dropping). Meta samples are pushed `meta_lead_ns` ahead of their recorded time, as
// on board where attitude and GPS arrive while a frame is being exposed and read out.
struct ReplayFeedOptions {
  double speed = 1.0;
  int input_queue_capacity = 4;
  std::int64_t meta_lead_ns = 200'000'000;
  std::string lead_camera;  // frame sets are driven by this camera's frames
};
FeedResult feed_replay(FeedContext& ctx, const sequence::LoadedSequence& seq,
                       std::vector<sequence::ReplayEvent> events, const ReplayFeedOptions& opt);

// Live: frames from `source` for the chain's first camera, which they must match in size (a
// mismatch is counted and logged, not processed). The deadline runs from the frame's capture
// time; a capture time that is not plausible against the host clock (in the future, or older
// than `max_capture_age_ns`) is replaced by the receive time, counted and logged.
struct LiveFeedOptions {
  int width = 0, height = 0;  // the camera model's size
  std::int64_t max_capture_age_ns = 2'000'000'000;
  std::int64_t meta_history_ns = 10'000'000'000;  // meta older than this is forgotten
};
struct LiveFeedCounters {  // written by the capture thread, read by the status server
  std::atomic<std::uint64_t> size_mismatch{0};
  std::atomic<std::uint64_t> clock_replaced{0};
};
FeedResult feed_live(FeedContext& ctx, capture::FrameSource& source, const LiveFeedOptions& opt,
                     LiveFeedCounters& counters);

}  // namespace aotrack::app
