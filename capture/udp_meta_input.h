#pragma once
// Live meta input over UDP: NMEA 0183 GGA/RMC sentences (position) and the JSON attitude
// datagram (capture/attitude_datagram.h), on one or two ports. Each datagram holds one message
// (an NMEA datagram may hold several sentences separated by CR/LF).
//
// Clock alignment: GGA carries only the UTC time of day; it is resolved to the instant nearest
// the receive time (so a fix just before midnight is not put a day ahead). Every sample keeps its
// own sample time; the receive-minus-sample latency is tracked so the status can show a feed
// whose clock is off or whose data arrive late.
//
// Threading: one receive thread per input, started by start() and joined by stop() or the
// destructor. Samples go to the sink callback on that thread; the sink must be thread-safe.
// Malformed datagrams are counted by kind and never stop the thread.

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <thread>

#include "core/clock.h"
#include "core/meta_samples.h"
#include "core/result.h"

namespace aotrack::capture {

struct UdpMetaInputConfig {
  std::string bind_address = "127.0.0.1";
  // -1: input disabled; 0: the kernel picks a free port (tests); equal positive ports share one
  // socket that accepts both kinds (JSON attitude datagrams start with '{').
  int nmea_port = -1;
  int attitude_port = -1;
  // A sample whose time is further than this from its receive time, ahead (a clock ahead, a
  // wrong date) or behind (a stalled feed, a replayed log), is rejected and counted: one such
  // sample would otherwise open a gap in the meta feed that hides the good ones after it.
  std::int64_t max_time_offset_ns = 3'000'000'000;
  // Altitude of NMEA fixes: ellipsoidal when the GGA sentence gives the geoid separation.
  std::string validate() const;
};

struct UdpMetaCounters {
  std::atomic<std::uint64_t> datagrams{0};
  std::atomic<std::uint64_t> nav_samples{0};
  std::atomic<std::uint64_t> attitude_samples{0};
  std::atomic<std::uint64_t> parse_errors{0};       // every rejected datagram or sentence
  std::atomic<std::uint64_t> rejected_future{0};    // of those: stamped too far ahead
  std::atomic<std::uint64_t> rejected_stale{0};     // of those: stamped too far behind
  std::atomic<std::uint64_t> ignored_sentences{0};  // well-formed but unused (GSV, invalid fix)
  std::atomic<std::int64_t> last_latency_ns{0};     // receive time - sample time
  std::atomic<std::int64_t> last_receive_utc{0};
};

class UdpMetaInput {
 public:
  struct Sink {
    std::function<void(const core::NavSample&)> nav;
    std::function<void(const core::AttitudeSample&)> attitude;
    // Optional: the text of each rejected datagram's error (for rate-limited logging).
    std::function<void(const std::string&)> error;
  };

  UdpMetaInput(UdpMetaInputConfig config, Sink sink, const core::Clock& clock);
  ~UdpMetaInput();
  UdpMetaInput(const UdpMetaInput&) = delete;
  UdpMetaInput& operator=(const UdpMetaInput&) = delete;

  // Binds the sockets and starts the receive thread(s). An error names the address and port.
  core::Result<bool> start();
  void stop();

  // The bound ports (useful with port 0 in tests: the kernel picks one).
  int nmea_port() const { return nmea_bound_; }
  int attitude_port() const { return attitude_bound_; }
  const UdpMetaCounters& counters() const { return counters_; }

  // Parses one datagram as the receive thread does (exposed for the fuzz target and tests).
  void handle_datagram(std::string_view data, bool nmea_socket, core::UtcNs received);

 private:
  void receive_loop(int fd, bool nmea_socket);
  // False (counted, reported through `fail`) when `sample` is too far from `received`.
  template <class Fail>
  bool plausible_time(const char* what, core::UtcNs sample, core::UtcNs received, Fail&& fail);

  UdpMetaInputConfig cfg_;
  Sink sink_;
  const core::Clock& clock_;
  UdpMetaCounters counters_;
  int nmea_fd_ = -1;
  int attitude_fd_ = -1;
  int nmea_bound_ = 0;
  int attitude_bound_ = 0;
  int wake_pipe_[2] = {-1, -1};
  std::thread nmea_thread_;
  std::thread attitude_thread_;
};

}  // namespace aotrack::capture
