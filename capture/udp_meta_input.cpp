#include "capture/udp_meta_input.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <iomanip>
#include <sstream>

#include "capture/attitude_datagram.h"
#include "capture/nmea.h"
#include "core/time.h"

namespace aotrack::capture {
namespace {

core::Result<int> bind_udp(const std::string& address, int port, int& bound_port) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return core::Error{std::string("socket(): ") + std::strerror(errno)};
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  if (::inet_pton(AF_INET, address.c_str(), &a.sin_addr) != 1) {
    ::close(fd);
    return core::Error{"bind_address '" + address + "' is not an IPv4 address"};
  }
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd);
    return core::Error{"cannot bind UDP " + address + ":" + std::to_string(port) + ": " + why};
  }
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  bound_port = ntohs(a.sin_port);
  return fd;
}

}  // namespace

std::string UdpMetaInputConfig::validate() const {
  std::ostringstream e;
  sockaddr_in a{};
  if (::inet_pton(AF_INET, bind_address.c_str(), &a.sin_addr) != 1) {
    e << "bind_address '" << bind_address << "' is not an IPv4 address; ";
  }
  if (nmea_port < -1 || nmea_port > 65535) e << "nmea_port " << nmea_port << " outside -1..65535; ";
  if (attitude_port < -1 || attitude_port > 65535) {
    e << "attitude_port " << attitude_port << " outside -1..65535; ";
  }
  if (max_time_offset_ns <= 0) e << "max_time_offset_ns must be positive; ";
  std::string s = e.str();
  if (s.size() >= 2) s.resize(s.size() - 2);
  return s;
}

UdpMetaInput::UdpMetaInput(UdpMetaInputConfig config, Sink sink, const core::Clock& clock)
    : cfg_(std::move(config)), sink_(std::move(sink)), clock_(clock) {}

UdpMetaInput::~UdpMetaInput() { stop(); }

core::Result<bool> UdpMetaInput::start() {
  if (const std::string e = cfg_.validate(); !e.empty()) return core::Error{e};
  if (::pipe2(wake_pipe_, O_CLOEXEC) != 0) {
    return core::Error{std::string("pipe2(): ") + std::strerror(errno)};
  }
  const bool shared = cfg_.nmea_port > 0 && cfg_.nmea_port == cfg_.attitude_port;
  if (cfg_.nmea_port >= 0) {
    auto fd = bind_udp(cfg_.bind_address, cfg_.nmea_port, nmea_bound_);
    if (!fd) return fd.error();
    nmea_fd_ = *fd;
  }
  if (cfg_.attitude_port >= 0 && !shared) {
    auto fd = bind_udp(cfg_.bind_address, cfg_.attitude_port, attitude_bound_);
    if (!fd) return fd.error();
    attitude_fd_ = *fd;
  }
  if (shared) attitude_bound_ = nmea_bound_;
  if (nmea_fd_ >= 0) nmea_thread_ = std::thread([this] { receive_loop(nmea_fd_, true); });
  if (attitude_fd_ >= 0) {
    attitude_thread_ = std::thread([this] { receive_loop(attitude_fd_, false); });
  }
  return true;
}

void UdpMetaInput::stop() {
  if (wake_pipe_[1] >= 0) {
    const char c = 'x';
    [[maybe_unused]] const ssize_t n = ::write(wake_pipe_[1], &c, 1);
  }
  if (nmea_thread_.joinable()) nmea_thread_.join();
  if (attitude_thread_.joinable()) attitude_thread_.join();
  for (int* fd : {&nmea_fd_, &attitude_fd_, &wake_pipe_[0], &wake_pipe_[1]}) {
    if (*fd >= 0) ::close(*fd);
    *fd = -1;
  }
}

void UdpMetaInput::receive_loop(int fd, bool nmea_socket) {
  std::array<char, 2048> buf{};
  for (;;) {
    pollfd p[2] = {{fd, POLLIN, 0}, {wake_pipe_[0], POLLIN, 0}};
    if (::poll(p, 2, -1) < 0) {
      if (errno == EINTR) continue;
      return;
    }
    if (p[1].revents != 0) return;
    if ((p[0].revents & POLLIN) == 0) continue;
    const ssize_t n = ::recv(fd, buf.data(), buf.size(), MSG_DONTWAIT);
    if (n < 0) continue;
    handle_datagram(std::string_view(buf.data(), static_cast<std::size_t>(n)), nmea_socket,
                    clock_.now());
  }
}

template <class Fail>
bool UdpMetaInput::plausible_time(const char* what, core::UtcNs sample, core::UtcNs received,
                                  Fail&& fail) {
  const std::int64_t ahead = sample - received;
  if (ahead <= cfg_.max_time_offset_ns && -ahead <= cfg_.max_time_offset_ns) return true;
  std::ostringstream m;
  m << what << " sample stamped " << core::format_utc(sample) << ", " << std::fixed
    << std::setprecision(1) << std::abs(static_cast<double>(ahead)) * 1e-9 << " s "
    << (ahead > 0 ? "ahead of" : "behind") << " its arrival (limit "
    << static_cast<double>(cfg_.max_time_offset_ns) * 1e-9 << " s): rejected";
  (ahead > 0 ? counters_.rejected_future : counters_.rejected_stale)
      .fetch_add(1, std::memory_order_relaxed);
  fail(m.str());
  return false;
}

void UdpMetaInput::handle_datagram(std::string_view data, bool nmea_socket, core::UtcNs received) {
  counters_.datagrams.fetch_add(1, std::memory_order_relaxed);
  counters_.last_receive_utc.store(received, std::memory_order_relaxed);
  auto fail = [&](const std::string& msg) {
    counters_.parse_errors.fetch_add(1, std::memory_order_relaxed);
    if (sink_.error) sink_.error(msg);
  };
  const bool looks_json = !data.empty() && data.front() == '{';
  if (looks_json) {
    auto a = parse_attitude_datagram(data);
    if (!a) return fail(a.error().message);
    if (!plausible_time("attitude", a->utc_ns, received, fail)) return;
    counters_.attitude_samples.fetch_add(1, std::memory_order_relaxed);
    counters_.last_latency_ns.store(received - a->utc_ns, std::memory_order_relaxed);
    if (sink_.attitude) sink_.attitude(*a);
    return;
  }
  if (!nmea_socket && attitude_fd_ >= 0 && nmea_fd_ >= 0) {
    return fail("non-JSON datagram on the attitude port");
  }
  // One or more sentences separated by CR/LF.
  std::size_t start = 0;
  bool any_sentence = false;
  while (start < data.size()) {
    std::size_t end = data.find('\n', start);
    if (end == std::string_view::npos) end = data.size();
    std::string_view line = data.substr(start, end - start);
    start = end + 1;
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.remove_suffix(1);
    if (line.empty()) continue;
    any_sentence = true;
    auto fix = parse_nmea(line);
    if (!fix) {
      if (fix.error().message.find("unsupported sentence type") != std::string::npos) {
        counters_.ignored_sentences.fetch_add(1, std::memory_order_relaxed);
        continue;
      }
      fail(fix.error().message);
      continue;
    }
    if (fix->type != NmeaType::kGga) {
      counters_.ignored_sentences.fetch_add(1, std::memory_order_relaxed);
      continue;
    }
    const core::UtcNs t = resolve_time_of_day(fix->time_of_day_ns, received);
    if (!plausible_time("GGA", t, received, fail)) continue;
    if (fix->gga_quality.value_or(0) == 0 || !fix->position_valid) {
      fail("GGA without a fix (quality 0): no position");
      continue;
    }
    auto nav = nav_sample_from_gga(*fix, t);
    if (!nav) {
      fail("GGA without an altitude: no position");
      continue;
    }
    counters_.nav_samples.fetch_add(1, std::memory_order_relaxed);
    counters_.last_latency_ns.store(received - t, std::memory_order_relaxed);
    if (sink_.nav) sink_.nav(*nav);
  }
  if (!any_sentence) fail("empty datagram (no NMEA sentence)");
}

}  // namespace aotrack::capture
