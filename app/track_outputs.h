#pragma once
// Where the daemon's tracks go: JSON lines (docs/tracks-format.md) to a file or stdout, and one
// UDP datagram per track record to a configured address. Called from the tracker stage only
// (in frame order, one frame at a time): not thread-safe by itself, but the counters may be
// read from any thread.
//
// Each frame's lines reach the file in one write(2) before the next frame is taken, so a
// crash or SIGKILL loses at most the frame being written. A failed write (disk full, a reader
// that closed the pipe) is never silent: the lines are counted as lost, the first reason is
// kept (`file_error()`), and the daemon reports both and exits non-zero.

#include <atomic>
#include <cstdint>
#include <mutex>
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
  // Writes every track record of a frame. Failures are counted, not fatal.
  void write(const tracking::TrackerOutput& out);

  std::uint64_t lines() const { return lines_.load(); }            // written in full
  std::uint64_t lines_lost() const { return lines_lost_.load(); }  // not written (errors)
  std::uint64_t write_errors() const { return write_errors_.load(); }
  std::uint64_t udp_sent() const { return udp_sent_.load(); }
  std::uint64_t udp_errors() const { return udp_errors_.load(); }
  // "<file>: <reason>" of the first failed file write; empty while none failed.
  std::string file_error() const;
  // "tracks_udp <address>: <reason>" of the last failed send; empty while none failed.
  std::string udp_error() const;
  const std::string& file_name() const { return file_name_; }  // "" when none, "-" = stdout

 private:
  bool write_all(const std::string& bytes, std::string& why);

  int fd_ = -1;
  bool own_fd_ = false;
  std::string file_name_;
  int udp_fd_ = -1;
  std::string udp_address_;
  std::atomic<std::uint64_t> lines_{0}, lines_lost_{0}, write_errors_{0}, udp_sent_{0},
      udp_errors_{0};
  mutable std::mutex error_m_;
  std::string file_error_, udp_error_;
};

}  // namespace aotrack::app
