// The daemon's annotated preview: drawn at the requested width with the tracks and the horizon
// where they are, and written for every N-th frame only.
#include "app/preview_writer.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

namespace aotrack::app {
namespace {

namespace fs = std::filesystem;

pipeline::CameraFrame frame_with_sky() {
  pipeline::CameraFrame cf;
  cf.present = true;
  cf.image = cv::Mat(1000, 2000, CV_8UC1, cv::Scalar(128));
  cf.sky = cv::Mat::zeros(1000, 2000, CV_8UC1);
  cf.sky.rowRange(0, 400).setTo(255);  // horizon at row 400
  return cf;
}

tracking::TrackReport track_at(double x, double y, bool valid) {
  tracking::TrackReport t;
  t.id = 7;
  t.status = tracking::TrackStatus::kConfirmed;
  t.valid = valid;
  t.pixel = Eigen::Vector2d(x, y);
  return t;
}

TEST(DrawPreview, ScalesAndMarksTracksAndHorizon) {
  const cv::Mat out = draw_preview(frame_with_sky(), {track_at(1000, 200, true)}, 1000);
  ASSERT_EQ(out.cols, 1000);
  ASSERT_EQ(out.rows, 500);
  ASSERT_EQ(out.type(), CV_8UC3);
  // The valid track's ring (radius 12 px, red) around (500, 100) in the half-size preview.
  const cv::Vec3b ring = out.at<cv::Vec3b>(100, 512);
  EXPECT_GT(ring[2], 200);
  EXPECT_LT(ring[1], 50);
  // The horizon contour (cyan) on row ~200 away from the track, and plain grey elsewhere.
  bool cyan = false;
  for (int r = 197; r <= 202; ++r) {
    const cv::Vec3b p = out.at<cv::Vec3b>(r, 800);
    cyan = cyan || (p[0] > 200 && p[1] > 200 && p[2] < 50);
  }
  EXPECT_TRUE(cyan);
  const cv::Vec3b grey = out.at<cv::Vec3b>(350, 800);
  EXPECT_EQ(grey, cv::Vec3b(128, 128, 128));
}

TEST(DrawPreview, TentativeTracksAreYellowAndDeletedOnesAreNotDrawn) {
  auto deleted = track_at(400, 600, true);
  deleted.status = tracking::TrackStatus::kDeleted;
  const cv::Mat out = draw_preview(frame_with_sky(), {track_at(1000, 200, false), deleted}, 1000);
  const cv::Vec3b ring = out.at<cv::Vec3b>(100, 509);  // radius 9 px, yellow
  EXPECT_GT(ring[1], 200);
  EXPECT_GT(ring[2], 200);
  EXPECT_LT(ring[0], 50);
  EXPECT_EQ(out.at<cv::Vec3b>(300, 212), cv::Vec3b(128, 128, 128));
}

TEST(PreviewWriter, WritesEveryNthFrameAsPng) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("aotrack_preview_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  {
    PreviewWriter w(dir, 3);
    ASSERT_TRUE(w.start().ok());
    pipeline::FrameSet set;
    set.cameras.push_back(frame_with_sky());
    tracking::TrackerOutput out;
    for (int i = 0; i < 10; ++i) {
      set.frame_index = i;
      w.offer(set, out);
      // Give the writer time so that no frame is skipped as busy (the count is checked below).
      for (int k = 0; k < 200 && w.written() + w.errors() + w.skipped_busy() < static_cast<std::uint64_t>(i / 3 + 1); ++k) {
        ::usleep(10'000);
      }
    }
    w.stop();
    EXPECT_EQ(w.written() + w.skipped_busy(), 4u);  // frames 0, 3, 6, 9
    EXPECT_EQ(w.errors(), 0u);
  }
  EXPECT_TRUE(fs::exists(dir / "preview_00000000.png"));
  EXPECT_FALSE(fs::exists(dir / "preview_00000001.png"));
  const cv::Mat img = cv::imread((dir / "preview_00000000.png").string());
  EXPECT_EQ(img.cols, 1024);
  fs::remove_all(dir);
}

TEST(PreviewWriter, UncreatableDirectoryIsAnErrorNamingIt) {
  PreviewWriter w("/proc/aotrack-no-such/preview", 1);
  const auto s = w.start();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("/proc/aotrack-no-such/preview"), std::string::npos);
}

}  // namespace
}  // namespace aotrack::app
