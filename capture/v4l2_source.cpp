#include "capture/v4l2_source.h"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <sys/mman.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <thread>

#include "capture/v4l2_convert.h"

namespace aotrack::capture {
namespace {

std::int64_t clock_ns(clockid_t id) {
  timespec ts{};
  ::clock_gettime(id, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * core::kNsPerSecond + ts.tv_nsec;
}

bool is_disconnect_errno(int e) { return e == ENODEV || e == EIO || e == ENXIO; }

std::string errno_text(int e) {
  return std::string(std::strerror(e)) + " (errno " + std::to_string(e) + ")";
}

std::uint32_t fourcc_of(V4l2PixelFormat f) {
  switch (f) {
    case V4l2PixelFormat::kGrey:
      return V4L2_PIX_FMT_GREY;
    case V4l2PixelFormat::kY16:
      return V4L2_PIX_FMT_Y16;
    case V4l2PixelFormat::kYuyv:
      return V4L2_PIX_FMT_YUYV;
    case V4l2PixelFormat::kMjpg:
      return V4L2_PIX_FMT_MJPEG;
    case V4l2PixelFormat::kAuto:
      break;
  }
  return 0;
}

std::string c_string(const std::uint8_t* s, std::size_t max) {
  std::size_t n = 0;
  while (n < max && s[n] != 0) ++n;
  return std::string(reinterpret_cast<const char*>(s), n);
}

double fps_of(const v4l2_fract& tpf) {
  if (tpf.numerator == 0 || tpf.denominator == 0) return 0.0;
  return static_cast<double>(tpf.denominator) / static_cast<double>(tpf.numerator);
}

}  // namespace

std::string_view to_string(V4l2PixelFormat f) {
  switch (f) {
    case V4l2PixelFormat::kAuto:
      return "auto";
    case V4l2PixelFormat::kGrey:
      return "GREY";
    case V4l2PixelFormat::kY16:
      return "Y16";
    case V4l2PixelFormat::kYuyv:
      return "YUYV";
    case V4l2PixelFormat::kMjpg:
      return "MJPG";
  }
  return "?";
}

core::Result<V4l2PixelFormat> parse_v4l2_pixel_format(std::string_view text) {
  for (const auto f : {V4l2PixelFormat::kAuto, V4l2PixelFormat::kGrey, V4l2PixelFormat::kY16,
                       V4l2PixelFormat::kYuyv, V4l2PixelFormat::kMjpg}) {
    if (text == to_string(f)) return f;
  }
  return core::Error{"pixel_format '" + std::string(text) +
                     "' is not one of auto, GREY, Y16, YUYV, MJPG"};
}

std::string V4l2Config::validate() const {
  std::ostringstream e;
  if (device.empty()) e << "device is empty (a path such as /dev/video0); ";
  if (width < 1 || width > 16384) e << "width " << width << " outside 1..16384; ";
  if (height < 1 || height > 16384) e << "height " << height << " outside 1..16384; ";
  const int pf = static_cast<int>(pixel_format);
  if (pf < static_cast<int>(V4l2PixelFormat::kAuto) ||
      pf > static_cast<int>(V4l2PixelFormat::kMjpg)) {
    e << "pixel_format " << pf << " is not one of auto, GREY, Y16, YUYV, MJPG; ";
  }
  if (!(fps >= 0.0 && fps <= 1000.0))
    e << "fps " << fps << " outside 0..1000 (0 = driver default); ";
  if (buffer_count < 2 || buffer_count > 32)
    e << "buffer_count " << buffer_count << " outside 2..32; ";
  if (reconnect_interval_ms < 0 || reconnect_interval_ms > 600000) {
    e << "reconnect_interval_ms " << reconnect_interval_ms << " outside 0..600000; ";
  }
  std::string s = e.str();
  if (s.size() >= 2) s.resize(s.size() - 2);
  return s;
}

V4l2Clocks V4l2Clocks::system() {
  V4l2Clocks c;
  c.realtime_ns = [] { return clock_ns(CLOCK_REALTIME); };
  c.monotonic_ns = [] { return clock_ns(CLOCK_MONOTONIC); };
  c.sleep = [](std::chrono::nanoseconds d) { std::this_thread::sleep_for(d); };
  return c;
}

V4l2Source::V4l2Source(V4l2Config config, std::shared_ptr<V4l2Io> io, V4l2Clocks clocks)
    : cfg_(std::move(config)), io_(std::move(io)), clocks_(std::move(clocks)) {}

V4l2Source::~V4l2Source() { teardown(); }

core::Result<std::unique_ptr<V4l2Source>> V4l2Source::open(const V4l2Config& config,
                                                           std::shared_ptr<V4l2Io> io,
                                                           V4l2Clocks clocks) {
  if (std::string e = config.validate(); !e.empty()) {
    return core::Error{"v4l2 config: " + e};
  }
  if (!io) return core::Error{"v4l2:" + config.device + ": no I/O implementation given"};
  if (!clocks.realtime_ns || !clocks.monotonic_ns || !clocks.sleep) {
    return core::Error{"v4l2:" + config.device + ": incomplete clocks given"};
  }
  std::unique_ptr<V4l2Source> s(new V4l2Source(config, std::move(io), std::move(clocks)));
  if (auto r = s->start(); !r) return r.error();
  return s;
}

std::string V4l2Source::prefix() const { return "v4l2:" + cfg_.device + ": "; }

core::Result<bool> V4l2Source::start() {
  fd_ = io_->open(cfg_.device.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) {
    const int e = errno;
    fd_ = -1;
    return core::Error{prefix() + "cannot open: " + errno_text(e)};
  }
  auto fail = [this](std::string msg) -> core::Result<bool> {
    teardown();
    return core::Error{prefix() + msg};
  };

  v4l2_capability cap{};
  if (io_->ioctl(fd_, VIDIOC_QUERYCAP, &cap) != 0) {
    const int e = errno;
    return fail(e == ENOTTY ? "not a V4L2 device (VIDIOC_QUERYCAP: " + errno_text(e) + ")"
                            : "VIDIOC_QUERYCAP failed: " + errno_text(e));
  }
  const std::uint32_t caps =
      (cap.capabilities & V4L2_CAP_DEVICE_CAPS) ? cap.device_caps : cap.capabilities;
  const std::string card = c_string(cap.card, sizeof(cap.card));
  const std::string driver = c_string(cap.driver, sizeof(cap.driver));
  const std::string who = "'" + card + "' (driver " + driver + ")";
  if (!(caps & V4L2_CAP_VIDEO_CAPTURE)) {
    return fail(who +
                " is not a video capture device (no V4L2_CAP_VIDEO_CAPTURE; "
                "a multi-planar or output device is not supported)");
  }
  if (!(caps & V4L2_CAP_STREAMING)) {
    return fail(who +
                " does not support streaming I/O (no V4L2_CAP_STREAMING), which mmap "
                "capture needs");
  }

  auto fmt = negotiate_format();
  if (!fmt) {
    teardown();
    return fmt.error();
  }
  fmt->driver = driver;
  fmt->card = card;

  // Frame rate: best effort.
  v4l2_streamparm parm{};
  parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (cfg_.fps > 0.0) {
    parm.parm.capture.timeperframe.numerator = 1000;
    parm.parm.capture.timeperframe.denominator =
        static_cast<std::uint32_t>(std::lround(cfg_.fps * 1000.0));
    if (io_->ioctl(fd_, VIDIOC_S_PARM, &parm) == 0) {
      fmt->fps = fps_of(parm.parm.capture.timeperframe);
    } else if (is_disconnect_errno(errno)) {
      return fail("VIDIOC_S_PARM failed: " + errno_text(errno));
    }
  } else if (io_->ioctl(fd_, VIDIOC_G_PARM, &parm) == 0) {
    fmt->fps = fps_of(parm.parm.capture.timeperframe);
  }

  if (auto r = setup_buffers(*fmt); !r) {
    teardown();
    return r.error();
  }
  int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (io_->ioctl(fd_, VIDIOC_STREAMON, &type) != 0)
    return fail("VIDIOC_STREAMON failed: " + errno_text(errno));
  streaming_ = true;
  fmt_ = *fmt;
  have_sequence_ = false;
  {
    std::lock_guard lock(info_mu_);
    shown_fmt_ = fmt_;
  }
  connected_.store(true);
  return true;
}

core::Result<V4l2Format> V4l2Source::negotiate_format() {
  std::vector<std::uint32_t> wanted;
  if (cfg_.pixel_format == V4l2PixelFormat::kAuto) {
    wanted = {V4L2_PIX_FMT_GREY, V4L2_PIX_FMT_Y16, V4L2_PIX_FMT_YUYV, V4L2_PIX_FMT_MJPEG};
  } else {
    wanted = {fourcc_of(cfg_.pixel_format)};
  }
  std::string offered;
  for (const std::uint32_t want : wanted) {
    v4l2_format f{};
    f.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    f.fmt.pix.width = static_cast<std::uint32_t>(cfg_.width);
    f.fmt.pix.height = static_cast<std::uint32_t>(cfg_.height);
    f.fmt.pix.pixelformat = want;
    f.fmt.pix.field = V4L2_FIELD_NONE;
    if (io_->ioctl(fd_, VIDIOC_S_FMT, &f) != 0) {
      return core::Error{prefix() + "VIDIOC_S_FMT " + fourcc_to_string(want) + " " +
                         std::to_string(cfg_.width) + "x" + std::to_string(cfg_.height) +
                         " failed: " + errno_text(errno)};
    }
    const std::uint32_t got = f.fmt.pix.pixelformat;
    if (!v4l2_fourcc_supported(got)) {
      offered = fourcc_to_string(got);
      continue;
    }
    if (f.fmt.pix.width != static_cast<std::uint32_t>(cfg_.width) ||
        f.fmt.pix.height != static_cast<std::uint32_t>(cfg_.height)) {
      return core::Error{prefix() + "the driver chose " + std::to_string(f.fmt.pix.width) + "x" +
                         std::to_string(f.fmt.pix.height) + " " + fourcc_to_string(got) +
                         " instead of the configured " + std::to_string(cfg_.width) + "x" +
                         std::to_string(cfg_.height)};
    }
    V4l2Format out;
    out.fourcc = got;
    out.width = cfg_.width;
    out.height = cfg_.height;
    out.bytes_per_line = f.fmt.pix.bytesperline;
    out.size_image = f.fmt.pix.sizeimage;
    if (got != V4L2_PIX_FMT_MJPEG) {
      const std::uint32_t bpp = got == V4L2_PIX_FMT_GREY ? 1 : 2;
      const std::uint32_t min_bpl = bpp * static_cast<std::uint32_t>(cfg_.width);
      if (out.bytes_per_line == 0) out.bytes_per_line = min_bpl;
      if (out.bytes_per_line < min_bpl) {
        return core::Error{prefix() + "the driver reports bytesperline " +
                           std::to_string(out.bytes_per_line) + " < " + std::to_string(min_bpl) +
                           " for " + std::to_string(cfg_.width) + " " + fourcc_to_string(got) +
                           " pixels"};
      }
    }
    return out;
  }
  std::string asked;
  for (const std::uint32_t w : wanted) asked += (asked.empty() ? "" : ", ") + fourcc_to_string(w);
  return core::Error{prefix() + "none of the supported pixel formats is available (asked " + asked +
                     "; the driver offers " + offered + "; supported: GREY, Y16, YUYV, MJPG)"};
}

core::Result<bool> V4l2Source::setup_buffers(V4l2Format& fmt) {
  v4l2_requestbuffers req{};
  req.count = static_cast<std::uint32_t>(cfg_.buffer_count);
  req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  req.memory = V4L2_MEMORY_MMAP;
  if (io_->ioctl(fd_, VIDIOC_REQBUFS, &req) != 0) {
    return core::Error{prefix() + "VIDIOC_REQBUFS (mmap) failed: " + errno_text(errno)};
  }
  if (req.count < 1) return core::Error{prefix() + "the driver granted no mmap buffers"};
  // A driver answering with more than asked is capped: only these are mapped and queued.
  const std::uint32_t n = std::min<std::uint32_t>(req.count, 32);
  for (std::uint32_t i = 0; i < n; ++i) {
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    b.index = i;
    if (io_->ioctl(fd_, VIDIOC_QUERYBUF, &b) != 0) {
      return core::Error{prefix() + "VIDIOC_QUERYBUF " + std::to_string(i) +
                         " failed: " + errno_text(errno)};
    }
    if (b.length == 0)
      return core::Error{prefix() + "buffer " + std::to_string(i) + " has length 0"};
    void* p = io_->mmap(b.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_,
                        static_cast<off_t>(b.m.offset));
    if (p == MAP_FAILED) {
      return core::Error{prefix() + "mmap of buffer " + std::to_string(i) + " (" +
                         std::to_string(b.length) + " bytes) failed: " + errno_text(errno)};
    }
    buffers_.push_back(Buffer{p, b.length});
  }
  for (std::uint32_t i = 0; i < n; ++i) {
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    b.index = i;
    if (io_->ioctl(fd_, VIDIOC_QBUF, &b) != 0) {
      return core::Error{prefix() + "VIDIOC_QBUF " + std::to_string(i) +
                         " failed: " + errno_text(errno)};
    }
  }
  fmt.buffers = static_cast<int>(n);
  return true;
}

void V4l2Source::teardown() {
  if (fd_ < 0) return;
  if (streaming_) {
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    io_->ioctl(fd_, VIDIOC_STREAMOFF, &type);  // fails harmlessly on a vanished device
    streaming_ = false;
  }
  const bool had_buffers = !buffers_.empty();
  for (const Buffer& b : buffers_) io_->munmap(b.addr, b.length);
  buffers_.clear();
  if (had_buffers) {
    v4l2_requestbuffers req{};
    req.count = 0;
    req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    req.memory = V4L2_MEMORY_MMAP;
    io_->ioctl(fd_, VIDIOC_REQBUFS, &req);  // closing frees them too; this is only tidy
  }
  io_->close(fd_);
  fd_ = -1;
}

void V4l2Source::disconnect() {
  teardown();
  connected_.store(false);
  next_attempt_mono_ns_ =
      clocks_.monotonic_ns() + static_cast<std::int64_t>(cfg_.reconnect_interval_ms) * 1'000'000;
}

std::optional<std::optional<CapturedFrame>> V4l2Source::try_reconnect(
    std::chrono::milliseconds timeout) {
  std::int64_t now = clocks_.monotonic_ns();
  if (now < next_attempt_mono_ns_) {
    const std::int64_t wait = std::min<std::int64_t>(
        next_attempt_mono_ns_ - now,
        std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count());
    if (wait > 0) clocks_.sleep(std::chrono::nanoseconds(wait));
    now = clocks_.monotonic_ns();
    if (now < next_attempt_mono_ns_) return std::optional<CapturedFrame>{};
  }
  next_attempt_mono_ns_ = now + static_cast<std::int64_t>(cfg_.reconnect_interval_ms) * 1'000'000;
  if (auto r = start(); !r) {
    std::lock_guard lock(info_mu_);
    reconnect_error_ = r.error().message;
    return std::optional<CapturedFrame>{};
  }
  reconnects_.fetch_add(1);
  {
    std::lock_guard lock(info_mu_);
    reconnect_error_.clear();
  }
  return std::nullopt;  // connected again: go on and wait for a frame
}

core::Result<std::optional<CapturedFrame>> V4l2Source::next(std::chrono::milliseconds timeout) {
  if (timeout.count() < 0) timeout = std::chrono::milliseconds(0);
  if (!connected_.load()) {
    if (auto r = try_reconnect(timeout)) return *r;
  }
  pollfd p{};
  p.fd = fd_;
  p.events = POLLIN;
  const int timeout_ms =
      static_cast<int>(std::min<std::int64_t>(timeout.count(), std::numeric_limits<int>::max()));
  const int pr = io_->poll(&p, 1, timeout_ms);
  if (pr < 0) {
    const int e = errno;
    if (e == EINTR) return std::optional<CapturedFrame>{};
    if (!is_disconnect_errno(e)) errors_.fetch_add(1);
    disconnect();  // the fd is unusable (EBADF, ENOMEM...): start again
    return std::optional<CapturedFrame>{};
  }
  if (pr == 0) return std::optional<CapturedFrame>{};
  if (p.revents & (POLLERR | POLLHUP | POLLNVAL)) {
    disconnect();
    return std::optional<CapturedFrame>{};
  }
  if (!(p.revents & POLLIN)) return std::optional<CapturedFrame>{};

  v4l2_buffer buf{};
  buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  buf.memory = V4L2_MEMORY_MMAP;
  if (io_->ioctl(fd_, VIDIOC_DQBUF, &buf) != 0) {
    const int e = errno;
    if (e == EAGAIN) return std::optional<CapturedFrame>{};
    if (is_disconnect_errno(e)) {
      disconnect();
    } else {
      errors_.fetch_add(1);
    }
    return std::optional<CapturedFrame>{};
  }
  return handle_buffer(buf);
}

std::uint64_t V4l2Source::account_sequence(std::uint32_t seq) {
  std::uint64_t out = next_sequence_;
  if (have_sequence_) {
    const std::uint32_t d = seq - last_driver_sequence_;  // modulo 2^32: wrap-safe
    if (d >= 1 && d < 0x80000000u) {
      if (d > 1) lost_.fetch_add(d - 1);
      out = last_sequence_ + d;
    }
  }
  have_sequence_ = true;
  last_driver_sequence_ = seq;
  last_sequence_ = out;
  next_sequence_ = out + 1;
  return out;
}

bool V4l2Source::requeue(v4l2_buffer& buf) {
  v4l2_buffer q{};
  q.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  q.memory = V4L2_MEMORY_MMAP;
  q.index = buf.index;
  if (io_->ioctl(fd_, VIDIOC_QBUF, &q) == 0) return true;
  if (is_disconnect_errno(errno)) {
    disconnect();
  } else {
    errors_.fetch_add(1);
  }
  return false;
}

std::optional<CapturedFrame> V4l2Source::handle_buffer(v4l2_buffer& buf) {
  const std::int64_t rt = clocks_.realtime_ns();
  const std::int64_t mono = clocks_.monotonic_ns();
  // The driver consumed a sequence number even for a buffer we reject below.
  const std::uint64_t sequence = account_sequence(buf.sequence);
  if (buf.index >= buffers_.size()) {
    errors_.fetch_add(1);  // cannot be re-queued: we do not know which buffer it was
    return std::nullopt;
  }
  const Buffer& mem = buffers_[buf.index];
  if (buf.flags & V4L2_BUF_FLAG_ERROR) {
    lost_.fetch_add(1);
    requeue(buf);
    return std::nullopt;
  }
  if (buf.bytesused > mem.length || buf.bytesused == 0) {
    errors_.fetch_add(1);
    requeue(buf);
    return std::nullopt;
  }

  core::UtcNs utc = rt;
  const bool monotonic =
      (buf.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC;
  if (monotonic && (buf.timestamp.tv_sec != 0 || buf.timestamp.tv_usec != 0)) {
    const std::int64_t ts = static_cast<std::int64_t>(buf.timestamp.tv_sec) * core::kNsPerSecond +
                            static_cast<std::int64_t>(buf.timestamp.tv_usec) * 1000;
    utc = ts + (rt - mono);
  }

  const V4l2FrameLayout layout{fmt_.fourcc, fmt_.width, fmt_.height, fmt_.bytes_per_line};
  const auto* data = static_cast<const std::uint8_t*>(mem.addr);
  core::Result<cv::Mat> image = core::Error{""};
  if (fmt_.fourcc == V4L2_PIX_FMT_MJPEG) {
    // Hand the buffer back before the (slow) decode.
    jpeg_copy_.assign(data, data + buf.bytesused);
    requeue(buf);
    image = v4l2_to_mono8(layout, jpeg_copy_.data(), jpeg_copy_.size());
  } else {
    image = v4l2_to_mono8(layout, data, buf.bytesused);
    requeue(buf);
  }
  if (!image) {
    errors_.fetch_add(1);
    return std::nullopt;
  }
  frames_.fetch_add(1);
  CapturedFrame f;
  f.image = std::move(*image);
  f.utc_ns = utc;
  f.sequence = sequence;
  return f;
}

SourceStats V4l2Source::stats() const {
  SourceStats s;
  s.frames = frames_.load();
  s.lost = lost_.load();
  s.errors = errors_.load();
  s.reconnects = reconnects_.load();
  s.connected = connected_.load();
  return s;
}

std::string V4l2Source::describe() const {
  std::lock_guard lock(info_mu_);
  return "v4l2:" + cfg_.device + " " + std::to_string(shown_fmt_.width) + "x" +
         std::to_string(shown_fmt_.height) + " " + fourcc_to_string(shown_fmt_.fourcc);
}

V4l2Format V4l2Source::format() const {
  std::lock_guard lock(info_mu_);
  return shown_fmt_;
}

std::string V4l2Source::last_reconnect_error() const {
  std::lock_guard lock(info_mu_);
  return reconnect_error_;
}

}  // namespace aotrack::capture
