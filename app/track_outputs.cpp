#include "app/track_outputs.h"

#include <netdb.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <iostream>

#include "tracking/track_json.h"

namespace aotrack::app {

TrackOutputs::~TrackOutputs() {
  flush();
  if (udp_fd_ >= 0) ::close(udp_fd_);
}

core::Status TrackOutputs::open(const config::OutputConfig& cfg) {
  if (cfg.tracks_file) {
    if (cfg.tracks_file->string() == "-") {
      to_stdout_ = true;
    } else {
      file_.open(*cfg.tracks_file, std::ios::out | std::ios::trunc);
      if (!file_) return core::Error{cfg.tracks_file->string() + ": cannot open for writing"};
    }
  }
  if (cfg.udp_address) {
    const std::string& a = *cfg.udp_address;
    const std::size_t colon = a.rfind(':');
    const std::string host = a.substr(0, colon);
    const std::string port = a.substr(colon + 1);
    addrinfo hints{};
    hints.ai_family = AF_UNSPEC;
    hints.ai_socktype = SOCK_DGRAM;
    addrinfo* res = nullptr;
    if (const int rc = ::getaddrinfo(host.c_str(), port.c_str(), &hints, &res); rc != 0) {
      return core::Error{"tracks_udp '" + a + "': " + ::gai_strerror(rc)};
    }
    udp_fd_ = ::socket(res->ai_family, res->ai_socktype | SOCK_CLOEXEC, res->ai_protocol);
    const bool ok = udp_fd_ >= 0 && ::connect(udp_fd_, res->ai_addr, res->ai_addrlen) == 0;
    const std::string why = std::strerror(errno);
    ::freeaddrinfo(res);
    if (!ok) return core::Error{"tracks_udp '" + a + "': " + why};
  }
  return core::ok_status();
}

void TrackOutputs::write(const tracking::TrackerOutput& out) {
  for (const tracking::TrackReport& r : out.tracks) {
    const std::string line = tracking::track_to_json_line(r);
    if (to_stdout_) std::cout << line << '\n';
    if (file_.is_open()) file_ << line << '\n';
    ++lines_;
    if (udp_fd_ >= 0) {
      if (::send(udp_fd_, line.data(), line.size(), MSG_DONTWAIT) ==
          static_cast<ssize_t>(line.size())) {
        ++udp_sent_;
      } else {
        ++udp_errors_;
      }
    }
  }
}

void TrackOutputs::flush() {
  if (to_stdout_) std::cout.flush();
  if (file_.is_open()) file_.flush();
}

}  // namespace aotrack::app
