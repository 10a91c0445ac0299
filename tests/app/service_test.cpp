// Daemon service plumbing: Prometheus text, the HTTP status endpoint on loopback, and sd_notify
// against a fake NOTIFY_SOCKET.
#include <gtest/gtest.h>
#include <httplib.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <regex>
#include <sstream>

#include "app/metrics_text.h"
#include "app/status_server.h"
#include "app/systemd_notifier.h"

namespace aotrack::app {
namespace {

runtime::PipelineReport sample_report() {
  runtime::PipelineCounters c;
  c.submitted = 10;
  c.completed = 8;
  c.dropped_late = 1;
  c.dropped_input = 1;
  c.stages[1].latency.record(2'000'000);
  c.stages[1].late = 1;
  c.end_to_end.record(40'000'000);
  return runtime::make_report(c, 0, 0);
}

TEST(MetricsText, EveryLineIsValidExposition) {
  ServiceStatus s;
  s.active_tracks = 3;
  s.camera_connected = true;
  const std::string text = prometheus_text(sample_report(), s);
  const std::regex sample(
      R"(^[a-zA-Z_:][a-zA-Z0-9_:]*(\{[a-z_]+="[^"]*"(,[a-z_]+="[^"]*")*\})? [-+0-9.eE]+$)");
  const std::regex comment(R"(^# (HELP|TYPE) [a-zA-Z_:][a-zA-Z0-9_:]* .+$)");
  std::istringstream in(text);
  std::string line;
  int samples = 0;
  while (std::getline(in, line)) {
    const bool ok = std::regex_match(line, sample) || std::regex_match(line, comment);
    EXPECT_TRUE(ok) << line;
    samples += line[0] != '#';
  }
  EXPECT_GT(samples, 40);
  EXPECT_NE(text.find("aotrack_frames_total{outcome=\"dropped_late\"} 1"), std::string::npos);
  EXPECT_NE(text.find("aotrack_stage_deadline_misses_total{stage=\"flare\"} 1"), std::string::npos);
  EXPECT_NE(text.find("aotrack_active_tracks 3"), std::string::npos);
  // The attitude lines appear once a frame with attitude was tracked.
  EXPECT_EQ(text.find("aotrack_attitude_aided"), std::string::npos);
  const auto j = status_json(sample_report(), s);
  EXPECT_FALSE(j.contains("attitude"));
  EXPECT_EQ(j["frames"]["completed"], 8);
  EXPECT_NEAR(j["stages"]["flare"]["latency"]["max_ms"].get<double>(), 2.0, 1e-9);
}

TEST(MetricsText, TheAttitudeAidingStateIsReported) {
  ServiceStatus s;
  s.attitude_aided = true;
  s.attitude_sigma_deg = 0.037;
  const std::string text = prometheus_text(sample_report(), s);
  EXPECT_NE(text.find("aotrack_attitude_aided 1"), std::string::npos);
  EXPECT_NE(text.find("aotrack_attitude_sigma_degrees 0.037"), std::string::npos);
  const auto j = status_json(sample_report(), s);
  EXPECT_EQ(j["attitude"]["aided"], true);
  EXPECT_NEAR(j["attitude"]["sigma_deg"].get<double>(), 0.037, 1e-12);
}

TEST(StatusServer, ServesMetricsAndStatusOnLoopback) {
  StatusServer server(
      {"127.0.0.1", 0}, [] { return std::string("aotrack_up 1\n"); },
      [] { return std::string(R"({"state":"running"})"); });
  auto port = server.start();
  ASSERT_TRUE(port) << port.error().message;
  httplib::Client cli("127.0.0.1", *port);
  auto m = cli.Get("/metrics");
  ASSERT_TRUE(m);
  EXPECT_EQ(m->status, 200);
  EXPECT_EQ(m->body, "aotrack_up 1\n");
  EXPECT_NE(m->get_header_value("Content-Type").find("text/plain"), std::string::npos);
  auto s = cli.Get("/status");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->body, R"({"state":"running"})");
  EXPECT_EQ(cli.Get("/nothing")->status, 404);
  server.stop();
}

TEST(StatusServer, ServesTheLivePageAndEachCamerasLatestPreview) {
  auto jpeg = std::make_shared<const std::string>("\xFF\xD8 not really a JPEG");
  StatusServer server(
      {"127.0.0.1", 0}, [] { return std::string(); }, [] { return std::string("{}"); },
      [jpeg](const std::string& camera) {
        return camera == "left" ? PreviewImage{jpeg, 40} : PreviewImage{};
      });
  auto port = server.start();
  ASSERT_TRUE(port) << port.error().message;
  httplib::Client cli("127.0.0.1", *port);
  auto page = cli.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->get_header_value("Content-Type").find("text/html"), std::string::npos);
  EXPECT_NE(page->body.find("/live.js"), std::string::npos);
  for (const char* asset : {"/live.js", "/live.css", "/index.html"}) {
    auto a = cli.Get(asset);
    ASSERT_TRUE(a) << asset;
    EXPECT_EQ(a->status, 200) << asset;
    EXPECT_GT(a->body.size(), 100u) << asset;
  }
  auto p = cli.Get("/preview/left.jpg");
  ASSERT_TRUE(p);
  EXPECT_EQ(p->status, 200);
  EXPECT_EQ(p->body, *jpeg);
  EXPECT_EQ(p->get_header_value("Content-Type"), "image/jpeg");
  EXPECT_EQ(p->get_header_value("X-Frame-Index"), "40");
  EXPECT_EQ(cli.Get("/preview/right.jpg")->status, 404);  // no preview yet
  EXPECT_EQ(cli.Get("/preview/..%2Fetc.jpg")->status, 404);
  server.stop();
}

TEST(StatusServer, WithoutAPreviewSourceThePreviewsAreNotFound) {
  StatusServer server(
      {"127.0.0.1", 0}, [] { return std::string(); }, [] { return std::string(); });
  auto port = server.start();
  ASSERT_TRUE(port) << port.error().message;
  httplib::Client cli("127.0.0.1", *port);
  EXPECT_EQ(cli.Get("/preview/left.jpg")->status, 404);
  EXPECT_EQ(cli.Get("/")->status, 200);
  server.stop();
}

TEST(StatusServer, BindFailureIsAnError) {
  StatusServer a(
      {"127.0.0.1", 0}, [] { return std::string(); }, [] { return std::string(); });
  auto port = a.start();
  ASSERT_TRUE(port);
  StatusServer b(
      {"127.0.0.1", *port}, [] { return std::string(); }, [] { return std::string(); });
  auto r = b.start();
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find(std::to_string(*port)), std::string::npos);
}

TEST(SystemdNotifier, SendsStatesToNotifySocket) {
  const std::string path = ::testing::TempDir() + "aotrack_notify.sock";
  ::unlink(path.c_str());
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM, 0);
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  std::snprintf(a.sun_path, sizeof a.sun_path, "%s", path.c_str());
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  ::setenv("NOTIFY_SOCKET", path.c_str(), 1);
  ::setenv("WATCHDOG_USEC", "2000000", 1);
  ::setenv("WATCHDOG_PID", std::to_string(::getpid()).c_str(), 1);
  SystemdNotifier n;
  ASSERT_TRUE(n.enabled());
  ASSERT_TRUE(n.watchdog_interval());
  EXPECT_EQ(n.watchdog_interval()->count(), 1000000);
  n.ready("tracking");
  n.watchdog();
  n.reloading();
  n.stopping();
  std::vector<std::string> got;
  char buf[256];
  for (int i = 0; i < 4; ++i) {
    const ssize_t len = ::recv(fd, buf, sizeof buf, 0);  // datagrams already queued: no wait
    ASSERT_GT(len, 0);
    got.emplace_back(buf, static_cast<std::size_t>(len));
  }
  EXPECT_EQ(got[0], "READY=1\nSTATUS=tracking");
  EXPECT_EQ(got[1], "WATCHDOG=1");
  EXPECT_EQ(got[2], "RELOADING=1");
  EXPECT_EQ(got[3], "STOPPING=1");
  ::unsetenv("NOTIFY_SOCKET");
  ::unsetenv("WATCHDOG_USEC");
  ::unsetenv("WATCHDOG_PID");
  SystemdNotifier off;
  EXPECT_FALSE(off.enabled());
  off.ready();  // no-op, no crash
  ::close(fd);
  ::unlink(path.c_str());
}

}  // namespace
}  // namespace aotrack::app
