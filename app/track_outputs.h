#pragma once
// Where the daemon's tracks go: JSON lines (docs/tracks-format.md) to a file or stdout, and one
// UDP datagram per track record to a configured address. Called from the tracker stage only
// (in frame order, one frame at a time): not thread-safe by itself.

#include <cstdint>
#include <fstream>
#include <optional>
#include <string>

#include "config/daemon_config.h"
#include "core/status.h"
#include "tracking/track_report.h"

namespace aotrack::app {

class TrackOutputs {
 public:
  TrackOutputs() = default;
  ~TrackOutputs();
  TrackOutputs(const TrackOutputs&) = delete;
  TrackOutputs& operator=(const TrackOutputs&) = delete;

  // Opens the file (or stdout for "-") and the UDP socket; errors name the file or address.
  core::Status open(const config::OutputConfig& cfg);
  // Writes every track record of a frame. A UDP send failure is counted, not fatal.
  void write(const tracking::TrackerOutput& out);
  void flush();

  std::uint64_t lines() const { return lines_; }
  std::uint64_t udp_sent() const { return udp_sent_; }
  std::uint64_t udp_errors() const { return udp_errors_; }

 private:
  std::ofstream file_;
  bool to_stdout_ = false;
  int udp_fd_ = -1;
  std::uint64_t lines_ = 0, udp_sent_ = 0, udp_errors_ = 0;
};

}  // namespace aotrack::app
