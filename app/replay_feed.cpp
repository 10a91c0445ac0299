#include <algorithm>
#include <chrono>
#include <map>
#include <thread>

#include "app/run_feed.h"
#include "runtime/pacer.h"

namespace aotrack::app {
namespace {
constexpr core::UtcNs kServiceSliceNs = 500'000'000;
}  // namespace

FeedResult feed_replay(FeedContext& ctx, const sequence::LoadedSequence& seq,
                       std::vector<sequence::ReplayEvent> events, const ReplayFeedOptions& opt) {
  FeedResult res;
  if (events.empty()) return res;
  // Rows of the lead camera's frame table that form sets (all of them up to --max-frames).
  const std::size_t sets = ctx.chain.size();
  for (auto& e : events) {
    if (e.kind != sequence::ReplayEvent::Kind::kFrame) e.recorded_utc -= opt.meta_lead_ns;
  }
  std::stable_sort(events.begin(), events.end(),
                   [](const auto& x, const auto& y) { return x.recorded_utc < y.recorded_utc; });
  runtime::RealSleeper sleeper(ctx.stop);
  runtime::Pacer pacer(ctx.clock, sleeper, opt.speed);
  pacer.start(events.front().recorded_utc);
  for (const sequence::ReplayEvent& e : events) {
    if (ctx.stop_requested()) {
      res.stopped_early = true;
      break;
    }
    ctx.service_tick();
    // Waits in slices, so that a long gap in the recorded times neither holds off a stop (the
    // stop signal wakes the wait) nor starves the SIGHUP reload and the systemd watchdog.
    const core::UtcNs wall = pacer.wait_until(e.recorded_utc, kServiceSliceNs, [&] {
      ctx.service_tick();
      return !ctx.stop_requested();
    });
    if (ctx.stop_requested()) {
      res.stopped_early = true;
      break;
    }
    switch (e.kind) {
      case sequence::ReplayEvent::Kind::kNav:
        ctx.meta.push_nav(seq.nav[e.index]);
        break;
      case sequence::ReplayEvent::Kind::kAttitude:
        ctx.meta.push_attitude(seq.attitude[e.index]);
        break;
      case sequence::ReplayEvent::Kind::kFrame: {
        if (seq.description.cameras[e.camera].id != opt.lead_camera) break;  // joins the lead's
        if (e.index >= sets) break;                                          // beyond the limit
        if (opt.speed == 0) {
          while (ctx.pipeline.report().input_depth >=
                 static_cast<std::int64_t>(opt.input_queue_capacity)) {
            std::this_thread::sleep_for(std::chrono::milliseconds(1));  // leave the cores
          }
        }
        ctx.pipeline.submit(ctx.chain.make_set(e.index), wall, e.index);
        ++res.frames_submitted;
        break;
      }
    }
  }
  return res;
}

}  // namespace aotrack::app
