#pragma once
// Test helper: Debian's Chromium, headless, driven over the DevTools protocol on a pipe
// (--remote-debugging-pipe: commands on the browser's fd 3, replies on its fd 4, each message
// JSON ended by a NUL). Enough to open a page, evaluate script in it and take a screenshot; no
// Node, no Puppeteer. The browser runs with a throw-away profile and is killed on destruction.

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace aotrack::test {

class HeadlessChromium {
 public:
  // Starts the browser; started() is false (and error() says why) when it could not.
  explicit HeadlessChromium(const std::filesystem::path& profile_dir) : profile_(profile_dir) {
    std::filesystem::remove_all(profile_);
    std::filesystem::create_directories(profile_);
    int to_browser[2], from_browser[2];
    if (::pipe(to_browser) != 0 || ::pipe(from_browser) != 0) {
      error_ = "pipe() failed";
      return;
    }
    log_ = profile_.string() + "/../chromium.log";
    pid_ = ::fork();
    if (pid_ == 0) {
      // The protocol's descriptors are 3 (in) and 4 (out) in the browser.
      ::dup2(to_browser[0], 3);
      ::dup2(from_browser[1], 4);
      const int log = ::open(log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (log >= 0) {
        ::dup2(log, 1);
        ::dup2(log, 2);
      }
      for (int fd = 5; fd < 1024; ++fd) ::close(fd);
      const std::string profile_arg = "--user-data-dir=" + profile_.string();
      ::execlp("chromium", "chromium", "--headless", "--no-sandbox", "--disable-gpu",
               "--disable-dev-shm-usage", "--no-first-run", "--no-default-browser-check",
               "--remote-debugging-pipe", profile_arg.c_str(), "about:blank",
               static_cast<char*>(nullptr));
      ::_exit(127);
    }
    ::close(to_browser[0]);
    ::close(from_browser[1]);
    out_ = to_browser[1];
    in_ = from_browser[0];
    if (pid_ < 0) error_ = "fork() failed";
  }
  ~HeadlessChromium() {
    if (pid_ > 0) {
      call("Browser.close", {}, std::chrono::seconds(5));
      for (int i = 0; i < 50; ++i) {
        if (::waitpid(pid_, nullptr, WNOHANG) == pid_) {
          pid_ = -1;
          break;
        }
        ::usleep(100'000);
      }
      if (pid_ > 0) {
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, nullptr, 0);
      }
    }
    if (out_ >= 0) ::close(out_);
    if (in_ >= 0) ::close(in_);
    std::filesystem::remove_all(profile_);
  }
  HeadlessChromium(const HeadlessChromium&) = delete;
  HeadlessChromium& operator=(const HeadlessChromium&) = delete;

  bool started() const { return pid_ > 0 && error_.empty(); }
  const std::string& error() const { return error_; }
  const std::string& log_file() const { return log_; }

  // Opens `url` in a new page of `width` x `height` CSS px; false (error() says why) on failure.
  bool open(const std::string& url, int width, int height) {
    auto t = call("Target.createTarget", {{"url", "about:blank"}});
    if (!t) return false;
    auto a = call("Target.attachToTarget", {{"targetId", (*t)["targetId"]}, {"flatten", true}});
    if (!a) return false;
    session_ = (*a)["sessionId"].get<std::string>();
    if (!call("Emulation.setDeviceMetricsOverride",
              {{"width", width}, {"height", height}, {"deviceScaleFactor", 1}, {"mobile", false}}))
      return false;
    return static_cast<bool>(call("Page.navigate", {{"url", url}}));
  }

  // The value of a script expression in the page (returned by value), or nullopt when the page
  // did not answer within `wait` (a hung page) or the script threw.
  std::optional<nlohmann::json> evaluate(
      const std::string& expression, std::chrono::milliseconds wait = std::chrono::seconds(10)) {
    auto r = call("Runtime.evaluate", {{"expression", expression}, {"returnByValue", true}}, wait);
    if (!r || r->contains("exceptionDetails")) return std::nullopt;
    return (*r)["result"].value("value", nlohmann::json());
  }

  // The page as PNG bytes; empty on failure.
  std::string screenshot() {
    auto r = call("Page.captureScreenshot", {{"format", "png"}});
    return r ? base64_decode((*r)["data"].get<std::string>()) : std::string();
  }

  // One protocol call on the attached page (or the browser before open()); nullopt on an error
  // reply, a broken pipe or no reply within `wait`.
  std::optional<nlohmann::json> call(const std::string& method, nlohmann::json params,
                                     std::chrono::milliseconds wait = std::chrono::seconds(20)) {
    if (in_ < 0 || out_ < 0) return std::nullopt;
    const int id = ++next_id_;
    nlohmann::json msg{{"id", id}, {"method", method}, {"params", std::move(params)}};
    if (!session_.empty() && method.rfind("Target.", 0) != 0 && method.rfind("Browser.", 0) != 0) {
      msg["sessionId"] = session_;
    }
    std::string text = msg.dump();
    text.push_back('\0');
    for (std::size_t sent = 0; sent < text.size();) {
      const ssize_t n = ::write(out_, text.data() + sent, text.size() - sent);
      if (n <= 0) {
        error_ = method + ": the browser's pipe is closed";
        return std::nullopt;
      }
      sent += static_cast<std::size_t>(n);
    }
    const auto until = std::chrono::steady_clock::now() + wait;
    for (;;) {
      // Complete messages first; events and other replies are dropped.
      for (std::size_t end; (end = buffer_.find('\0')) != std::string::npos;) {
        const std::string one = buffer_.substr(0, end);
        buffer_.erase(0, end + 1);
        const auto j = nlohmann::json::parse(one, nullptr, false);
        if (j.is_discarded() || !j.contains("id") || j["id"] != id) continue;
        if (j.contains("error")) {
          error_ = method + ": " + j["error"].dump();
          return std::nullopt;
        }
        return j.value("result", nlohmann::json::object());
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          until - std::chrono::steady_clock::now());
      if (left.count() <= 0) {
        error_ = method + ": no reply within " + std::to_string(wait.count()) + " ms";
        return std::nullopt;
      }
      pollfd p{in_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
      char buf[65536];
      const ssize_t n = ::read(in_, buf, sizeof buf);
      if (n <= 0) {
        error_ = method + ": the browser closed its pipe (see " + log_ + ")";
        return std::nullopt;
      }
      buffer_.append(buf, static_cast<std::size_t>(n));
    }
  }

 private:
  static std::string base64_decode(const std::string& in) {
    std::string out;
    std::uint32_t acc = 0;
    int bits = 0;
    for (const char ch : in) {
      int v = -1;
      if (ch >= 'A' && ch <= 'Z') v = ch - 'A';
      if (ch >= 'a' && ch <= 'z') v = ch - 'a' + 26;
      if (ch >= '0' && ch <= '9') v = ch - '0' + 52;
      if (ch == '+') v = 62;
      if (ch == '/') v = 63;
      if (v < 0) continue;  // '=' padding, line breaks
      acc = (acc << 6) | static_cast<std::uint32_t>(v);
      bits += 6;
      if (bits >= 8) {
        bits -= 8;
        out.push_back(static_cast<char>((acc >> bits) & 0xFF));
      }
    }
    return out;
  }

  std::filesystem::path profile_;
  std::string log_;
  pid_t pid_ = -1;
  int out_ = -1, in_ = -1;
  int next_id_ = 0;
  std::string session_;
  std::string buffer_;
  std::string error_;
};

}  // namespace aotrack::test
