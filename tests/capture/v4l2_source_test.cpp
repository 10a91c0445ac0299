// V4l2Source against the in-process fake device (tests/capture/fake_v4l2.h), plus one real
// SystemV4l2Io open of a device that does not exist.

#include "capture/v4l2_source.h"

#include <gtest/gtest.h>
#include <linux/videodev2.h>

#include <memory>
#include <opencv2/core.hpp>

#include "capture/v4l2_convert.h"
#include "tests/capture/fake_v4l2.h"

namespace aotrack::capture {
namespace {

using fakes::FakeFrame;
using fakes::FakeV4l2;
using fakes::FakeV4l2Options;
using std::chrono::milliseconds;

constexpr int kW = 64;
constexpr int kH = 48;

// A gradient with a bright 3x3 dot that moves with the frame number.
cv::Mat scene(int frame) {
  cv::Mat m(kH, kW, CV_8UC1);
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) m.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(2 * x + y);
  }
  const int cx = 8 + 5 * frame;
  const int cy = 10 + 2 * frame;
  m(cv::Rect(cx - 1, cy - 1, 3, 3)).setTo(255);
  return m;
}

// Injected clocks: nothing moves unless the test (or the source's sleep) moves it.
struct TestClock {
  std::int64_t realtime_ns = 1'765'500'000'123'456'789;  // 2025-12-12
  std::int64_t monotonic_ns = 7'000'000'000;
  int sleeps = 0;
};

V4l2Clocks clocks_of(const std::shared_ptr<TestClock>& c) {
  V4l2Clocks k;
  k.realtime_ns = [c] { return c->realtime_ns; };
  k.monotonic_ns = [c] { return c->monotonic_ns; };
  k.sleep = [c](std::chrono::nanoseconds d) {
    ++c->sleeps;
    c->monotonic_ns += d.count();
    c->realtime_ns += d.count();
  };
  return k;
}

V4l2Config config(V4l2PixelFormat f = V4l2PixelFormat::kAuto) {
  V4l2Config c;
  c.device = "/dev/video0";
  c.width = kW;
  c.height = kH;
  c.pixel_format = f;
  return c;
}

struct Rig {
  std::shared_ptr<FakeV4l2> fake;
  std::shared_ptr<TestClock> clock = std::make_shared<TestClock>();
  std::unique_ptr<V4l2Source> source;
};

Rig make_rig(FakeV4l2Options o, V4l2Config c = config()) {
  Rig r;
  r.fake = std::make_shared<FakeV4l2>(std::move(o));
  auto s = V4l2Source::open(c, r.fake, clocks_of(r.clock));
  EXPECT_TRUE(s.ok()) << (s.ok() ? "" : s.error().message);
  if (s.ok()) r.source = std::move(*s);
  return r;
}

FakeV4l2Options offering(std::vector<std::uint32_t> formats) {
  FakeV4l2Options o;
  o.formats = std::move(formats);
  o.width = kW;
  o.height = kH;
  return o;
}

FakeFrame frame_of(cv::Mat image, std::int64_t ts_ns = 6'000'000'000) {
  FakeFrame f;
  f.image = std::move(image);
  f.timestamp_ns = ts_ns;
  return f;
}

// One next() that must deliver a frame.
CapturedFrame get(V4l2Source& s) {
  auto r = s.next(milliseconds(100));
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  if (!r.ok() || !r->has_value()) {
    ADD_FAILURE() << "no frame delivered";
    return {};
  }
  return std::move(**r);
}

// One next() that must deliver nothing (and no permanent error).
void expect_none(V4l2Source& s) {
  auto r = s.next(milliseconds(100));
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_FALSE(r->has_value());
}

double max_abs_diff(const cv::Mat& a, const cv::Mat& b) {
  double mx = 0;
  cv::minMaxLoc(cv::abs(a - b) + cv::abs(b - a), nullptr, &mx);
  return mx;
}

TEST(V4l2Source, GreyIsDeliveredExactly) {
  Rig r = make_rig(offering({V4L2_PIX_FMT_GREY}), config(V4l2PixelFormat::kGrey));
  ASSERT_TRUE(r.source);
  EXPECT_EQ(r.source->describe(), "v4l2:/dev/video0 64x48 GREY");
  for (int i = 0; i < 6; ++i) r.fake->push(frame_of(scene(i)));
  for (int i = 0; i < 6; ++i) {  // more frames than the 4 buffers: re-queueing works
    const CapturedFrame f = get(*r.source);
    ASSERT_EQ(f.image.type(), CV_8UC1);
    EXPECT_EQ(max_abs_diff(f.image, scene(i)), 0.0) << "frame " << i;
    EXPECT_EQ(f.sequence, static_cast<std::uint64_t>(i));
  }
  const SourceStats s = r.source->stats();
  EXPECT_EQ(s.frames, 6u);
  EXPECT_EQ(s.lost, 0u);
  EXPECT_EQ(s.errors, 0u);
  EXPECT_TRUE(s.connected);
  EXPECT_EQ(r.source->format().buffers, 4);
}

TEST(V4l2Source, GreyAndYuyvRespectBytesPerLinePadding) {
  for (const std::uint32_t fcc : {V4L2_PIX_FMT_GREY, V4L2_PIX_FMT_YUYV}) {
    FakeV4l2Options o = offering({fcc});
    o.bytes_per_line_padding = 13;  // odd on purpose
    Rig r = make_rig(o);
    ASSERT_TRUE(r.source);
    EXPECT_EQ(r.source->format().bytes_per_line, (fcc == V4L2_PIX_FMT_GREY ? kW : 2 * kW) + 13u);
    r.fake->push(frame_of(scene(3)));
    const CapturedFrame f = get(*r.source);
    EXPECT_EQ(max_abs_diff(f.image, scene(3)), 0.0) << fourcc_to_string(fcc);
  }
}

TEST(V4l2Source, YuyvTakesTheLumaBytes) {
  Rig r = make_rig(offering({V4L2_PIX_FMT_YUYV}), config(V4l2PixelFormat::kYuyv));
  ASSERT_TRUE(r.source);
  EXPECT_EQ(r.source->describe(), "v4l2:/dev/video0 64x48 YUYV");
  r.fake->push(frame_of(scene(1)));
  EXPECT_EQ(max_abs_diff(get(*r.source).image, scene(1)), 0.0);
}

TEST(V4l2Source, Y16KeepsTheHighByte) {
  Rig r = make_rig(offering({V4L2_PIX_FMT_Y16}), config(V4l2PixelFormat::kY16));
  ASSERT_TRUE(r.source);
  EXPECT_EQ(r.source->describe(), "v4l2:/dev/video0 64x48 Y16");
  const cv::Mat eight = scene(2);
  cv::Mat sixteen(kH, kW, CV_16UC1);
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {  // high byte = the scene, low byte = changing junk
      sixteen.at<std::uint16_t>(y, x) =
          static_cast<std::uint16_t>((eight.at<std::uint8_t>(y, x) << 8) | ((x * 37 + y) & 0xFF));
    }
  }
  r.fake->push(frame_of(sixteen));
  const CapturedFrame f = get(*r.source);
  EXPECT_EQ(max_abs_diff(f.image, eight), 0.0);
  EXPECT_EQ(f.image.at<std::uint8_t>(0, 0), sixteen.at<std::uint16_t>(0, 0) >> 8);
}

TEST(V4l2Source, MjpgDecodesWithinJpegTolerance) {
  Rig r = make_rig(offering({V4L2_PIX_FMT_MJPEG}), config(V4l2PixelFormat::kMjpg));
  ASSERT_TRUE(r.source);
  EXPECT_EQ(r.source->describe(), "v4l2:/dev/video0 64x48 MJPG");
  r.fake->push(frame_of(scene(4)));
  const CapturedFrame f = get(*r.source);
  ASSERT_EQ(f.image.type(), CV_8UC1);
  ASSERT_EQ(f.image.size(), cv::Size(kW, kH));
  cv::Mat diff;
  cv::absdiff(f.image, scene(4), diff);
  EXPECT_LT(cv::mean(diff)[0], 2.0);
  double mx = 0;
  cv::Point at;
  cv::minMaxLoc(diff, nullptr, &mx);
  EXPECT_LE(mx, 40.0);
  cv::minMaxLoc(f.image, nullptr, nullptr, nullptr, &at);
  EXPECT_LE(std::abs(at.x - (8 + 5 * 4)), 1);  // the dot is where it was
  EXPECT_LE(std::abs(at.y - (10 + 2 * 4)), 1);
}

TEST(V4l2Source, CorruptJpegIsCountedAndNotDelivered) {
  Rig r = make_rig(offering({V4L2_PIX_FMT_MJPEG}));
  ASSERT_TRUE(r.source);
  FakeFrame garbage = frame_of(scene(0));
  garbage.jpeg = FakeFrame::Jpeg::kGarbage;
  FakeFrame truncated = frame_of(scene(1));
  truncated.jpeg = FakeFrame::Jpeg::kTruncated;
  r.fake->push(garbage);
  r.fake->push(truncated);
  r.fake->push(frame_of(scene(2)));
  expect_none(*r.source);
  expect_none(*r.source);
  const CapturedFrame f = get(*r.source);
  EXPECT_LT(cv::mean(cv::abs(f.image - scene(2)))[0], 2.0);
  EXPECT_EQ(f.sequence, 2u);
  const SourceStats s = r.source->stats();
  EXPECT_EQ(s.errors, 2u);
  EXPECT_EQ(s.frames, 1u);
  EXPECT_EQ(s.lost, 0u);
}

TEST(V4l2Source, AutoAndFallbackReportTheFormatTheDriverChose) {
  {  // auto: GREY is asked first; this driver answers with YUYV
    Rig r = make_rig(offering({V4L2_PIX_FMT_YUYV}));
    ASSERT_TRUE(r.source);
    EXPECT_EQ(r.source->describe(), "v4l2:/dev/video0 64x48 YUYV");
    EXPECT_EQ(r.fake->pixel_format(), static_cast<std::uint32_t>(V4L2_PIX_FMT_YUYV));
  }
  {  // GREY asked; the driver falls back to its first format, MJPG
    Rig r = make_rig(offering({V4L2_PIX_FMT_MJPEG, V4L2_PIX_FMT_RGB24}),
                     config(V4l2PixelFormat::kGrey));
    ASSERT_TRUE(r.source);
    EXPECT_EQ(r.source->format().fourcc, static_cast<std::uint32_t>(V4L2_PIX_FMT_MJPEG));
    r.fake->push(frame_of(scene(0)));
    EXPECT_LT(cv::mean(cv::abs(get(*r.source).image - scene(0)))[0], 2.0);
  }
  {  // auto with a Y16 + GREY driver prefers GREY
    Rig r = make_rig(offering({V4L2_PIX_FMT_Y16, V4L2_PIX_FMT_GREY}));
    ASSERT_TRUE(r.source);
    EXPECT_EQ(r.source->describe(), "v4l2:/dev/video0 64x48 GREY");
  }
}

TEST(V4l2Source, NoSupportedFormatIsAnErrorNamingTheDevice) {
  auto fake = std::make_shared<FakeV4l2>(offering({V4L2_PIX_FMT_RGB24}));
  auto s = V4l2Source::open(config(), fake, clocks_of(std::make_shared<TestClock>()));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("v4l2:/dev/video0"), std::string::npos) << s.error().message;
  EXPECT_NE(s.error().message.find("none of the supported pixel formats"), std::string::npos);
  EXPECT_NE(s.error().message.find("RGB3"), std::string::npos) << s.error().message;
  EXPECT_EQ(fake->open_fds(), 0);  // nothing left open
}

TEST(V4l2Source, DriverChangingTheSizeIsAnError) {
  auto fake = std::make_shared<FakeV4l2>(offering({V4L2_PIX_FMT_GREY}));
  V4l2Config c = config();
  c.width = 640;
  c.height = 480;
  auto s = V4l2Source::open(c, fake, clocks_of(std::make_shared<TestClock>()));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("64x48 GREY instead of the configured 640x480"),
            std::string::npos)
      << s.error().message;
}

TEST(V4l2Source, FrameRateIsSetWithSParm) {
  V4l2Config c = config();
  c.fps = 12.5;
  Rig r = make_rig(offering({V4L2_PIX_FMT_GREY}), c);
  ASSERT_TRUE(r.source);
  EXPECT_DOUBLE_EQ(r.fake->fps(), 12.5);
  EXPECT_DOUBLE_EQ(r.source->format().fps, 12.5);
  FakeV4l2Options o = offering({V4L2_PIX_FMT_GREY});
  o.supports_timeperframe = false;  // a driver without frame-rate control still streams
  Rig r2 = make_rig(o, c);
  ASSERT_TRUE(r2.source);
  EXPECT_EQ(r2.source->format().fps, 0.0);
}

TEST(V4l2Source, MonotonicTimestampsMapToUtcExactly) {
  Rig r = make_rig(offering({V4L2_PIX_FMT_GREY}));
  ASSERT_TRUE(r.source);
  const std::int64_t ts = 6'987'654'000;  // microsecond resolution, as struct timeval carries
  r.fake->push(frame_of(scene(0), ts));
  const CapturedFrame f = get(*r.source);
  EXPECT_EQ(f.utc_ns, ts + (r.clock->realtime_ns - r.clock->monotonic_ns));
  EXPECT_EQ(f.utc_ns, 1'765'500'000'123'456'789 - 12'346'000);
  // A real-time clock step (NTP) moves the mapping at the next frame.
  r.clock->realtime_ns += 5'000'000'000;
  r.clock->monotonic_ns += 100'000'000;
  r.fake->push(frame_of(scene(1), ts + 100'000'000));
  EXPECT_EQ(get(*r.source).utc_ns, 1'765'500'000'123'456'789 - 12'346'000 + 5'000'000'000);
}

TEST(V4l2Source, NonMonotonicTimestampsUseTheDequeueTime) {
  FakeV4l2Options o = offering({V4L2_PIX_FMT_GREY});
  o.timestamp_monotonic = false;
  Rig r = make_rig(o);
  ASSERT_TRUE(r.source);
  r.fake->push(frame_of(scene(0), 123'000));
  EXPECT_EQ(get(*r.source).utc_ns, r.clock->realtime_ns);
}

TEST(V4l2Source, SequenceGapsAreCountedAsLost) {
  Rig r = make_rig(offering({V4L2_PIX_FMT_GREY}));
  ASSERT_TRUE(r.source);
  const std::uint32_t skips[] = {0, 2, 0, 5, 0};
  for (int i = 0; i < 5; ++i) {
    FakeFrame f = frame_of(scene(i));
    f.skip_sequence = skips[i];
    r.fake->push(f);
  }
  std::vector<std::uint64_t> seq;
  for (int i = 0; i < 5; ++i) seq.push_back(get(*r.source).sequence);
  EXPECT_EQ(seq, (std::vector<std::uint64_t>{0, 3, 4, 10, 11}));
  EXPECT_EQ(r.source->stats().lost, 7u);
  EXPECT_EQ(r.source->stats().frames, 5u);
}

TEST(V4l2Source, ErrorBuffersAreCountedAsLostAndNotDelivered) {
  Rig r = make_rig(offering({V4L2_PIX_FMT_GREY}));
  ASSERT_TRUE(r.source);
  r.fake->push(frame_of(scene(0)));
  FakeFrame bad = frame_of(scene(1));
  bad.error_flag = true;
  r.fake->push(bad);
  r.fake->push(frame_of(scene(2)));
  EXPECT_EQ(get(*r.source).sequence, 0u);
  expect_none(*r.source);
  const CapturedFrame f = get(*r.source);
  EXPECT_EQ(f.sequence, 2u);
  EXPECT_EQ(max_abs_diff(f.image, scene(2)), 0.0);
  const SourceStats s = r.source->stats();
  EXPECT_EQ(s.lost, 1u);  // the error buffer only: its sequence number is not a gap
  EXPECT_EQ(s.frames, 2u);
  EXPECT_EQ(s.errors, 0u);
}

TEST(V4l2Source, BadDriverAnswersAreCountedNotCrashed) {
  Rig r = make_rig(offering({V4L2_PIX_FMT_GREY}));
  ASSERT_TRUE(r.source);
  FakeFrame bad_index = frame_of(scene(0));
  bad_index.bad_index = true;
  FakeFrame oversize = frame_of(scene(1));
  oversize.oversize_bytesused = true;
  r.fake->push(bad_index);
  r.fake->push(oversize);
  for (int i = 2; i < 8; ++i) r.fake->push(frame_of(scene(i)));
  expect_none(*r.source);
  expect_none(*r.source);
  for (int i = 2; i < 8; ++i) {  // 3 buffers left in circulation keep streaming
    const CapturedFrame f = get(*r.source);
    EXPECT_EQ(max_abs_diff(f.image, scene(i)), 0.0);
    EXPECT_EQ(f.sequence, static_cast<std::uint64_t>(i));
  }
  const SourceStats s = r.source->stats();
  EXPECT_EQ(s.errors, 2u);
  EXPECT_EQ(s.lost, 0u);
  EXPECT_EQ(s.frames, 6u);
}

TEST(V4l2Source, UnplugAndReplugReconnects) {
  V4l2Config c = config();
  c.reconnect_interval_ms = 1000;
  Rig r = make_rig(offering({V4L2_PIX_FMT_GREY}), c);
  ASSERT_TRUE(r.source);
  r.fake->push(frame_of(scene(0)));
  r.fake->push(frame_of(scene(1)));
  EXPECT_EQ(get(*r.source).sequence, 0u);
  EXPECT_EQ(get(*r.source).sequence, 1u);

  r.fake->unplug();
  expect_none(*r.source);  // POLLERR: torn down
  EXPECT_FALSE(r.source->stats().connected);
  EXPECT_EQ(r.fake->open_fds(), 0);
  EXPECT_EQ(r.fake->live_mappings(), 0);
  EXPECT_EQ(r.source->describe(), "v4l2:/dev/video0 64x48 GREY");

  // Unplugged for 3 s of (injected) time, polled every 100 ms: at most one open per second.
  const int opens_before = r.fake->open_calls();
  for (int i = 0; i < 30; ++i) expect_none(*r.source);
  EXPECT_EQ(r.fake->open_calls() - opens_before, 3);
  EXPECT_FALSE(r.source->stats().connected);
  EXPECT_NE(r.source->last_reconnect_error().find("No such file"), std::string::npos)
      << r.source->last_reconnect_error();

  r.fake->replug();
  FakeFrame after = frame_of(scene(5));
  after.skip_sequence = 4;  // the new stream's first sequence is 4: a new baseline, not a loss
  r.fake->push(after);
  std::optional<CapturedFrame> got;
  for (int i = 0; i < 12 && !got; ++i) {
    auto n = r.source->next(milliseconds(100));
    ASSERT_TRUE(n.ok());
    got = std::move(*n);
  }
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(max_abs_diff(got->image, scene(5)), 0.0);
  EXPECT_EQ(got->sequence, 2u);  // continues from before the unplug
  const SourceStats s = r.source->stats();
  EXPECT_TRUE(s.connected);
  EXPECT_EQ(s.reconnects, 1u);
  EXPECT_EQ(s.frames, 3u);
  EXPECT_EQ(s.lost, 0u);
  EXPECT_EQ(r.source->last_reconnect_error(), "");
  EXPECT_EQ(r.fake->streamon_calls(), 2);
  EXPECT_EQ(r.fake->open_fds(), 1);
  EXPECT_EQ(r.fake->live_mappings(), 4);
}

TEST(V4l2Source, UnplugSeenByDqbufAlsoReconnects) {
  FakeV4l2Options o = offering({V4L2_PIX_FMT_YUYV});
  o.poll_reports_unplug = false;  // poll says readable, DQBUF fails with ENODEV
  V4l2Config c = config();
  c.reconnect_interval_ms = 0;
  Rig r = make_rig(o, c);
  ASSERT_TRUE(r.source);
  r.fake->unplug();
  expect_none(*r.source);
  EXPECT_FALSE(r.source->stats().connected);
  EXPECT_EQ(r.fake->live_mappings(), 0);
  r.fake->replug();
  r.fake->push(frame_of(scene(0)));
  const CapturedFrame f = get(*r.source);  // interval 0: reopened in this call
  EXPECT_EQ(max_abs_diff(f.image, scene(0)), 0.0);
  EXPECT_EQ(r.source->stats().reconnects, 1u);
}

TEST(V4l2Source, EioFromDqbufRestartsTheStream) {
  V4l2Config c = config();
  c.reconnect_interval_ms = 0;
  Rig r = make_rig(offering({V4L2_PIX_FMT_GREY}), c);
  ASSERT_TRUE(r.source);
  r.fake->push(frame_of(scene(0)));
  r.fake->fail_next_dqbuf(EIO);
  expect_none(*r.source);
  EXPECT_FALSE(r.source->stats().connected);
  r.fake->push(frame_of(scene(1)));
  const CapturedFrame f = get(*r.source);
  EXPECT_EQ(max_abs_diff(f.image, scene(1)), 0.0);
  EXPECT_EQ(r.source->stats().reconnects, 1u);
  EXPECT_EQ(r.source->stats().errors, 0u);
}

TEST(V4l2Source, NoFrameReadyIsOkNulloptAndStaysConnected) {
  Rig r = make_rig(offering({V4L2_PIX_FMT_GREY}));
  ASSERT_TRUE(r.source);
  expect_none(*r.source);
  EXPECT_TRUE(r.source->stats().connected);
  EXPECT_EQ(r.source->stats().reconnects, 0u);
}

TEST(V4l2Source, DestructionReleasesTheDevice) {
  Rig r = make_rig(offering({V4L2_PIX_FMT_GREY}));
  ASSERT_TRUE(r.source);
  EXPECT_EQ(r.fake->open_fds(), 1);
  EXPECT_EQ(r.fake->live_mappings(), 4);
  EXPECT_TRUE(r.fake->streaming());
  r.source.reset();
  EXPECT_EQ(r.fake->open_fds(), 0);
  EXPECT_EQ(r.fake->live_mappings(), 0);
  EXPECT_FALSE(r.fake->streaming());
}

TEST(V4l2Source, CaptureWithoutStreamingIsAnErrorNamingTheDevice) {
  FakeV4l2Options o = offering({V4L2_PIX_FMT_GREY});
  o.capabilities = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_READWRITE;
  auto fake = std::make_shared<FakeV4l2>(o);
  auto s = V4l2Source::open(config(), fake, clocks_of(std::make_shared<TestClock>()));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("v4l2:/dev/video0"), std::string::npos) << s.error().message;
  EXPECT_NE(s.error().message.find("V4L2_CAP_STREAMING"), std::string::npos) << s.error().message;
  EXPECT_EQ(fake->open_fds(), 0);
}

TEST(V4l2Config, BadFieldsAreNamed) {
  V4l2Config c = config();
  EXPECT_EQ(c.validate(), "");
  c.width = 0;
  EXPECT_NE(c.validate().find("width 0 outside 1..16384"), std::string::npos) << c.validate();
  c = config();
  c.buffer_count = 1;
  c.fps = -3;
  c.device = "";
  const std::string e = c.validate();
  EXPECT_NE(e.find("buffer_count 1 outside 2..32"), std::string::npos) << e;
  EXPECT_NE(e.find("fps -3 outside 0..1000"), std::string::npos) << e;
  EXPECT_NE(e.find("device is empty"), std::string::npos) << e;
  c = config();
  c.pixel_format = static_cast<V4l2PixelFormat>(42);
  EXPECT_NE(c.validate().find("pixel_format"), std::string::npos);

  auto p = parse_v4l2_pixel_format("RGB3");
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.error().message, "pixel_format 'RGB3' is not one of auto, GREY, Y16, YUYV, MJPG");
  for (const char* name : {"auto", "GREY", "Y16", "YUYV", "MJPG"}) {
    auto q = parse_v4l2_pixel_format(name);
    ASSERT_TRUE(q.ok()) << name;
    EXPECT_EQ(to_string(*q), name);
  }

  auto fake = std::make_shared<FakeV4l2>(offering({V4L2_PIX_FMT_GREY}));
  c = config();
  c.height = 0;
  auto s = V4l2Source::open(c, fake, clocks_of(std::make_shared<TestClock>()));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("height 0 outside"), std::string::npos) << s.error().message;
  EXPECT_EQ(fake->open_calls(), 0);  // validated before touching the device
}

TEST(V4l2Source, RealOpenOfAMissingDeviceIsAClearError) {
  V4l2Config c = config();
  c.device = "/dev/video99";
  auto s = V4l2Source::open(c);  // SystemV4l2Io and the system clocks
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("v4l2:/dev/video99: cannot open: No such file or directory"),
            std::string::npos)
      << s.error().message;
}

TEST(V4l2Convert, ShortFramesAndUnknownFormatsAreErrors) {
  std::vector<std::uint8_t> data(kW * kH, 7);
  const V4l2FrameLayout grey{V4L2_PIX_FMT_GREY, kW, kH, kW};
  EXPECT_TRUE(v4l2_to_mono8(grey, data.data(), data.size()).ok());
  auto r = v4l2_to_mono8(grey, data.data(), data.size() - 1);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("too short"), std::string::npos);
  const V4l2FrameLayout yuyv{V4L2_PIX_FMT_YUYV, kW, kH, 2 * kW};
  EXPECT_FALSE(v4l2_to_mono8(yuyv, data.data(), data.size()).ok());
  const V4l2FrameLayout rgb{V4L2_PIX_FMT_RGB24, kW, kH, 3 * kW};
  auto u = v4l2_to_mono8(rgb, data.data(), data.size());
  ASSERT_FALSE(u.ok());
  EXPECT_EQ(u.error().message, "unsupported pixel format RGB3");
  const V4l2FrameLayout jpg{V4L2_PIX_FMT_MJPEG, kW, kH, 0};
  EXPECT_FALSE(v4l2_to_mono8(jpg, data.data(), data.size()).ok());
}

}  // namespace
}  // namespace aotrack::capture
