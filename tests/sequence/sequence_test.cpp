#include "sequence/sequence.h"

#include <gtest/gtest.h>

namespace aotrack::sequence {
namespace {

TEST(FramePattern, Substitution) {
  EXPECT_EQ(*frame_file_name("{index:06}.png", 42), "000042.png");
  EXPECT_EQ(*frame_file_name("f_{index}.tiff", 7), "f_7.tiff");
  EXPECT_EQ(*frame_file_name("{index:03}.pgm", 12345), "12345.pgm");
  EXPECT_FALSE(frame_file_name("{index:06}.png", -1));
  for (const char* bad : {"frame.png", "{index:6}.png", "{index:013}.png", "{index:00}.png",
                          "{index}{index}.png", "a/{index}.png", "{idx}.png", "{index:0x}.png"}) {
    EXPECT_FALSE(valid_frame_pattern(bad)) << bad;
    EXPECT_FALSE(frame_file_name(bad, 1)) << bad;
  }
}

TEST(Sequence, DefaultTimestampPathsAndIds) {
  core::FramesSpec img{core::FramesKind::kImages, "cameras/left", "", "{index:06}.png"};
  EXPECT_EQ(default_timestamps_path(img), "cameras/left/timestamps.csv");
  core::FramesSpec vid{core::FramesKind::kVideo, "cameras/right.mkv", "", ""};
  EXPECT_EQ(default_timestamps_path(vid), "cameras/right.timestamps.csv");
  vid.timestamps = "t.csv";
  EXPECT_EQ(default_timestamps_path(vid), "t.csv");
  EXPECT_TRUE(core::valid_camera_id("nose_left-1"));
  EXPECT_FALSE(core::valid_camera_id(""));
  EXPECT_FALSE(core::valid_camera_id("a b"));
  EXPECT_FALSE(core::valid_camera_id("../x"));
  EXPECT_EQ(resolve_path("/seq", "nav.csv"), "/seq/nav.csv");
  EXPECT_EQ(resolve_path("/seq", "/abs/nav.csv"), "/abs/nav.csv");
}

TEST(Sequence, MetaFeedOptionsFromSourceSpecs) {
  NavSourceSpec n;
  n.max_gap_s = 2.5;
  n.altitude_reference = core::AltitudeReference::kMsl;
  AttitudeSourceSpec a;
  a.max_gap_s = 0.02;
  const auto o = meta_feed_options(&n, &a);
  EXPECT_EQ(o.nav_max_gap_ns, 2'500'000'000);
  EXPECT_EQ(o.attitude_max_gap_ns, 20'000'000);
  EXPECT_EQ(o.altitude_reference, core::AltitudeReference::kMsl);
}

}  // namespace
}  // namespace aotrack::sequence
