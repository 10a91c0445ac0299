// End to end with a live source: the daemon (`aotrack run`) captures from Aravis' in-process fake
// camera (aravis:Fake_1, a real libaravis device with its GenICam features and stream thread),
// receives live position (NMEA GGA) and attitude (JSON) datagrams over real UDP sockets on
// loopback, writes tracks and annotated previews, and reports the camera and meta counters in its
// closing summary. Also: a missing V4L2 device and a bad camera setting are clear errors.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "tests/app/run_command.h"
#include "tests/file_text.h"

namespace aotrack {
namespace {

namespace fs = std::filesystem;
using test::run_command;
using test::slurp;

const std::string kBin = AOTRACK_BINARY;

// "$<body>*CS\r\n" with the NMEA 0183 XOR checksum.
std::string nmea(const std::string& body) {
  unsigned cs = 0;
  for (const char c : body) cs ^= static_cast<unsigned char>(c);
  char tail[8];
  std::snprintf(tail, sizeof tail, "*%02X\r\n", cs);
  return "$" + body + tail;
}

void send_udp(int port, const std::string& payload) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<std::uint16_t>(port));
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::sendto(fd, payload.data(), payload.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to);
  ::close(fd);
}

// The ownship's navigation now (level over the Alps): one GGA and one attitude datagram,
// stamped `ahead_ns` after the present (0: a good sample).
void send_meta_now(int nmea_port, int att_port, std::int64_t ahead_ns = 0) {
  const auto now = std::chrono::system_clock::now() + std::chrono::nanoseconds(ahead_ns);
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(now.time_since_epoch());
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  std::tm tm{};
  ::gmtime_r(&t, &tm);
  const int cs = static_cast<int>((ns.count() / 10'000'000) % 100);
  char gga[128];
  std::snprintf(gga, sizeof gga,
                "GPGGA,%02d%02d%02d.%02d,4657.000,N,00727.000,E,1,12,0.8,3000.0,M,48.5,M,,",
                tm.tm_hour, tm.tm_min, tm.tm_sec, cs);
  send_udp(nmea_port, nmea(gga));
  send_udp(att_port, "{\"type\": \"attitude\", \"utc_ns\": " + std::to_string(ns.count()) +
                         ", \"roll_deg\": 0.0, \"pitch_deg\": 2.0, \"yaw_deg\": 180.0}");
}

class LiveCamera : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) / ("aotrack_live_it_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream cam(dir_ / "camera.yaml");
    cam << "id: fake\n"
           "intrinsics: {width: 640, height: 480, fx: 600, fy: 600, cx: 319.5, cy: 239.5,\n"
           "             distortion: {k1: 0, k2: 0, p1: 0, p2: 0, k3: 0}}\n"
           "mount_deg: {roll: 0, pitch: 0, yaw: 0}\n";
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A daemon config for the fake camera; `extra` is appended (top-level keys).
  fs::path write_config(const std::string& camera_source, const std::string& extra) {
    const fs::path p = dir_ / "aotrack.yaml";
    std::ofstream c(p);
    c << "cameras:\n  - id: fake\n    file: " << (dir_ / "camera.yaml").string() << "\n"
      << "camera_source:\n"
      << camera_source << "outputs:\n  tracks_file: " << (dir_ / "tracks.jsonl").string() << "\n"
      << "  preview_dir: " << (dir_ / "preview").string() << "\n  preview_every_n: 5\n"
      << "status:\n  enabled: false\n"
      << extra;
    return p;
  }

  // `aotrack run` on `cfg` from `source`, `extra` appended to the command line.
  static test::CommandOutput run_daemon(const fs::path& cfg, const std::string& source,
                                        const std::string& extra) {
    return run_command(kBin + " run --config " + cfg.string() + " --source " + source + " " +
                       extra);
  }

  // 20 frames from the fake camera at 10 Hz with live meta over UDP on ports of this process's own
  // (ctest may run other tests at the same time): `send(nmea_port, attitude_port, k)` runs every
  // 50 ms from before the daemon is up to its end, k counting from 0. Returns the run's output.
  test::CommandOutput capture_with_meta(const std::function<void(int, int, int)>& send) {
    const int nmea_port = 20000 + static_cast<int>(::getpid() % 20000);
    const int att_port = nmea_port + 1;
    const fs::path cfg = write_config(
        "  fake_interface: true\n  frame_rate_hz: 10\n  pixel_format: Mono8\n",
        "meta:\n  bind_address: 127.0.0.1\n  nmea_udp_port: " + std::to_string(nmea_port) +
            "\n  attitude_udp_port: " + std::to_string(att_port) + "\n  max_age_s: 1.0\n");
    std::atomic<bool> stop{false};
    std::thread sender([&] {
      for (int k = 0; !stop; ++k) {
        send(nmea_port, att_port, k);
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
    });
    auto r = run_daemon(cfg, "aravis:Fake_1",
                        "--max-frames 20 --summary-json " + (dir_ / "summary.json").string());
    stop = true;
    sender.join();
    return r;
  }

  fs::path dir_;
};

TEST_F(LiveCamera, FakeAravisCameraWithLiveUdpMetaRunsTheWholePipeline) {
  // The ownship's navigation, sent at 20 Hz while the daemon runs.
  const auto r = capture_with_meta(
      [](int nmea_port, int att_port, int) { send_meta_now(nmea_port, att_port); });
  ASSERT_EQ(r.exit_code, 0) << r.err;

  const auto s = nlohmann::json::parse(slurp(dir_ / "summary.json"));
  SCOPED_TRACE(s.dump(2));
  EXPECT_EQ(s["source"], "aravis:Fake_1");
  // Every captured frame is accounted for: completed or dropped at a defined point.
  const auto& f = s["frames"];
  EXPECT_EQ(f["submitted"].get<int>(), 20);
  EXPECT_EQ(f["completed"].get<int>() + f["dropped_input"].get<int>() +
                f["dropped_late"].get<int>() + f["failed"].get<int>(),
            20);
  EXPECT_GT(f["completed"].get<int>(), 0);
  EXPECT_EQ(f["failed"], 0);
  ASSERT_TRUE(s.contains("camera"));
  EXPECT_GE(s["camera"]["frames"].get<int>(), 20);
  EXPECT_EQ(s["camera"]["errors"], 0);
  EXPECT_EQ(s["camera"]["size_mismatch"], 0);
  ASSERT_TRUE(s.contains("meta"));
  EXPECT_GT(s["meta"]["nav_samples"].get<int>(), 0);
  EXPECT_GT(s["meta"]["attitude_samples"].get<int>(), 0);
  EXPECT_EQ(s["meta"]["rejected"], 0);
  EXPECT_TRUE(s["meta_fresh"].get<bool>()) << "the live meta did not reach the frames";

  // One JSON object per track per frame; every line parses.
  std::ifstream tracks(dir_ / "tracks.jsonl");
  EXPECT_TRUE(tracks.good());
  for (std::string line; std::getline(tracks, line);) {
    EXPECT_TRUE(nlohmann::json::accept(line)) << line;
  }
  // Previews of every 5th frame, written as PNGs.
  ASSERT_TRUE(s.contains("preview"));
  EXPECT_GE(s["preview"]["written"].get<int>(), 1);
  EXPECT_EQ(s["preview"]["errors"], 0);
  int pngs = 0;
  for (const auto& e : fs::directory_iterator(dir_ / "preview")) {
    if (e.path().extension() == ".png" && fs::file_size(e.path()) > 1000) ++pngs;
  }
  EXPECT_EQ(pngs, s["preview"]["written"].get<int>());
}

// Meta stamped 10 s and an hour ahead, twice a second among good samples: rejected and counted, and
// the meta stays fresh (before, the future sample opened a gap in the meta feed that made every
// frame's meta invalid until its time came).
TEST_F(LiveCamera, FutureDatedMetaIsRejectedAndDoesNotHideTheGoodSamples) {
  const auto r = capture_with_meta([](int nmea_port, int att_port, int k) {
    // Twice a second: samples 10 s and 1 h ahead.
    if (k % 10 == 5) {
      send_meta_now(nmea_port, att_port, 10'000'000'000);
      send_meta_now(nmea_port, att_port, 3'600'000'000'000);
    }
    send_meta_now(nmea_port, att_port);
  });
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto s = nlohmann::json::parse(slurp(dir_ / "summary.json"));
  SCOPED_TRACE(s.dump(2));
  EXPECT_GT(s["meta"]["nav_samples"].get<int>(), 0);
  EXPECT_GT(s["meta"]["attitude_samples"].get<int>(), 0);
  EXPECT_GE(s["meta"]["rejected_future"].get<int>(), 4);
  EXPECT_EQ(s["meta"]["rejected_future"], s["meta"]["rejected"]);
  EXPECT_TRUE(s["meta_fresh"].get<bool>()) << "a future-dated sample hid the good ones";
}

TEST_F(LiveCamera, UnreadableDtmDegradesTheServiceInsteadOfStoppingIt) {
  std::ofstream(dir_ / "broken.tif") << "not a GeoTIFF";
  const fs::path cfg =
      write_config("  fake_interface: true\n", "dtm: " + (dir_ / "broken.tif").string() + "\n");
  const auto r = run_daemon(cfg, "aravis:Fake_1",
                            "--max-frames 3 --summary-json " + (dir_ / "summary.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("broken.tif"), std::string::npos) << r.err;
  const auto s = nlohmann::json::parse(slurp(dir_ / "summary.json"));
  EXPECT_EQ(s["state"], "degraded") << s.dump(2);
  EXPECT_FALSE(s["dtm_available"].get<bool>());
  bool named = false;
  for (const auto& f : s["faults"])
    named = named || f.get<std::string>().find("broken.tif") != std::string::npos;
  EXPECT_TRUE(named) << s["faults"].dump();
  EXPECT_EQ(s["frames"]["submitted"], 3);
}

TEST_F(LiveCamera, MissingV4l2DeviceIsAnErrorNamingIt) {
  const fs::path cfg = write_config("  frame_rate_hz: 10\n", "");
  const auto r = run_daemon(cfg, "v4l2:/dev/video-aotrack-missing", "--max-frames 1");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("/dev/video-aotrack-missing"), std::string::npos) << r.err;
}

TEST_F(LiveCamera, WrongPixelFormatForTheCameraKindIsAnErrorNamingTheField) {
  const fs::path cfg = write_config("  fake_interface: true\n  pixel_format: YUYV\n", "");
  const auto r = run_daemon(cfg, "aravis:Fake_1", "--max-frames 1");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("camera_source.pixel_format"), std::string::npos) << r.err;
}

TEST_F(LiveCamera, CameraSizeDifferentFromTheModelIsAnError) {
  const fs::path cfg = write_config("  fake_interface: true\n  width: 320\n  height: 240\n", "");
  const auto r = run_daemon(cfg, "aravis:Fake_1", "--max-frames 1");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("camera_source.width/height"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace aotrack
