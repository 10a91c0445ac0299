#pragma once
// Status and metrics over HTTP (cpp-httplib): GET /metrics (Prometheus text), GET /status
// (JSON), and the live page: GET / (app/web/, compiled in) and GET /preview/<camera>.jpg (the
// latest annotated preview, encoded off the frame path; the server only hands out the bytes).
// Binds to localhost by default: the endpoint is for the operator's tools on board, not for the
// network. Runs its own listener thread; the content callbacks are called on it and must be
// thread-safe.

#include <atomic>
#include <cstdint>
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

// A camera's latest preview as JPEG bytes; no bytes while there is none (yet, or no such camera).
struct PreviewImage {
  std::shared_ptr<const std::string> jpeg;
  std::int64_t frame_index = -1;
};
using PreviewSource = std::function<PreviewImage(const std::string& camera)>;

class StatusServer {
 public:
  // Without a preview source, /preview/ answers 404 and the page shows no pictures.
  StatusServer(StatusServerConfig config, std::function<std::string()> metrics,
               std::function<std::string()> status, PreviewSource preview = {});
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
  PreviewSource preview_;
  std::unique_ptr<httplib::Server> server_;
  std::thread thread_;
  std::atomic<bool> listener_done_{false};
  int port_ = 0;
};

}  // namespace aotrack::app
