// The Aravis camera source against Aravis' own fakes: the in-process "Fake" camera fed with
// frames made here through its fill-pattern callback, and the GigE Vision fake camera
// (arv-fake-gv-camera-0.8) on 127.0.0.1, streaming, killed and restarted.
#include "capture/aravis_source.h"

#include <arv.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <opencv2/core.hpp>

extern char** environ;

namespace aotrack::capture {
namespace {

using std::chrono::milliseconds;

// ---------------------------------------------------------------------------------------------
// In-process Fake camera.

constexpr int kSensorW = 320;
constexpr int kSensorH = 240;

// "Recorded" full-sensor frames, fed in turn: frame id i gets recorded[i % size]. Noise plus a
// bright dot whose position encodes the index, so that no two frames are alike.
struct Feed {
  std::vector<cv::Mat> recorded;  // CV_8UC1, kSensorH x kSensorW; read-only once streaming
  bool mono16 = false;            // write 16-bit pixels: recorded << 8 | low-byte noise
};

std::vector<cv::Mat> make_recorded(int n) {
  std::vector<cv::Mat> out;
  for (int i = 0; i < n; ++i) {
    cv::Mat m(kSensorH, kSensorW, CV_8UC1);
    cv::RNG rng(static_cast<std::uint64_t>(1000 + i));
    rng.fill(m, cv::RNG::UNIFORM, 0, 200);
    const int cx = 20 + 37 * i % (kSensorW - 40), cy = 20 + 23 * i % (kSensorH - 40);
    m(cv::Rect(cx - 2, cy - 2, 5, 5)).setTo(255);
    out.push_back(m);
  }
  return out;
}

// ArvFakeCameraFillPattern: runs on the fake stream's thread for each frame; the buffer's
// region (x, y, width, height) is the camera's current ROI.
void fill_from_feed(ArvBuffer* buffer, void* data, guint32 /*exposure_us*/, guint32 /*gain*/,
                    ArvPixelFormat /*format*/) {
  const auto* feed = static_cast<const Feed*>(data);
  const std::uint64_t id = arv_buffer_get_frame_id(buffer);
  const cv::Mat& src = feed->recorded[id % feed->recorded.size()];
  const int x = arv_buffer_get_image_x(buffer), y = arv_buffer_get_image_y(buffer);
  const int w = arv_buffer_get_image_width(buffer), h = arv_buffer_get_image_height(buffer);
  size_t size = 0;
  // The buffer is ours to fill (Aravis' own fill pattern writes the same memory).
  auto* out = static_cast<std::uint8_t*>(const_cast<void*>(arv_buffer_get_data(buffer, &size)));
  if (out == nullptr || x + w > src.cols || y + h > src.rows) return;
  for (int r = 0; r < h; ++r) {
    const std::uint8_t* s = src.ptr<std::uint8_t>(y + r) + x;
    if (feed->mono16) {
      for (int c = 0; c < w; ++c) {
        const std::size_t o = 2 * (static_cast<std::size_t>(r) * w + c);
        out[o] = static_cast<std::uint8_t>((r * 7 + c * 13) & 0xff);  // low byte: dropped
        out[o + 1] = s[c];
      }
    } else {
      std::memcpy(out + static_cast<std::size_t>(r) * w, s, static_cast<std::size_t>(w));
    }
  }
}

AravisHooks fake_hooks(Feed* feed) {
  AravisHooks hooks;
  hooks.on_camera_opened = [feed](ArvCamera* camera) {
    ArvDevice* device = arv_camera_get_device(camera);
    ASSERT_TRUE(ARV_IS_FAKE_DEVICE(device));
    ArvFakeCamera* fake = arv_fake_device_get_fake_camera(ARV_FAKE_DEVICE(device));
    arv_fake_camera_write_register(fake, ARV_FAKE_CAMERA_REGISTER_SENSOR_WIDTH, kSensorW);
    arv_fake_camera_write_register(fake, ARV_FAKE_CAMERA_REGISTER_SENSOR_HEIGHT, kSensorH);
    arv_fake_camera_set_fill_pattern(fake, fill_from_feed, feed);
  };
  return hooks;
}

AravisConfig fake_config() {
  AravisConfig c;
  c.camera = "Fake_1";
  c.enable_fake_interface = true;
  c.frame_rate_hz = 100.0;
  c.buffer_count = 4;
  return c;
}

// Pulls up to `want` frames, giving up after `max_calls` empty calls.
std::vector<CapturedFrame> pull(AravisSource& src, std::size_t want, int max_calls,
                                milliseconds timeout = milliseconds(500)) {
  std::vector<CapturedFrame> out;
  for (int i = 0; i < max_calls && out.size() < want; ++i) {
    auto r = src.next(timeout);
    EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
    if (!r.ok()) break;
    if (r->has_value()) out.push_back(std::move(**r));
  }
  return out;
}

TEST(AravisSourceFake, DeliversTheFedFramesWithRoiExposureAndGain) {
  Feed feed{make_recorded(7), false};
  AravisConfig cfg = fake_config();
  cfg.roi = {16, 8, 160, 120};
  cfg.exposure_us = 5000.0;
  cfg.gain_db = 3.0;  // the fake camera has only GainRaw (0 .. 10): raw units
  auto src = AravisSource::open(cfg, fake_hooks(&feed));
  ASSERT_TRUE(src.ok()) << src.error().message;
  AravisSource& s = **src;
  EXPECT_EQ(s.describe(), "aravis:Fake_1 160x120 Mono8");

  ArvCamera* cam = s.arv_camera();
  ASSERT_NE(cam, nullptr);
  GError* err = nullptr;
  EXPECT_DOUBLE_EQ(arv_camera_get_exposure_time(cam, &err), 5000.0);
  EXPECT_EQ(err, nullptr);
  g_clear_error(&err);
  EXPECT_DOUBLE_EQ(arv_camera_get_gain(cam, &err), 3.0);
  EXPECT_EQ(err, nullptr);
  g_clear_error(&err);
  gint x = -1, y = -1, w = -1, h = -1;
  arv_camera_get_region(cam, &x, &y, &w, &h, &err);
  g_clear_error(&err);
  EXPECT_EQ(x, 16);
  EXPECT_EQ(y, 8);
  EXPECT_EQ(w, 160);
  EXPECT_EQ(h, 120);

  const auto frames = pull(s, 12, 60);
  ASSERT_EQ(frames.size(), 12u);
  const cv::Rect roi(16, 8, 160, 120);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const auto& f = frames[i];
    ASSERT_EQ(f.image.type(), CV_8UC1);
    ASSERT_EQ(f.image.size(), cv::Size(160, 120));
    const cv::Mat expected = feed.recorded[f.sequence % feed.recorded.size()](roi);
    EXPECT_EQ(cv::norm(f.image, expected, cv::NORM_INF), 0.0) << "frame id " << f.sequence;
    EXPECT_GT(f.utc_ns, core::UtcNs{1'577'836'800} * core::kNsPerSecond);  // after 2020: UTC
    if (i > 0) {
      EXPECT_GT(f.sequence, frames[i - 1].sequence);
      EXPECT_GE(f.utc_ns, frames[i - 1].utc_ns);
    }
  }
  const SourceStats st = s.stats();
  EXPECT_TRUE(st.connected);
  EXPECT_EQ(st.frames, 12u);
  EXPECT_EQ(st.errors, 0u);
  EXPECT_EQ(st.reconnects, 0u);
  // Every frame id between the first and the last is either delivered or counted lost.
  EXPECT_EQ(frames.back().sequence - frames.front().sequence + 1, st.frames + st.lost);
}

TEST(AravisSourceFake, FullSensorMono16IsReducedToItsHighByte) {
  Feed feed{make_recorded(3), true};
  AravisConfig cfg = fake_config();
  cfg.pixel_format = "Mono16";
  auto src = AravisSource::open(cfg, fake_hooks(&feed));
  ASSERT_TRUE(src.ok()) << src.error().message;
  EXPECT_EQ((*src)->describe(), "aravis:Fake_1 320x240 Mono16");
  const auto frames = pull(**src, 4, 40);
  ASSERT_EQ(frames.size(), 4u);
  for (const auto& f : frames) {
    ASSERT_EQ(f.image.size(), cv::Size(kSensorW, kSensorH));
    EXPECT_EQ(cv::norm(f.image, feed.recorded[f.sequence % 3], cv::NORM_INF), 0.0);
  }
}

TEST(AravisSourceConfig, UnknownCameraNamesItAndListsTheCamerasFound) {
  AravisConfig cfg = fake_config();
  cfg.camera = "NoSuchCam-42";
  auto src = AravisSource::open(cfg);
  ASSERT_FALSE(src.ok());
  const std::string& m = src.error().message;
  EXPECT_NE(m.find("'NoSuchCam-42' not found"), std::string::npos) << m;
  EXPECT_NE(m.find("cameras found"), std::string::npos) << m;
  EXPECT_NE(m.find("'Fake_1'"), std::string::npos) << m;
}

TEST(AravisSourceConfig, InvalidFieldsAreNamedWithTheirRange) {
  AravisConfig cfg = fake_config();
  EXPECT_EQ(cfg.validate(), "");
  cfg.roi.width = -5;
  cfg.buffer_count = 1;
  cfg.pixel_format = "RGB8";
  cfg.packet_size_bytes = 100;
  const std::string e = cfg.validate();
  EXPECT_NE(e.find("roi.width -5 outside 1 .. 65536 (or 0 = the rest of the sensor)"),
            std::string::npos) << e;
  EXPECT_NE(e.find("buffer_count 1 outside 2 .. 256"), std::string::npos) << e;
  EXPECT_NE(e.find("pixel_format 'RGB8' not one of auto, Mono8, Mono16"), std::string::npos) << e;
  EXPECT_NE(e.find("packet_size_bytes 100"), std::string::npos) << e;
  auto src = AravisSource::open(cfg);
  ASSERT_FALSE(src.ok());
  EXPECT_NE(src.error().message.find("roi.width -5"), std::string::npos);
}

TEST(AravisSourceConfig, RoiOutsideTheSensorIsNamedAtOpen) {
  Feed feed{make_recorded(1), false};
  AravisConfig cfg = fake_config();
  cfg.roi = {200, 0, 200, 0};  // 200 + 200 > 320
  auto src = AravisSource::open(cfg, fake_hooks(&feed));
  ASSERT_FALSE(src.ok());
  const std::string& m = src.error().message;
  EXPECT_NE(m.find("aravis camera 'Fake_1'"), std::string::npos) << m;
  EXPECT_NE(m.find("roi.width 200 outside 1 .. 120"), std::string::npos) << m;
  cfg.roi = {0, 240, 0, 0};
  auto src2 = AravisSource::open(cfg, fake_hooks(&feed));
  ASSERT_FALSE(src2.ok());
  EXPECT_NE(src2.error().message.find("roi.y 240 outside 0 .. 239"), std::string::npos)
      << src2.error().message;
}

// ---------------------------------------------------------------------------------------------
// GigE Vision fake camera on loopback (a child process).

constexpr const char* kFakeGv = "/usr/bin/arv-fake-gv-camera-0.8";
constexpr const char* kSerial = "TEST01";
constexpr const char* kDeviceId = "Aravis-Fake-TEST01";

bool device_listed(const char* id) {
  arv_update_device_list();
  for (unsigned i = 0; i < arv_get_n_devices(); ++i) {
    const char* d = arv_get_device_id(i);
    if (d != nullptr && std::string(d) == id) return true;
  }
  return false;
}

class FakeGvCamera : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(kFakeGv)) {
      GTEST_SKIP() << kFakeGv << " not installed (Debian package aravis-tools)";
    }
    // Only one GigE fake can listen on 127.0.0.1:3956: serialise with other test processes.
    lock_fd_ = ::open("/tmp/aotrack-arv-fake-gv.lock", O_CREAT | O_RDWR | O_CLOEXEC, 0666);
    ASSERT_GE(lock_fd_, 0);
    ASSERT_EQ(::flock(lock_fd_, LOCK_EX), 0);
  }
  void TearDown() override {
    stop_camera();
    if (lock_fd_ >= 0) ::close(lock_fd_);
  }

  // Starts the fake camera and waits until discovery lists it (a readiness poll).
  void start_camera() {
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
    char* argv[] = {const_cast<char*>(kFakeGv), const_cast<char*>("-i"),
                    const_cast<char*>("127.0.0.1"), const_cast<char*>("-s"),
                    const_cast<char*>(kSerial), nullptr};
    const int rc = posix_spawn(&pid_, kFakeGv, &fa, nullptr, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    ASSERT_EQ(rc, 0) << "posix_spawn " << kFakeGv;
    bool up = false;
    for (int i = 0; i < 20 && !up; ++i) up = device_listed(kDeviceId);
    ASSERT_TRUE(up) << kDeviceId << " did not appear in the device list";
  }
  void stop_camera() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      int status = 0;
      ::waitpid(pid_, &status, 0);
      pid_ = -1;
    }
  }

  pid_t pid_ = -1;
  int lock_fd_ = -1;
};

AravisConfig gv_config() {
  AravisConfig c;
  c.camera = kSerial;  // found by serial number
  c.roi = {0, 0, 640, 480};
  c.frame_rate_hz = 25.0;
  c.packet_size_bytes = 1400;
  c.silence_timeout_ms = 1000;
  c.reconnect_interval_ms = 200;
  return c;
}

TEST_F(FakeGvCamera, StreamsCountsLossAndReconnectsAfterTheCameraComesBack) {
  start_camera();
  auto src = AravisSource::open(gv_config());
  ASSERT_TRUE(src.ok()) << src.error().message;
  AravisSource& s = **src;
  EXPECT_EQ(s.describe(), std::string("aravis:") + kDeviceId + " 640x480 Mono8");

  // ~20 frames: delivered + lost must account for every frame id from the first to the last.
  std::vector<CapturedFrame> frames;
  SourceStats at_first;
  for (int i = 0; i < 200; ++i) {
    auto r = s.next(milliseconds(500));
    ASSERT_TRUE(r.ok()) << r.error().message;
    if (!r->has_value()) continue;
    if (frames.empty()) at_first = s.stats();
    frames.push_back(std::move(**r));
    const SourceStats st = s.stats();
    if ((st.frames - at_first.frames + 1) + (st.lost - at_first.lost) >= 20) break;
  }
  ASSERT_FALSE(frames.empty());
  const SourceStats st = s.stats();
  const std::uint64_t delivered = st.frames - at_first.frames + 1;
  const std::uint64_t lost = st.lost - at_first.lost;
  std::cout << "[ figures  ] GigE fake 640x480 Mono8 25 Hz on 127.0.0.1: delivered " << delivered
            << ", lost " << lost << " (before the first frame: " << at_first.lost << ")\n";
  EXPECT_EQ(frames.back().sequence - frames.front().sequence + 1, delivered + lost);
  EXPECT_GE(delivered, 15u) << "more than a quarter of the frames lost on loopback";
  EXPECT_EQ(st.errors, 0u);
  for (const auto& f : frames) {
    ASSERT_EQ(f.image.size(), cv::Size(640, 480));
    double lo = 0, hi = 0;
    cv::minMaxLoc(f.image, &lo, &hi);
    EXPECT_LT(lo, hi) << "the fake camera's pattern is not flat";
  }

  // The camera goes away: next() keeps answering ok(nullopt) and reports it disconnected.
  stop_camera();
  bool away = false;
  for (int i = 0; i < 100 && !away; ++i) {
    auto r = s.next(milliseconds(200));
    ASSERT_TRUE(r.ok()) << r.error().message;
    away = !s.stats().connected;
  }
  ASSERT_TRUE(away) << "the source did not notice the camera went away";
  {
    auto r = s.next(milliseconds(200));
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_FALSE(r->has_value());
    EXPECT_FALSE(s.stats().connected);
    EXPECT_NE(s.describe().find("[disconnected"), std::string::npos) << s.describe();
  }

  // It comes back: frames again, one reconnect counted.
  start_camera();
  std::optional<CapturedFrame> again;
  for (int i = 0; i < 60 && !again; ++i) {
    auto r = s.next(milliseconds(500));
    ASSERT_TRUE(r.ok()) << r.error().message;
    if (r->has_value()) again = std::move(**r);
  }
  ASSERT_TRUE(again.has_value()) << "no frame after the camera came back: " << s.describe();
  EXPECT_EQ(again->image.size(), cv::Size(640, 480));
  EXPECT_TRUE(s.stats().connected);
  EXPECT_GE(s.stats().reconnects, 1u);
}

}  // namespace
}  // namespace aotrack::capture
