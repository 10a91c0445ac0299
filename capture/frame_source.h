#pragma once
// A live camera as the daemon sees it (V4L2, Aravis): frames converted to 8-bit mono, stamped
// with their UTC capture time, with loss and reconnect counts.
//
// Threading: next() is called from one capture thread only; stats() and describe() may be called
// from any thread at the same time (the counters are atomics or guarded).

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "core/result.h"
#include "core/time.h"

namespace aotrack::capture {

struct CapturedFrame {
  cv::Mat image;                // CV_8UC1, owned (not a view of a driver buffer)
  core::UtcNs utc_ns = 0;       // capture time (start of exposure where the source knows it), UTC
  std::uint64_t sequence = 0;   // the source's frame counter (driver sequence / block id)
};

struct SourceStats {
  std::uint64_t frames = 0;      // frames delivered by next()
  std::uint64_t lost = 0;        // frames the source lost: sequence gaps, incomplete buffers
  std::uint64_t errors = 0;      // read/convert failures (the frame is not delivered, counted)
  std::uint64_t reconnects = 0;  // successful re-opens after the device went away
  bool connected = false;
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // e.g. "v4l2:/dev/video0 3296x2472 GREY" or "aravis:Fake_1 1024x768 Mono8".
  virtual std::string describe() const = 0;
  // Waits up to `timeout` for the next frame.
  //   ok(frame)   a frame;
  //   ok(nullopt) none within the timeout, or the device is away and being reconnected (the call
  //               then returns after at most `timeout`; stats().connected says which);
  //   error       a permanent failure (bad configuration, unsupported format): the message names
  //               the device and the cause.
  virtual core::Result<std::optional<CapturedFrame>> next(std::chrono::milliseconds timeout) = 0;
  virtual SourceStats stats() const = 0;
};

}  // namespace aotrack::capture
