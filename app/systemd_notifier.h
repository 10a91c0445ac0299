#pragma once
// systemd Type=notify integration (libsystemd 252): READY, WATCHDOG, RELOADING, STOPPING and a
// free-text STATUS. Without NOTIFY_SOCKET (not started by systemd) every call is a no-op.

#include <chrono>
#include <optional>
#include <string>

namespace aotrack::app {

class SystemdNotifier {
 public:
  SystemdNotifier();
  bool enabled() const { return enabled_; }
  // The interval at which watchdog() must be called (half of WatchdogSec), when enabled.
  std::optional<std::chrono::microseconds> watchdog_interval() const { return watchdog_; }

  void ready(const std::string& status = {});
  void watchdog();
  void reloading();
  void stopping();
  void status(const std::string& text);

 private:
  void send(const std::string& state);
  bool enabled_ = false;
  std::optional<std::chrono::microseconds> watchdog_;
};

}  // namespace aotrack::app
