// The whole sequence format end to end: SequenceWriter + save_sequence_yaml (what the simulator
// does), then load_sequence + FrameReader + check_sequence (what replay and `aotrack info` do).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/videoio.hpp>

#include "core/angles.h"
#include "sequence/frame_reader.h"
#include "sequence/sequence_check.h"
#include "sequence/sequence_csv.h"
#include "sequence/sequence_loader.h"
#include "sequence/sequence_writer.h"
#include "sequence/sequence_yaml.h"

namespace aotrack::sequence {
namespace {

namespace fs = std::filesystem;
constexpr std::int64_t kS = core::kNsPerSecond;
constexpr core::UtcNs kT0 = 1661437648LL * kS;

sequence::SequenceDescription two_camera_description() {
  sequence::SequenceDescription d;
  d.name = "roundtrip";
  d.start_utc = kT0;
  for (const char* id : {"left", "right"}) {
    core::CameraSpec c;
    c.id = id;
    c.intrinsics = core::Intrinsics::from_hfov(32, 24, core::deg2rad(60));
    c.mount = core::EulerZYX::from_deg(0, 0, std::string(id) == "left" ? -25 : 25);
    c.frames = core::FramesSpec{core::FramesKind::kImages, std::string("cameras/") + id, "",
                                "{index:06}.png"};
    d.cameras.push_back(c);
  }
  d.nav = sequence::NavSourceSpec{};
  d.attitude = sequence::AttitudeSourceSpec{};
  d.attitude->max_gap_s = 0.25;
  return d;
}

cv::Mat pattern_frame(int w, int h, int type, int seed) {
  cv::Mat m(h, w, type);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const int v = (x * 7 + y * 13 + seed * 31) % 251;
      if (type == CV_8UC1)
        m.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(v);
      else
        m.at<std::uint16_t>(y, x) = static_cast<std::uint16_t>(v * 257 + seed);
    }
  }
  return m;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / name;
  fs::remove_all(d);
  return d;
}

// Writes 5 frames per camera at 10 Hz (left 8-bit, right 16-bit), nav at 5 Hz, attitude at
// 20 Hz, and one row of each truth file.
fs::path write_sequence(const std::string& name) {
  const fs::path dir = fresh_dir(name);
  sequence::WriterColumns cols;
  cols.nav_velocity = true;
  cols.ghost_magnification = true;
  cols.visibility_occluded = true;
  auto w = sequence::SequenceWriter::create(dir, two_camera_description(), cols);
  EXPECT_TRUE(w) << w.error().message;
  auto& wr = **w;
  for (int i = 0; i < 5; ++i) {
    const core::UtcNs t = kT0 + i * kS / 10 + kS / 100;
    EXPECT_TRUE(wr.write_frame("left", i, t, pattern_frame(32, 24, CV_8UC1, i)));
    EXPECT_TRUE(wr.write_frame("right", i, t + 1000, pattern_frame(32, 24, CV_16UC1, i)));
    sequence::FlareTruthRow f;
    f.frame_index = i;
    f.camera = "left";
    f.utc_ns = t;
    f.alpha_true_rad = core::deg2rad(30 + i);
    f.ghost_count = 1;
    EXPECT_TRUE(wr.write_flare_truth(f));
    EXPECT_TRUE(wr.write_flare_ghost_truth({i, "left", 0, {10, 12}, 2.5, -0.4, std::nullopt}));
    EXPECT_TRUE(wr.write_visibility_truth(
        {i, "left", t, "A", {16.5, 11.25}, true, 900.0 - i, false, std::nullopt}));
  }
  for (int i = 0; i <= 4; ++i) {
    core::NavSample s;
    s.utc_ns = kT0 + i * kS / 5;
    s.position = core::Geodetic::from_deg(46.5 + 1e-4 * i, 7.5, 1500);
    s.vel_ned_mps = Eigen::Vector3d(50, 0, 0);
    EXPECT_TRUE(wr.write_nav(s));
  }
  for (int i = 0; i <= 16; ++i) {
    EXPECT_TRUE(wr.write_attitude(core::AttitudeSample::from_euler(
        kT0 + i * kS / 20, core::EulerZYX::from_deg(1, 2, 179.5 + i))));
  }
  EXPECT_TRUE(wr.write_ownship_truth({kT0, core::Geodetic::from_deg(46.5, 7.5, 1500),
                                      core::EulerZYX::from_deg(0, 0, 180), std::nullopt}));
  EXPECT_TRUE(wr.write_intruder_truth(
      {kT0, "A", core::Geodetic::from_deg(46.51, 7.5, 1500), 10.0, std::nullopt}));
  EXPECT_TRUE(wr.write_sky_mask("left", 0, cv::Mat(24, 32, CV_8UC1, cv::Scalar(255))));
  EXPECT_TRUE(wr.close());
  EXPECT_TRUE(sequence::save_sequence_yaml(wr.written_description(), dir / "sequence.yaml"));
  return dir;
}

TEST(SequenceRoundTrip, WriterThenLoaderAndFrameReader) {
  const fs::path dir = write_sequence("seq_rt");
  auto s = sequence::load_sequence(dir);
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_TRUE(s->warnings.empty());
  const auto& d = s->description;
  EXPECT_EQ(d.name, "roundtrip");
  EXPECT_EQ(d.start_utc, kT0);
  ASSERT_EQ(d.cameras.size(), 2u);
  EXPECT_NEAR(core::rad2deg(d.cameras[1].mount.yaw), 25.0, 1e-12);
  EXPECT_EQ(d.truth.ownship, "truth/ownship.csv");
  EXPECT_EQ(d.truth.flare_ghosts, "truth/flare_ghosts.csv");
  EXPECT_EQ(d.truth.sky_mask, "truth/sky_mask");
  EXPECT_EQ(s->nav.size(), 5u);
  EXPECT_EQ(s->attitude.size(), 17u);
  ASSERT_EQ(s->timestamps.at("left").size(), 5u);
  EXPECT_EQ(s->timestamps.at("right")[3].utc_ns, kT0 + 3 * kS / 10 + kS / 100 + 1000);

  for (const auto& cam : d.cameras) {
    auto r = FrameReader::open(dir, cam, s->timestamps.at(cam.id));
    ASSERT_TRUE(r) << r.error().message;
    for (std::size_t i = 5; i-- > 0;) {  // backwards: random access
      auto img = (*r)->read(i);
      ASSERT_TRUE(img) << img.error().message;
      const int type = cam.id == "left" ? CV_8UC1 : CV_16UC1;
      EXPECT_EQ(img->type(), type);
      EXPECT_EQ(cv::countNonZero(*img != pattern_frame(32, 24, type, static_cast<int>(i))), 0);
    }
    EXPECT_FALSE((*r)->read(5));
  }

  // Meta at the frames' times: nav linear, attitude SLERP across the 180 deg wrap.
  const core::MetaFeed feed = s->make_meta_feed();
  const core::FrameMeta m = feed.at(s->timestamps.at("left")[2].utc_ns);  // t0 + 0.21 s
  ASSERT_TRUE(m.valid()) << core::meta_flags_to_string(m.flags);
  EXPECT_NEAR(core::rad2deg(m.position.lat_rad), 46.5 + 1e-4 * 1.05, 1e-9);
  EXPECT_NEAR(core::wrap_360(core::rad2deg(m.attitude().yaw)), 179.5 + 4.2, 1e-6);

  auto vis = sequence::read_visibility_truth_csv(dir / "truth/visibility.csv");
  ASSERT_TRUE(vis);
  EXPECT_EQ(vis->rows.size(), 5u);
  EXPECT_EQ(vis->rows[4].range_m, 896.0);
}

TEST(SequenceRoundTrip, CheckFindsNoProblemsOnAGoodSequence) {
  const fs::path dir = write_sequence("seq_check_good");
  const SequenceCheck c = check_sequence(dir);
  EXPECT_EQ(c.error_count(), 0) << format_sequence_check(c);
  EXPECT_EQ(c.warning_count(), 0) << format_sequence_check(c);
  ASSERT_EQ(c.cameras.size(), 2u);
  EXPECT_EQ(c.cameras[0].frames.count, 5);
  EXPECT_NEAR(c.cameras[0].frames.median_rate_hz, 10.0, 1e-6);
  EXPECT_EQ(c.cameras[0].frames_meta_valid, 5);
  EXPECT_EQ(c.cameras[1].first_frame_type, "16-bit mono 32x24");
  ASSERT_TRUE(c.nav);
  EXPECT_NEAR(c.nav->median_rate_hz, 5.0, 1e-6);
  EXPECT_EQ(c.truth_rows.at("flare"), 5);
  EXPECT_EQ(c.truth_rows.at("sky_mask"), 1);
  const std::string report = format_sequence_check(c);
  EXPECT_NE(report.find("left: 32x24, HFOV 60.0 deg"), std::string::npos) << report;
}

TEST(SequenceRoundTrip, CheckReportsEveryProblemWithFileAndLine) {
  const fs::path dir = write_sequence("seq_check_bad");
  fs::remove(dir / "cameras/left/000003.png");   // missing frame file
  fs::remove(dir / "cameras/right/000001.png");  // another
  {
    std::ofstream a(dir / "attitude.csv", std::ios::app);  // time backwards: a warning
    a << (kT0 - kS) << ",0,0,0\n";
  }
  {
    std::ofstream v(dir / "truth/visibility.csv", std::ios::app);  // non-numeric: an error
    v << "5,left,1,A,abc,1,1,100,0\n";
  }
  const SequenceCheck c = check_sequence(dir);
  const std::string report = format_sequence_check(c);
  EXPECT_EQ(c.error_count(), 3) << report;
  EXPECT_NE(report.find("cameras/left/timestamps.csv:5: error: frame_index 3: frame file"),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("cameras/right/timestamps.csv:3: error: frame_index 1"), std::string::npos)
      << report;
  EXPECT_NE(report.find("attitude.csv:19: warning: column 'utc_ns': time goes backwards"),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("visibility.csv:7: column 'u_px'"), std::string::npos) << report;
  EXPECT_EQ(c.cameras[0].missing_files, 1);
}

TEST(SequenceRoundTrip, WrongFrameSizeAndBadYamlAreReported) {
  const fs::path dir = write_sequence("seq_check_size");
  ASSERT_TRUE(sequence::write_frame_image(dir / "cameras/left/000000.png",
                                          cv::Mat(10, 10, CV_8UC1, cv::Scalar(0))));
  const SequenceCheck c = check_sequence(dir);
  const std::string report = format_sequence_check(c);
  EXPECT_NE(report.find("frame is 10x10 (its header), camera 'left' is 32x24"), std::string::npos)
      << report;
  {
    std::ofstream y(dir / "sequence.yaml", std::ios::app);
    y << "nonsense_key: 1\n";
  }
  const SequenceCheck c2 = check_sequence(dir);
  EXPECT_EQ(c2.error_count(), 1);
  EXPECT_NE(format_sequence_check(c2).find("unknown key"), std::string::npos);
}

TEST(SequenceRoundTrip, WriterRejectsMisuse) {
  const fs::path dir = fresh_dir("seq_misuse");
  auto w = sequence::SequenceWriter::create(dir, two_camera_description());
  ASSERT_TRUE(w);
  const cv::Mat f = pattern_frame(32, 24, CV_8UC1, 0);
  EXPECT_TRUE((*w)->write_frame("left", 3, kT0, f));
  EXPECT_FALSE((*w)->write_frame("left", 2, kT0 + 1, f));  // index backwards
  EXPECT_FALSE((*w)->write_frame("left", 4, kT0, f));      // time not increasing
  EXPECT_FALSE((*w)->write_frame("middle", 0, kT0, f));    // unknown camera
  EXPECT_FALSE((*w)->close());                             // reports the first error
  EXPECT_FALSE(sequence::SequenceWriter::create(dir, two_camera_description()));  // not empty
  EXPECT_TRUE(sequence::SequenceWriter::create(dir, two_camera_description(), {}, true));
}

TEST(SequenceRoundTrip, VideoFramesReadInOrderAndBackwards) {
  const fs::path dir = fresh_dir("seq_video");
  fs::create_directories(dir);
  const fs::path video = dir / "cam.avi";
  {
    cv::VideoWriter vw(video.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10,
                       cv::Size(32, 24), false);
    if (!vw.isOpened()) GTEST_SKIP() << "OpenCV cannot write MJPG AVI here";
    for (int i = 0; i < 6; ++i) vw.write(cv::Mat(24, 32, CV_8UC1, cv::Scalar(20 + 40 * i)));
  }
  core::CameraSpec cam;
  cam.id = "v";
  cam.intrinsics = core::Intrinsics::from_hfov(32, 24, 1.0);
  cam.frames = core::FramesSpec{core::FramesKind::kVideo, "cam.avi", "", ""};
  std::vector<core::FrameTimestamp> table;
  for (int i : {0, 2, 3, 5}) table.push_back({i, kT0 + i * kS / 10, "", 0});
  auto r = FrameReader::open(dir, cam, table);
  ASSERT_TRUE(r) << r.error().message;
  for (std::size_t row : {0u, 1u, 2u, 3u, 1u}) {
    auto img = (*r)->read(row);
    ASSERT_TRUE(img) << img.error().message;
    EXPECT_EQ(img->type(), CV_8UC1);
    EXPECT_NEAR(cv::mean(*img)[0], 20 + 40 * table[row].frame_index, 3.0) << row;
  }
  table.push_back({9, kT0 + kS, "", 0});
  auto r2 = FrameReader::open(dir, cam, table);
  ASSERT_TRUE(r2);
  EXPECT_FALSE((*r2)->read(4));  // beyond the video's end
}

}  // namespace
}  // namespace aotrack::sequence
