#pragma once
// The syscall seam of the V4L2 source: open/close/ioctl/mmap/munmap/poll behind an interface, so
// the source runs against a real /dev/videoN (SystemV4l2Io) or an in-process fake in tests.
//
// Contract: every call has the POSIX signature and meaning of the syscall it names: on failure it
// returns -1 (MAP_FAILED for mmap) and sets errno. Implementations hold no global state.
// Threading: the V4L2 source calls one instance from its capture thread only; SystemV4l2Io is
// stateless and may be shared.

#include <poll.h>
#include <sys/types.h>

#include <cstddef>
#include <memory>

namespace aotrack::capture {

class V4l2Io {
 public:
  virtual ~V4l2Io() = default;
  virtual int open(const char* path, int flags) = 0;
  virtual int close(int fd) = 0;
  // `request` is a VIDIOC_* code; `arg` points to its struct.
  virtual int ioctl(int fd, unsigned long request, void* arg) = 0;
  virtual void* mmap(std::size_t length, int prot, int flags, int fd, off_t offset) = 0;
  virtual int munmap(void* addr, std::size_t length) = 0;
  virtual int poll(pollfd* fds, nfds_t nfds, int timeout_ms) = 0;
};

// The kernel: ::open, ::close, ::ioctl (retried while it fails with EINTR), ::mmap (address
// chosen by the kernel), ::munmap, ::poll (not retried: EINTR is returned to the caller, which
// treats it as a timeout).
class SystemV4l2Io final : public V4l2Io {
 public:
  int open(const char* path, int flags) override;
  int close(int fd) override;
  int ioctl(int fd, unsigned long request, void* arg) override;
  void* mmap(std::size_t length, int prot, int flags, int fd, off_t offset) override;
  int munmap(void* addr, std::size_t length) override;
  int poll(pollfd* fds, nfds_t nfds, int timeout_ms) override;
};

std::shared_ptr<V4l2Io> system_v4l2_io();

}  // namespace aotrack::capture
