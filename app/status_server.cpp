#include "app/status_server.h"

#include <httplib.h>

#include <cerrno>
#include <cstring>

#include "app/web_assets.h"
#include "runtime/thread_priority.h"

namespace aotrack::app {

StatusServer::StatusServer(StatusServerConfig config, std::function<std::string()> metrics,
                           std::function<std::string()> status, PreviewSource preview)
    : cfg_(std::move(config)),
      metrics_(std::move(metrics)),
      status_(std::move(status)),
      preview_(std::move(preview)) {}

StatusServer::~StatusServer() { stop(); }

namespace {
constexpr std::size_t kWorkers = 32;

// httplib's pool, its workers at background priority: requests yield the cores to the frames.
// (They never run OpenCV or TBB work, so no pipeline thread can inherit their priority.)
class BackgroundPool : public httplib::TaskQueue {
 public:
  explicit BackgroundPool(std::size_t n) : pool_(n) {}
  void enqueue(std::function<void()> fn) override {
    pool_.enqueue([fn = std::move(fn)] {
      runtime::lower_this_thread_priority();  // once per thread in effect: it never lowers back
      fn();
    });
  }
  void shutdown() override { pool_.shutdown(); }

 private:
  httplib::ThreadPool pool_;
};

std::string reason() {
  return errno != 0 ? std::string(std::strerror(errno)) : std::string("address not available");
}
}  // namespace

core::Result<int> StatusServer::start() {
  server_ = std::make_unique<httplib::Server>();
  // httplib's default adds SO_REUSEPORT, which would let a second daemon share the port
  // silently; keep only SO_REUSEADDR so a port in use is a clear error.
  server_->set_socket_options([](int sock) {
    int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  // Monitoring must answer while other clients idle: each connection has its own worker (a
  // pool larger than any monitoring setup needs, at background priority), a read may wait 1 s at
  // most, a kept-alive connection serves a few requests and is closed after 1 s idle, and requests
  // are small.
  server_->new_task_queue = [] { return new BackgroundPool(kWorkers); };
  server_->set_read_timeout(1, 0);
  server_->set_write_timeout(1, 0);
  server_->set_keep_alive_max_count(4);
  server_->set_keep_alive_timeout(1);
  server_->set_payload_max_length(4096);
  server_->Get("/metrics", [this](const httplib::Request&, httplib::Response& res) {
    res.set_content(metrics_(), "text/plain; version=0.0.4; charset=utf-8");
  });
  server_->Get("/status", [this](const httplib::Request&, httplib::Response& res) {
    res.set_content(status_(), "application/json");
    res.set_header("Cache-Control", "no-store");
  });
  for (const WebAsset& a : web_assets()) {
    auto serve = [&a](const httplib::Request&, httplib::Response& res) {
      res.set_content(a.body.data(), a.body.size(), std::string(a.content_type));
    };
    server_->Get(std::string(a.path), serve);
    if (a.path == "/index.html") server_->Get("/", serve);
  }
  server_->Get(R"(/preview/([A-Za-z0-9_.-]{1,64})\.jpg)",
               [this](const httplib::Request& req, httplib::Response& res) {
                 const PreviewImage p = preview_ ? preview_(req.matches[1]) : PreviewImage{};
                 if (!p.jpeg) {
                   res.status = 404;
                   res.set_content("no preview for this camera yet\n", "text/plain");
                   return;
                 }
                 res.set_content(*p.jpeg, "image/jpeg");
                 res.set_header("Cache-Control", "no-store");
                 res.set_header("X-Frame-Index", std::to_string(p.frame_index));
               });
  // httplib returns no reason; errno still holds the failed bind()'s or listen()'s.
  errno = 0;
  if (cfg_.port == 0) {
    port_ = server_->bind_to_any_port(cfg_.bind_address);
    if (port_ < 0) {
      return core::Error{"status server: cannot bind " + cfg_.bind_address + ": " + reason()};
    }
  } else {
    if (!server_->bind_to_port(cfg_.bind_address, cfg_.port)) {
      return core::Error{"status server: cannot bind " + cfg_.bind_address + ":" +
                         std::to_string(cfg_.port) + ": " + reason()};
    }
    port_ = cfg_.port;
  }
  // bind_to_port() already listens: connections queue in the backlog until the accept loop runs.
  listener_done_ = false;
  thread_ = std::thread([this] {
    runtime::lower_this_thread_priority();
    server_->listen_after_bind();
    listener_done_ = true;
  });
  return port_;
}

void StatusServer::stop() {
  // httplib's stop() is a no-op until the accept loop has started; a stop() racing a fresh
  // start() would leave the thread listening forever. The loop starts at once, so wait for it.
  while (server_ && thread_.joinable() && !server_->is_running() && !listener_done_) {
    std::this_thread::yield();
  }
  if (server_) server_->stop();
  if (thread_.joinable()) thread_.join();
  server_.reset();
}

}  // namespace aotrack::app
