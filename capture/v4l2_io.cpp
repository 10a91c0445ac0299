#include "capture/v4l2_io.h"

#include <fcntl.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>

namespace aotrack::capture {

int SystemV4l2Io::open(const char* path, int flags) { return ::open(path, flags); }

int SystemV4l2Io::close(int fd) { return ::close(fd); }

int SystemV4l2Io::ioctl(int fd, unsigned long request, void* arg) {
  int r = 0;
  do {
    r = ::ioctl(fd, request, arg);
  } while (r == -1 && errno == EINTR);
  return r;
}

void* SystemV4l2Io::mmap(std::size_t length, int prot, int flags, int fd, off_t offset) {
  return ::mmap(nullptr, length, prot, flags, fd, offset);
}

int SystemV4l2Io::munmap(void* addr, std::size_t length) { return ::munmap(addr, length); }

int SystemV4l2Io::poll(pollfd* fds, nfds_t nfds, int timeout_ms) {
  return ::poll(fds, nfds, timeout_ms);
}

std::shared_ptr<V4l2Io> system_v4l2_io() { return std::make_shared<SystemV4l2Io>(); }

}  // namespace aotrack::capture
