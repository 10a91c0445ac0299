#pragma once
// A live V4L2 camera (/dev/videoN) as a FrameSource: mmap streaming, GREY / Y16 / YUYV / MJPG
// converted to 8-bit mono (capture/v4l2_convert.h), driver timestamps mapped to UTC, frame loss
// counted, and reconnect when the device goes away.
//
// Open: QUERYCAP (needs V4L2_CAP_VIDEO_CAPTURE and V4L2_CAP_STREAMING), S_FMT with the configured
// size and format (auto tries GREY, Y16, YUYV, MJPG in that order and takes the first the driver
// keeps), S_PARM when fps > 0 (a driver without frame-rate control is not an error: format().fps
// then says what it reports, 0 = unknown), REQBUFS / QUERYBUF / mmap / QBUF, STREAMON. The driver
// may pick another pixel format than asked: any of the four is accepted and format()/describe()
// report the one in use. A driver that changes the width or height is an error, since the camera
// model is for the configured size.
//
// next(timeout): poll + DQBUF; the frame is copied and converted to an owned CV_8UC1 image and the
// buffer re-queued at once (MJPG: the compressed bytes are copied, the buffer re-queued, then
// decoded). The device is opened O_NONBLOCK.
//
// Timestamps: a buffer flagged V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC (with a non-zero time) gets
//   utc = timestamp + (CLOCK_REALTIME - CLOCK_MONOTONIC), both clocks sampled right after DQBUF,
// so an NTP step of the real-time clock is followed at the next frame. Whether the driver stamps
// the start of exposure (TSTAMP_SRC_SOE) or the end of the frame (EOF) is not corrected for: the
// exposure time is not known here. Any other timestamp type (unknown, copy) gets the real-time
// clock at dequeue.
//
// Counting:
//   lost    gaps in v4l2_buffer.sequence (a jump of d > 1 counts d - 1) plus buffers flagged
//           V4L2_BUF_FLAG_ERROR (re-queued, not delivered). A sequence that repeats or goes back
//           (driver reset, reconnect) starts a new baseline without counting.
//   errors  bad driver answers (buffer index out of range, bytesused larger than the buffer or too
//           small for the format, unexpected ioctl failures) and conversion failures such as a
//           corrupt JPEG; the frame is not delivered.
// CapturedFrame::sequence is 64-bit and never goes back: it advances by the driver's sequence
// step (so gaps stay visible) and continues across reconnects.
//
// Reconnect: ENODEV, EIO or ENXIO from poll or an ioctl, or POLLERR/POLLHUP/POLLNVAL, unmaps and
// closes the device and marks it disconnected; that next() returns ok(nullopt). While
// disconnected, next() retries the whole open at most once per reconnect_interval_ms (measured on
// the injected monotonic clock), waiting (injected sleep) at most `timeout` per call, and returns
// ok(nullopt) until a retry succeeds; each successful retry counts one reconnect. (POLLERR is also
// what V4L2 reports when no buffer is queued, e.g. after the driver lost buffers to bad indices:
// the reconnect then recovers them.)
//
// Threading: as FrameSource: next() from one thread; stats(), describe(), format() and
// last_reconnect_error() from any thread.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "capture/frame_source.h"
#include "capture/v4l2_io.h"
#include "core/result.h"

struct v4l2_buffer;

namespace aotrack::capture {

enum class V4l2PixelFormat { kAuto, kGrey, kY16, kYuyv, kMjpg };

// "auto", "GREY", "Y16", "YUYV", "MJPG".
std::string_view to_string(V4l2PixelFormat f);
// Parses the names above (case-sensitive, as V4L2 fourccs are); the error names the field
// `pixel_format` and the allowed values.
core::Result<V4l2PixelFormat> parse_v4l2_pixel_format(std::string_view text);

struct V4l2Config {
  std::string device = "/dev/video0";  // non-empty path
  int width = 0;                       // pixels, 1..16384 (required)
  int height = 0;                      // pixels, 1..16384 (required)
  V4l2PixelFormat pixel_format = V4l2PixelFormat::kAuto;
  double fps = 0.0;      // frames per second set with S_PARM, 0 = driver default, ..1000
  int buffer_count = 4;  // mmap buffers requested, 2..32 (the driver may grant fewer)
  int reconnect_interval_ms = 1000;  // 0..600000; 0 retries on every next()
  // Empty when valid; otherwise "field value outside range; ..." for every bad field.
  std::string validate() const;
};

// The clocks used for the UTC mapping and reconnect pacing. Tests inject all three.
struct V4l2Clocks {
  std::function<std::int64_t()> realtime_ns;   // CLOCK_REALTIME, ns since the Unix epoch
  std::function<std::int64_t()> monotonic_ns;  // CLOCK_MONOTONIC, ns (the V4L2 timestamp clock)
  std::function<void(std::chrono::nanoseconds)> sleep;  // waits while disconnected
  static V4l2Clocks system();
};

// What the driver granted at the last successful open.
struct V4l2Format {
  std::uint32_t fourcc = 0;
  int width = 0;
  int height = 0;
  std::uint32_t bytes_per_line = 0;
  std::uint32_t size_image = 0;
  double fps = 0.0;  // from S_PARM/G_PARM, 0 = unknown
  int buffers = 0;   // buffers granted by REQBUFS
  std::string driver;
  std::string card;
};

class V4l2Source final : public FrameSource {
 public:
  // Validates the config, opens the device and starts streaming. An error names the device
  // ("v4l2:/dev/video0: ...") and the cause; a bad config names the field.
  static core::Result<std::unique_ptr<V4l2Source>> open(
      const V4l2Config& config, std::shared_ptr<V4l2Io> io = system_v4l2_io(),
      V4l2Clocks clocks = V4l2Clocks::system());

  ~V4l2Source() override;
  V4l2Source(const V4l2Source&) = delete;
  V4l2Source& operator=(const V4l2Source&) = delete;

  // "v4l2:/dev/video0 3296x2472 GREY".
  std::string describe() const override;
  core::Result<std::optional<CapturedFrame>> next(std::chrono::milliseconds timeout) override;
  SourceStats stats() const override;

  V4l2Format format() const;
  // Why the last reconnect attempt failed ("" if none failed since the last success).
  std::string last_reconnect_error() const;

 private:
  struct Buffer {
    void* addr = nullptr;
    std::size_t length = 0;
  };

  V4l2Source(V4l2Config config, std::shared_ptr<V4l2Io> io, V4l2Clocks clocks);

  std::string prefix() const;  // "v4l2:/dev/video0: "
  // Opens and starts streaming; on failure everything opened is released.
  core::Result<bool> start();
  core::Result<V4l2Format> negotiate_format();
  core::Result<bool> setup_buffers(V4l2Format& fmt);
  void teardown();
  void disconnect();
  std::optional<std::optional<CapturedFrame>> try_reconnect(std::chrono::milliseconds timeout);
  // Handles one dequeued buffer; returns the frame if it is delivered.
  std::optional<CapturedFrame> handle_buffer(v4l2_buffer& buf);
  bool requeue(v4l2_buffer& buf);
  std::uint64_t account_sequence(std::uint32_t driver_sequence);

  const V4l2Config cfg_;
  std::shared_ptr<V4l2Io> io_;
  V4l2Clocks clocks_;

  // Capture-thread state.
  int fd_ = -1;
  bool streaming_ = false;
  std::vector<Buffer> buffers_;
  V4l2Format fmt_;
  std::int64_t next_attempt_mono_ns_ = 0;
  bool have_sequence_ = false;
  std::uint32_t last_driver_sequence_ = 0;
  std::uint64_t last_sequence_ = 0;
  std::uint64_t next_sequence_ = 0;
  std::vector<std::uint8_t> jpeg_copy_;

  // Shared with other threads.
  std::atomic<std::uint64_t> frames_{0};
  std::atomic<std::uint64_t> lost_{0};
  std::atomic<std::uint64_t> errors_{0};
  std::atomic<std::uint64_t> reconnects_{0};
  std::atomic<bool> connected_{false};
  mutable std::mutex info_mu_;
  V4l2Format shown_fmt_;         // guarded by info_mu_
  std::string reconnect_error_;  // guarded by info_mu_
};

}  // namespace aotrack::capture
