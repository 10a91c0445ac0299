#pragma once
// A warning that repeats (a camera fault, a bad datagram every 10 ms) is logged at most once per
// interval per key, with the count of the suppressed ones. Thread-safe.

#include <spdlog/spdlog.h>

#include <chrono>
#include <map>
#include <mutex>
#include <string>

namespace aotrack::app {

class RateLimitedLog {
 public:
  explicit RateLimitedLog(std::chrono::milliseconds interval = std::chrono::seconds(5))
      : interval_(interval) {}

  void warn(const std::string& key, const std::string& message) {
    log(spdlog::level::warn, key, message);
  }
  void error(const std::string& key, const std::string& message) {
    log(spdlog::level::err, key, message);
  }

  // At exit: for every key whose last repeats were kept out of the log, how many.
  void log_suppressed() const {
    std::lock_guard<std::mutex> l(m_);
    for (const auto& [key, e] : entries_) {
      if (e.suppressed == 0) continue;
      spdlog::log(e.level, "{} more '{}' messages suppressed since the last one logged ({} in all)",
                  e.suppressed, key, e.total);
    }
  }

  std::uint64_t total(const std::string& key) const {
    std::lock_guard<std::mutex> l(m_);
    const auto it = entries_.find(key);
    return it == entries_.end() ? 0 : it->second.total;
  }

 private:
  struct Entry {
    std::chrono::steady_clock::time_point last;
    std::uint64_t suppressed = 0;
    std::uint64_t total = 0;
    bool logged_once = false;
    spdlog::level::level_enum level = spdlog::level::warn;
  };

  void log(spdlog::level::level_enum level, const std::string& key, const std::string& message) {
    const auto now = std::chrono::steady_clock::now();
    std::lock_guard<std::mutex> l(m_);
    Entry& e = entries_[key];
    e.level = level;
    ++e.total;
    if (e.logged_once && now - e.last < interval_) {
      ++e.suppressed;
      return;
    }
    if (e.suppressed > 0) {
      spdlog::log(level, "{} ({} similar suppressed, {} in all)", message, e.suppressed, e.total);
    } else {
      spdlog::log(level, "{}", message);
    }
    e.suppressed = 0;
    e.last = now;
    e.logged_once = true;
  }

  std::chrono::milliseconds interval_;
  mutable std::mutex m_;
  std::map<std::string, Entry> entries_;
};

}  // namespace aotrack::app
