#pragma once
// Status and metrics over HTTP (cpp-httplib): GET /metrics (Prometheus text) and GET /status
// (JSON). Binds to localhost by default: the endpoint is for the operator's tools on board, not
// for the network. Runs its own listener thread; the content callbacks are called on it and must
// be thread-safe.

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "core/result.h"

namespace httplib {
class Server;
}

namespace aotrack::app {

struct StatusServerConfig {
  std::string bind_address = "127.0.0.1";
  int port = 8078;  // 0: the kernel picks one (tests)
};

class StatusServer {
 public:
  StatusServer(StatusServerConfig config, std::function<std::string()> metrics,
               std::function<std::string()> status);
  ~StatusServer();
  StatusServer(const StatusServer&) = delete;
  StatusServer& operator=(const StatusServer&) = delete;

  // Binds and starts listening; the error names the address and port.
  core::Result<int> start();
  void stop();
  int port() const { return port_; }

 private:
  StatusServerConfig cfg_;
  std::function<std::string()> metrics_;
  std::function<std::string()> status_;
  std::unique_ptr<httplib::Server> server_;
  std::thread thread_;
  std::atomic<bool> listener_done_{false};
  int port_ = 0;
};

}  // namespace aotrack::app
