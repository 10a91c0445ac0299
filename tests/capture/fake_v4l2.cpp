#include "tests/capture/fake_v4l2.h"

#include <linux/videodev2.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <opencv2/imgcodecs.hpp>

namespace aotrack::capture::fakes {
namespace {

std::size_t page_round(std::size_t n) {
  const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  return (n + page - 1) / page * page;
}

int fail(int e) {
  errno = e;
  return -1;
}

void copy_name(std::uint8_t* dst, std::size_t n, const char* src) {
  std::memset(dst, 0, n);
  std::strncpy(reinterpret_cast<char*>(dst), src, n - 1);
}

}  // namespace

FakeV4l2::FakeV4l2(FakeV4l2Options options) : opt_(std::move(options)) {
  if (opt_.formats.empty()) opt_.formats = {V4L2_PIX_FMT_GREY};
  if (opt_.capabilities == 0) opt_.capabilities = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING;
  set_format(opt_.formats[0]);
}

FakeV4l2::~FakeV4l2() {
  free_buffers();
  for (const auto& [addr, len] : mappings_) ::munmap(addr, len);
}

double FakeV4l2::fps() const {
  return tpf_num_ == 0 ? 0.0 : static_cast<double>(tpf_den_) / static_cast<double>(tpf_num_);
}

void FakeV4l2::push(FakeFrame frame) { pending_.push_back(std::move(frame)); }

void FakeV4l2::unplug() {
  plugged_ = false;
  ++generation_;  // every open fd is now stale
  stream_off();
  free_buffers();
  pending_.clear();
}

void FakeV4l2::replug() {
  plugged_ = true;
  set_format(opt_.formats[0]);
  tpf_num_ = tpf_den_ = 0;
}

int FakeV4l2::check_fd(int fd) const {
  const auto it = fds_.find(fd);
  if (it == fds_.end()) return fail(EBADF);
  if (!plugged_ || it->second != generation_) return fail(ENODEV);
  return 0;
}

void FakeV4l2::set_format(std::uint32_t want) {
  const bool offered =
      std::find(opt_.formats.begin(), opt_.formats.end(), want) != opt_.formats.end();
  fourcc_ = offered ? want : opt_.formats[0];
  const auto w = static_cast<std::uint32_t>(opt_.width);
  const auto h = static_cast<std::uint32_t>(opt_.height);
  switch (fourcc_) {
    case V4L2_PIX_FMT_GREY:
      bpl_ = w + opt_.bytes_per_line_padding;
      size_image_ = bpl_ * h;
      break;
    case V4L2_PIX_FMT_Y16:
    case V4L2_PIX_FMT_YUYV:
      bpl_ = 2 * w + opt_.bytes_per_line_padding;
      size_image_ = bpl_ * h;
      break;
    case V4L2_PIX_FMT_MJPEG:
      bpl_ = 0;
      size_image_ = 2 * w * h + 4096;
      break;
    default:  // an unsupported format (e.g. RGB24): 3 bytes per pixel
      bpl_ = 3 * w;
      size_image_ = bpl_ * h;
      break;
  }
}

void FakeV4l2::free_buffers() {
  if (mem_ != nullptr) ::munmap(mem_, mem_size_);
  if (memfd_ >= 0) ::close(memfd_);  // the source's mappings keep the memory alive
  mem_ = nullptr;
  mem_size_ = 0;
  memfd_ = -1;
  bufs_.clear();
  queued_.clear();
  done_.clear();
}

void FakeV4l2::stream_off() {
  streaming_ = false;
  queued_.clear();
  done_.clear();
  for (Buf& b : bufs_) b.state = BufState::kDequeued;
}

int FakeV4l2::open(const char* path, int /*flags*/) {
  ++open_calls_;
  if (!plugged_ || opt_.path != path) return fail(ENOENT);
  const int fd = next_fd_++;
  fds_[fd] = generation_;
  return fd;
}

int FakeV4l2::close(int fd) {
  const auto it = fds_.find(fd);
  if (it == fds_.end()) return fail(EBADF);
  const bool live = plugged_ && it->second == generation_;
  fds_.erase(it);
  if (live && fds_.empty()) {  // the last user closed the device: the driver frees the queue
    stream_off();
    free_buffers();
  }
  return 0;
}

void FakeV4l2::fill(Buf& b, const FakeFrame& f) {
  std::uint8_t* dst = mem_ + b.offset;
  const int w = opt_.width;
  const int h = opt_.height;
  std::size_t used = 0;
  switch (fourcc_) {
    case V4L2_PIX_FMT_GREY:
      std::memset(dst, 0xAB, b.length);
      for (int y = 0; y < h; ++y) std::memcpy(dst + y * bpl_, f.image.ptr<std::uint8_t>(y), w);
      used = size_image_;
      break;
    case V4L2_PIX_FMT_Y16:
      std::memset(dst, 0xAB, b.length);
      for (int y = 0; y < h; ++y) {
        const auto* row = f.image.ptr<std::uint16_t>(y);
        for (int x = 0; x < w; ++x) {
          dst[y * bpl_ + 2 * x] = static_cast<std::uint8_t>(row[x] & 0xFF);
          dst[y * bpl_ + 2 * x + 1] = static_cast<std::uint8_t>(row[x] >> 8);
        }
      }
      used = size_image_;
      break;
    case V4L2_PIX_FMT_YUYV:
      std::memset(dst, 0xAB, b.length);
      for (int y = 0; y < h; ++y) {
        const auto* row = f.image.ptr<std::uint8_t>(y);
        for (int x = 0; x < w; ++x) {
          dst[y * bpl_ + 2 * x] = row[x];
          dst[y * bpl_ + 2 * x + 1] = static_cast<std::uint8_t>(x % 2 == 0 ? 37 + x : 200 - y);
        }
      }
      used = size_image_;
      break;
    case V4L2_PIX_FMT_MJPEG: {
      std::vector<std::uint8_t> jpg;
      cv::imencode(".jpg", f.image, jpg, {cv::IMWRITE_JPEG_QUALITY, 95});
      if (f.jpeg == FakeFrame::Jpeg::kGarbage) {
        for (std::size_t i = 0; i < jpg.size(); i += 3) jpg[i] = static_cast<std::uint8_t>(i * 131);
      } else if (f.jpeg == FakeFrame::Jpeg::kTruncated) {
        jpg.resize(jpg.size() / 2);
      }
      used = std::min(jpg.size(), b.length);
      std::memcpy(dst, jpg.data(), used);
      break;
    }
    default:
      std::memset(dst, 0x55, b.length);
      used = size_image_;
      break;
  }
  sequence_ += f.skip_sequence;
  b.sequence = sequence_++;
  b.bytesused = static_cast<std::uint32_t>(used);
  b.timestamp_ns = f.timestamp_ns;
  b.flags = (opt_.timestamp_monotonic ? V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC
                                      : V4L2_BUF_FLAG_TIMESTAMP_UNKNOWN) |
            V4L2_BUF_FLAG_TSTAMP_SRC_SOE | (f.error_flag ? V4L2_BUF_FLAG_ERROR : 0u);
  b.bad_index = f.bad_index;
  b.oversize = f.oversize_bytesused;
}

void FakeV4l2::produce() {
  while (plugged_ && streaming_ && !queued_.empty() && !pending_.empty()) {
    const int i = queued_.front();
    queued_.pop_front();
    fill(bufs_[i], pending_.front());
    pending_.pop_front();
    bufs_[i].state = BufState::kDone;
    done_.push_back(i);
  }
}

int FakeV4l2::ioctl(int fd, unsigned long request, void* arg) {
  if (check_fd(fd) != 0) return -1;
  switch (request) {
    case VIDIOC_QUERYCAP: {
      auto* c = static_cast<v4l2_capability*>(arg);
      std::memset(c, 0, sizeof(*c));
      copy_name(c->driver, sizeof(c->driver), "fake_v4l2");
      copy_name(c->card, sizeof(c->card), "Fake Camera");
      copy_name(c->bus_info, sizeof(c->bus_info), "platform:fake");
      c->version = 0x060100;
      c->device_caps = opt_.capabilities;
      c->capabilities = opt_.capabilities | V4L2_CAP_DEVICE_CAPS;
      return 0;
    }
    case VIDIOC_G_FMT:
    case VIDIOC_S_FMT: {
      auto* f = static_cast<v4l2_format*>(arg);
      if (f->type != V4L2_BUF_TYPE_VIDEO_CAPTURE) return fail(EINVAL);
      if (request == VIDIOC_S_FMT) {
        if (!bufs_.empty()) return fail(EBUSY);
        set_format(f->fmt.pix.pixelformat);
      }
      f->fmt.pix.width = static_cast<std::uint32_t>(opt_.width);
      f->fmt.pix.height = static_cast<std::uint32_t>(opt_.height);
      f->fmt.pix.pixelformat = fourcc_;
      f->fmt.pix.field = V4L2_FIELD_NONE;
      f->fmt.pix.bytesperline = bpl_;
      f->fmt.pix.sizeimage = size_image_;
      return 0;
    }
    case VIDIOC_G_PARM:
    case VIDIOC_S_PARM: {
      auto* p = static_cast<v4l2_streamparm*>(arg);
      if (p->type != V4L2_BUF_TYPE_VIDEO_CAPTURE) return fail(EINVAL);
      if (!opt_.supports_timeperframe) return fail(ENOTTY);
      if (request == VIDIOC_S_PARM) {
        tpf_num_ = p->parm.capture.timeperframe.numerator;
        tpf_den_ = p->parm.capture.timeperframe.denominator;
      }
      std::memset(&p->parm, 0, sizeof(p->parm));
      p->parm.capture.capability = V4L2_CAP_TIMEPERFRAME;
      p->parm.capture.timeperframe.numerator = tpf_num_ == 0 ? 1 : tpf_num_;
      p->parm.capture.timeperframe.denominator = tpf_num_ == 0 ? 30 : tpf_den_;
      return 0;
    }
    case VIDIOC_REQBUFS: {
      auto* r = static_cast<v4l2_requestbuffers*>(arg);
      if (r->type != V4L2_BUF_TYPE_VIDEO_CAPTURE || r->memory != V4L2_MEMORY_MMAP) {
        return fail(EINVAL);
      }
      if (streaming_) return fail(EBUSY);
      free_buffers();
      r->count = std::min(r->count, opt_.max_buffers);
      if (r->count == 0) return 0;
      const std::size_t len = page_round(size_image_);
      memfd_ = ::memfd_create("fake_v4l2", MFD_CLOEXEC);
      if (memfd_ < 0) return -1;
      mem_size_ = len * r->count;
      if (::ftruncate(memfd_, static_cast<off_t>(mem_size_)) != 0) return -1;
      void* p = ::mmap(nullptr, mem_size_, PROT_READ | PROT_WRITE, MAP_SHARED, memfd_, 0);
      if (p == MAP_FAILED) return -1;
      mem_ = static_cast<std::uint8_t*>(p);
      for (std::uint32_t i = 0; i < r->count; ++i) {
        Buf b;
        b.offset = i * len;
        b.length = len;
        bufs_.push_back(b);
      }
      return 0;
    }
    case VIDIOC_QUERYBUF:
    case VIDIOC_QBUF: {
      auto* b = static_cast<v4l2_buffer*>(arg);
      if (b->type != V4L2_BUF_TYPE_VIDEO_CAPTURE || b->memory != V4L2_MEMORY_MMAP ||
          b->index >= bufs_.size()) {
        return fail(EINVAL);
      }
      Buf& buf = bufs_[b->index];
      if (request == VIDIOC_QUERYBUF) {
        b->length = static_cast<std::uint32_t>(buf.length);
        b->m.offset = static_cast<std::uint32_t>(buf.offset);
        b->flags = buf.state == BufState::kQueued ? V4L2_BUF_FLAG_QUEUED : 0u;
        return 0;
      }
      if (buf.state != BufState::kDequeued) return fail(EINVAL);
      buf.state = BufState::kQueued;
      queued_.push_back(static_cast<int>(b->index));
      return 0;
    }
    case VIDIOC_DQBUF: {
      auto* b = static_cast<v4l2_buffer*>(arg);
      if (b->type != V4L2_BUF_TYPE_VIDEO_CAPTURE || b->memory != V4L2_MEMORY_MMAP) {
        return fail(EINVAL);
      }
      if (fail_dqbuf_errno_ != 0) {
        const int e = fail_dqbuf_errno_;
        fail_dqbuf_errno_ = 0;
        return fail(e);
      }
      if (!streaming_) return fail(EINVAL);
      produce();
      if (done_.empty()) return fail(EAGAIN);
      const int i = done_.front();
      done_.pop_front();
      Buf& buf = bufs_[i];
      buf.state = BufState::kDequeued;
      b->index = buf.bad_index ? 1000u : static_cast<std::uint32_t>(i);
      b->bytesused = buf.oversize ? static_cast<std::uint32_t>(buf.length) + 1 : buf.bytesused;
      b->flags = buf.flags;
      b->field = V4L2_FIELD_NONE;
      b->sequence = buf.sequence;
      b->timestamp.tv_sec = static_cast<time_t>(buf.timestamp_ns / 1'000'000'000);
      b->timestamp.tv_usec = static_cast<suseconds_t>(buf.timestamp_ns % 1'000'000'000 / 1000);
      b->length = static_cast<std::uint32_t>(buf.length);
      b->m.offset = static_cast<std::uint32_t>(buf.offset);
      return 0;
    }
    case VIDIOC_STREAMON:
    case VIDIOC_STREAMOFF: {
      if (*static_cast<int*>(arg) != V4L2_BUF_TYPE_VIDEO_CAPTURE) return fail(EINVAL);
      if (request == VIDIOC_STREAMOFF) {
        stream_off();
        return 0;
      }
      if (bufs_.empty()) return fail(EINVAL);
      ++streamon_calls_;
      streaming_ = true;
      sequence_ = 0;
      return 0;
    }
    default:
      return fail(ENOTTY);
  }
}

void* FakeV4l2::mmap(std::size_t length, int prot, int flags, int fd, off_t offset) {
  if (check_fd(fd) != 0) return MAP_FAILED;
  const auto it = std::find_if(bufs_.begin(), bufs_.end(), [&](const Buf& b) {
    return static_cast<off_t>(b.offset) == offset;
  });
  if (it == bufs_.end() || length > it->length || !(flags & MAP_SHARED)) {
    errno = EINVAL;
    return MAP_FAILED;
  }
  void* p = ::mmap(nullptr, length, prot, flags, memfd_, offset);
  if (p != MAP_FAILED) mappings_[p] = length;
  return p;
}

int FakeV4l2::munmap(void* addr, std::size_t length) {
  const auto it = mappings_.find(addr);
  if (it == mappings_.end() || it->second != length) return fail(EINVAL);
  mappings_.erase(it);
  return ::munmap(addr, length);
}

int FakeV4l2::poll(pollfd* fds, nfds_t nfds, int /*timeout_ms*/) {
  int ready = 0;
  for (nfds_t k = 0; k < nfds; ++k) {
    pollfd& p = fds[k];
    p.revents = 0;
    const auto it = fds_.find(p.fd);
    if (it == fds_.end()) {
      p.revents = POLLNVAL;
    } else if (!plugged_ || it->second != generation_) {
      p.revents = opt_.poll_reports_unplug ? POLLERR | POLLHUP : POLLIN;
    } else {
      produce();
      if (!done_.empty()) {
        p.revents = POLLIN | POLLRDNORM;
      } else if (!streaming_ || queued_.empty()) {
        p.revents = POLLERR;  // as videobuf2: nothing queued, nothing to wait for
      }
    }
    if (p.revents != 0) ++ready;
  }
  return ready;
}

}  // namespace aotrack::capture::fakes
