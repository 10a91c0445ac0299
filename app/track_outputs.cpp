#include "app/track_outputs.h"

#include <fcntl.h>
#include <netdb.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "config/net_address.h"
#include "tracking/track_json.h"

namespace aotrack::app {

TrackOutputs::~TrackOutputs() {
  if (own_fd_ && fd_ >= 0) ::close(fd_);
  if (udp_fd_ >= 0) ::close(udp_fd_);
}

core::Status TrackOutputs::open(const config::OutputConfig& cfg) {
  if (cfg.tracks_file) {
    file_name_ = cfg.tracks_file->string();
    if (file_name_ == "-") {
      fd_ = STDOUT_FILENO;
    } else {
      fd_ = ::open(file_name_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
      if (fd_ < 0) {
        return core::Error{file_name_ + ": cannot open for writing: " + std::strerror(errno)};
      }
      own_fd_ = true;
    }
  }
  if (cfg.udp_address) {
    udp_address_ = *cfg.udp_address;
    auto hp = config::parse_host_port(udp_address_);
    if (!hp) return core::Error{"tracks_udp: " + hp.error().message};
    addrinfo hints{};
    hints.ai_family = AF_UNSPEC;
    hints.ai_socktype = SOCK_DGRAM;
    addrinfo* res = nullptr;
    const std::string port = std::to_string(hp->port);
    if (const int rc = ::getaddrinfo(hp->host.c_str(), port.c_str(), &hints, &res); rc != 0) {
      return core::Error{"tracks_udp '" + udp_address_ + "': " + ::gai_strerror(rc)};
    }
    udp_fd_ = ::socket(res->ai_family, res->ai_socktype | SOCK_CLOEXEC, res->ai_protocol);
    const bool ok = udp_fd_ >= 0 && ::connect(udp_fd_, res->ai_addr, res->ai_addrlen) == 0;
    const std::string why = std::strerror(errno);
    ::freeaddrinfo(res);
    if (!ok) return core::Error{"tracks_udp '" + udp_address_ + "': " + why};
  }
  return core::ok_status();
}

bool TrackOutputs::write_all(const std::string& bytes, std::string& why) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      why = n < 0 ? std::strerror(errno) : "nothing written";
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

void TrackOutputs::write(const tracking::TrackerOutput& out) {
  std::string frame;
  for (const tracking::TrackReport& r : out.tracks) {
    const std::string line = tracking::track_to_json_line(r);
    if (fd_ >= 0) frame.append(line).push_back('\n');
    if (udp_fd_ < 0) continue;
    if (::send(udp_fd_, line.data(), line.size(), MSG_DONTWAIT) ==
        static_cast<ssize_t>(line.size())) {
      udp_sent_.fetch_add(1);
    } else {
      const std::string why = std::strerror(errno);
      udp_errors_.fetch_add(1);
      std::lock_guard<std::mutex> l(error_m_);
      udp_error_ = "tracks_udp " + udp_address_ + ": " + why;
    }
  }
  if (fd_ < 0 || out.tracks.empty()) return;
  std::string why;
  if (write_all(frame, why)) {
    lines_.fetch_add(out.tracks.size());
    return;
  }
  // A partly written frame counts as lost: its last line may be cut.
  lines_lost_.fetch_add(out.tracks.size());
  write_errors_.fetch_add(1);
  std::lock_guard<std::mutex> l(error_m_);
  if (file_error_.empty()) {
    file_error_ = (file_name_ == "-" ? std::string("stdout") : file_name_) + ": " + why;
  }
}

std::string TrackOutputs::file_error() const {
  std::lock_guard<std::mutex> l(error_m_);
  return file_error_;
}

std::string TrackOutputs::udp_error() const {
  std::lock_guard<std::mutex> l(error_m_);
  return udp_error_;
}

}  // namespace aotrack::app
