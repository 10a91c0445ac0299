#include <chrono>
#include <string>

#include "app/run_feed.h"

namespace aotrack::app {

FeedResult feed_live(FeedContext& ctx, capture::FrameSource& source, const LiveFeedOptions& opt,
                     LiveFeedCounters& counters) {
  FeedResult res;
  std::int64_t index = 0;
  bool was_connected = true;
  core::UtcNs last_meta_prune = 0;
  while (ctx.max_frames == 0 || index < ctx.max_frames) {
    if (ctx.stop_requested()) {
      res.stopped_early = true;
      break;
    }
    ctx.service_tick();
    auto next = source.next(std::chrono::milliseconds(100));
    if (!next) {
      res.failure = next.error().message;
      break;
    }
    const capture::SourceStats st = source.stats();
    if (st.connected != was_connected) {
      if (st.connected) {
        spdlog::info("camera {} connected again ({} reconnects)", source.describe(),
                     st.reconnects);
      } else {
        spdlog::warn("camera {} lost; reconnecting", source.describe());
      }
      was_connected = st.connected;
    }
    if (!*next) continue;  // no frame within the timeout, or away
    capture::CapturedFrame& f = **next;
    if (f.image.cols != opt.width || f.image.rows != opt.height || f.image.type() != CV_8UC1) {
      ++counters.size_mismatch;
      ctx.log.warn("size", "camera frame " + std::to_string(f.image.cols) + "x" +
                               std::to_string(f.image.rows) + " does not match the camera model " +
                               std::to_string(opt.width) + "x" + std::to_string(opt.height) +
                               " (8-bit mono); not processed");
      continue;
    }
    const core::UtcNs now = ctx.clock.now();
    core::UtcNs capture_utc = f.utc_ns;
    if (capture_utc > now || now - capture_utc > opt.max_capture_age_ns) {
      ++counters.clock_replaced;
      ctx.log.warn("clock", "camera timestamp " + core::format_utc(capture_utc) +
                                " is not plausible against the host clock " +
                                core::format_utc(now) + "; using the receive time");
      capture_utc = now;
    }
    if (capture_utc - last_meta_prune > core::kNsPerSecond) {
      ctx.meta.drop_before(capture_utc - opt.meta_history_ns);
      last_meta_prune = capture_utc;
    }
    std::vector<cv::Mat> images{std::move(f.image)};
    ctx.pipeline.submit(ctx.chain.make_live_set(index, capture_utc, std::move(images)),
                        capture_utc, f.sequence);
    ++index;
    ++res.frames_submitted;
  }
  return res;
}

}  // namespace aotrack::app
