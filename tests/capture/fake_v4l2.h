#pragma once
// An in-process fake V4L2 capture device behind the V4l2Io seam, for testing V4l2Source without a
// /dev/video (this machine has none and cannot load vivid or v4l2loopback).
//
// It implements what mmap streaming uses: QUERYCAP, S_FMT/G_FMT, S_PARM/G_PARM, REQBUFS,
// QUERYBUF, QBUF, DQBUF, STREAMON/STREAMOFF (anything else: ENOTTY). Buffers live in one
// memfd_create file at page-aligned offsets, so mmap gives real shared memory as a driver would.
//
// Frames: the test pushes FakeFrames (a cv::Mat plus how the "driver" should report it). Whenever
// a buffer is queued and a frame is pending, poll or DQBUF fills the buffer in the negotiated
// format: GREY (rows at bytesperline, padding bytes 0xAB), Y16 (from a CV_16UC1 image, little
// endian), YUYV (Y from the image, varying non-zero chroma), MJPG (cv::imencode quality 95, or a
// corrupt/truncated stream on request). The fake never blocks: poll returns 0 at once when no
// frame is ready, whatever the timeout, so tests need no sleeps.
//
// Unplug: every call on an fd opened before fails with ENODEV (poll reports POLLERR|POLLHUP, or
// POLLIN with an ENODEV DQBUF when poll_reports_unplug is false), open fails with ENOENT, buffers
// and pending frames are dropped. Replug makes the device openable again (fresh state).
//
// Threading: single-threaded, like the capture thread that drives it.

#include <cstdint>
#include <deque>
#include <map>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "capture/v4l2_io.h"

namespace aotrack::capture::fakes {

struct FakeFrame {
  enum class Jpeg { kGood, kGarbage, kTruncated };
  cv::Mat image;                    // CV_8UC1 (GREY, YUYV, MJPG) or CV_16UC1 (Y16), sensor size
  std::int64_t timestamp_ns = 0;    // CLOCK_MONOTONIC time the fake stamps into the buffer
  std::uint32_t skip_sequence = 0;  // sequence numbers skipped before this frame (driver loss)
  bool error_flag = false;          // V4L2_BUF_FLAG_ERROR
  Jpeg jpeg = Jpeg::kGood;
  bool bad_index = false;           // DQBUF reports index 1000 (the buffer is then never returned)
  bool oversize_bytesused = false;  // DQBUF reports bytesused = length + 1
};

struct FakeV4l2Options {
  std::string path = "/dev/video0";
  std::vector<std::uint32_t> formats;  // offered fourccs; S_FMT falls back to formats[0]
  int width = 64;                      // the sensor: S_FMT always answers with this size
  int height = 48;
  std::uint32_t bytes_per_line_padding = 0;  // extra bytes per row (not for MJPG)
  std::uint32_t capabilities = 0;            // 0: VIDEO_CAPTURE | STREAMING
  bool timestamp_monotonic = true;           // else V4L2_BUF_FLAG_TIMESTAMP_UNKNOWN
  bool supports_timeperframe = true;
  std::uint32_t max_buffers = 8;  // REQBUFS grants at most this many
  bool poll_reports_unplug = true;
};

class FakeV4l2 final : public V4l2Io {
 public:
  explicit FakeV4l2(FakeV4l2Options options);
  ~FakeV4l2() override;
  FakeV4l2(const FakeV4l2&) = delete;
  FakeV4l2& operator=(const FakeV4l2&) = delete;

  void push(FakeFrame frame);
  void unplug();
  void replug();
  // The next DQBUF fails once with this errno (e.g. EIO).
  void fail_next_dqbuf(int err) { fail_dqbuf_errno_ = err; }

  // Observations for tests.
  int open_calls() const { return open_calls_; }
  int open_fds() const { return static_cast<int>(fds_.size()); }
  int live_mappings() const { return static_cast<int>(mappings_.size()); }
  int streamon_calls() const { return streamon_calls_; }
  bool streaming() const { return streaming_; }
  std::uint32_t pixel_format() const { return fourcc_; }
  std::uint32_t bytes_per_line() const { return bpl_; }
  double fps() const;  // from the last S_PARM, 0 if none
  std::size_t pending_frames() const { return pending_.size(); }

  int open(const char* path, int flags) override;
  int close(int fd) override;
  int ioctl(int fd, unsigned long request, void* arg) override;
  void* mmap(std::size_t length, int prot, int flags, int fd, off_t offset) override;
  int munmap(void* addr, std::size_t length) override;
  int poll(pollfd* fds, nfds_t nfds, int timeout_ms) override;

 private:
  enum class BufState { kDequeued, kQueued, kDone };
  struct Buf {
    std::size_t offset = 0;
    std::size_t length = 0;
    BufState state = BufState::kDequeued;
    std::uint32_t bytesused = 0;
    std::uint32_t flags = 0;
    std::uint32_t sequence = 0;
    std::int64_t timestamp_ns = 0;
    bool bad_index = false;
    bool oversize = false;
  };

  // -1 and errno = EBADF/ENODEV unless fd is usable.
  int check_fd(int fd) const;
  void set_format(std::uint32_t want);
  void free_buffers();
  void stream_off();
  void produce();
  void fill(Buf& b, const FakeFrame& f);

  FakeV4l2Options opt_;
  bool plugged_ = true;
  int generation_ = 0;
  std::map<int, int> fds_;  // fd -> generation it was opened in
  int next_fd_ = 1000;
  int open_calls_ = 0;
  int streamon_calls_ = 0;
  std::map<void*, std::size_t> mappings_;  // the source's live mappings

  std::uint32_t fourcc_ = 0;
  std::uint32_t bpl_ = 0;
  std::uint32_t size_image_ = 0;
  std::uint32_t tpf_num_ = 0;
  std::uint32_t tpf_den_ = 0;

  int memfd_ = -1;
  std::uint8_t* mem_ = nullptr;  // the fake's own mapping of the memfd
  std::size_t mem_size_ = 0;
  std::vector<Buf> bufs_;
  std::deque<int> queued_;
  std::deque<int> done_;
  bool streaming_ = false;
  std::uint32_t sequence_ = 0;
  std::deque<FakeFrame> pending_;
  int fail_dqbuf_errno_ = 0;
};

}  // namespace aotrack::capture::fakes
