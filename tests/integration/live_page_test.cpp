// The live page in a real browser: a recorded flight replayed through the daemon, its page
// opened in headless Chromium (tests/integration/headless_chromium.h). Read from the page's DOM:
// the track table and the camera preview update while frames arrive, the page keeps answering
// the browser, and says so when the daemon is gone. A screenshot goes into the build tree
// (tests/live_page.png).
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "tests/app/run_command.h"
#include "tests/file_text.h"
#include "tests/integration/headless_chromium.h"

namespace aotrack {
namespace {

namespace fs = std::filesystem;
using test::run_command;

const std::string kBin = AOTRACK_BINARY;
const fs::path kSource = AOTRACK_SOURCE_DIR;
const fs::path kScreenshot = fs::path(AOTRACK_BUILD_DIR) / "tests" / "live_page.png";

bool port_open(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const bool ok = ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  ::close(fd);
  return ok;
}

// What the page shows, read from its DOM.
struct PageSample {
  int status_updates = 0, preview_updates = 0, track_rows = 0;
  long long frame = -1;
  std::string preview_frame, state, connected, first_row;
};

const char* kProbe = R"(JSON.stringify((() => {
  const d = document.body.dataset;
  const img = document.querySelector('#cameras img');
  const row = document.querySelector('#tracks tbody tr');
  return {status: +d.statusUpdates, preview: +d.previewUpdates, frame: +d.lastFrame,
          rows: +d.trackRows, connected: d.connected,
          state: document.getElementById('state').textContent,
          img: img ? (img.dataset.frame || '') : '', row: row ? row.innerText : ''};
})()))";

std::optional<PageSample> sample(test::HeadlessChromium& b) {
  const auto v = b.evaluate(kProbe);
  if (!v || !v->is_string()) return std::nullopt;
  const auto j = nlohmann::json::parse(v->get<std::string>(), nullptr, false);
  if (j.is_discarded()) return std::nullopt;
  PageSample s;
  s.status_updates = j.value("status", 0);
  s.preview_updates = j.value("preview", 0);
  s.track_rows = j.value("rows", 0);
  s.frame = j.value("frame", -1LL);
  s.preview_frame = j.value("img", "");
  s.state = j.value("state", "");
  s.connected = j.value("connected", "");
  s.first_row = j.value("row", "");
  return s;
}

TEST(LivePage, UpdatesTheTrackTableAndPreviewWhileFramesArrive) {
  const fs::path dir =
      fs::path(::testing::TempDir()) / ("aotrack_live_page_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path seq = dir / "seq";
  const auto sim =
      run_command(kBin + " sim " + (kSource / "tests/data/scenarios/short_headon.yaml").string() +
                  " --out " + seq.string() + " --size 640x480 --camera left");
  ASSERT_EQ(sim.exit_code, 0) << sim.err;

  // Half real-time speed: 51 frames over about 10 s, while the browser watches.
  const int port = 40000 + static_cast<int>(::getpid() % 20000);
  const std::string cmd =
      "exec " + kBin + " run --config " + (kSource / "config/aotrack.yaml").string() +
      " --source replay:" + seq.string() + " --speed 0.5 --tracks /dev/null --status-port " +
      std::to_string(port) + " 2>" + (dir / "daemon.log").string();
  const pid_t daemon = ::fork();
  ASSERT_GE(daemon, 0);
  if (daemon == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  for (int i = 0; i < 200 && !port_open(port); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_TRUE(port_open(port)) << "the daemon's page never came up:\n"
                               << test::slurp(dir / "daemon.log");

  std::vector<PageSample> samples;
  bool page_answered = true;
  std::string screenshot;
  {
    test::HeadlessChromium browser(dir / "profile");
    ASSERT_TRUE(browser.started()) << browser.error();
    ASSERT_TRUE(browser.open("http://127.0.0.1:" + std::to_string(port) + "/", 1400, 900))
        << browser.error() << "\n"
        << test::slurp(browser.log_file());
    // Watch while the replay runs (it ends by itself).
    for (int i = 0; i < 60 && ::waitpid(daemon, nullptr, WNOHANG) == 0; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
      const auto s = sample(browser);
      if (!s) {
        page_answered = false;
        break;
      }
      samples.push_back(*s);
      if (screenshot.empty() && s->track_rows > 0 && s->preview_updates >= 2) {
        screenshot = browser.screenshot();
      }
    }
    ::kill(daemon, SIGTERM);
    ::waitpid(daemon, nullptr, 0);
    // The daemon is gone: the page says so instead of showing the last state as current.
    std::optional<PageSample> after;
    for (int i = 0; i < 40; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
      after = sample(browser);
      if (!after || after->connected == "false") break;
    }
    ASSERT_TRUE(after) << browser.error();
    EXPECT_EQ(after->connected, "false");
    EXPECT_EQ(after->state, "unreachable");
  }
  ASSERT_TRUE(page_answered) << "the page stopped answering the browser";
  ASSERT_FALSE(samples.empty());

  std::set<long long> frames;
  std::set<std::string> previews;
  bool table_filled = false;
  for (const PageSample& s : samples) {
    if (s.frame >= 0) frames.insert(s.frame);
    if (!s.preview_frame.empty()) previews.insert(s.preview_frame);
    if (s.track_rows > 0 && (s.first_row.find("confirmed") != std::string::npos ||
                             s.first_row.find("tentative") != std::string::npos)) {
      table_filled = true;
    }
  }
  EXPECT_GE(frames.size(), 4u) << "the page did not follow the frames";
  EXPECT_GE(previews.size(), 3u) << "the preview did not change";
  EXPECT_TRUE(table_filled) << "no track in the table";
  EXPECT_GE(samples.back().status_updates, 5);
  EXPECT_EQ(samples.back().state == "running" || samples.back().state == "degraded", true)
      << samples.back().state;

  ASSERT_FALSE(screenshot.empty()) << "no screenshot taken (no track with a preview)";
  EXPECT_EQ(screenshot.rfind("\x89PNG", 0), 0u);
  test::spit(kScreenshot, screenshot);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace aotrack
