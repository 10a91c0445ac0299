// One camera's annotated preview: drawn at the requested width with the tracks (of that camera
// only), the horizon and a caption where they belong.
#include "app/preview_drawing.h"

#include <gtest/gtest.h>

#include "tests/app/preview_frames.h"

namespace aotrack::app {
namespace {

using test::frame_with_sky;

tracking::TrackReport track_at(double x, double y, bool valid) {
  tracking::TrackReport t;
  t.id = 7;
  t.status = tracking::TrackStatus::kConfirmed;
  t.valid = valid;
  t.pixel = Eigen::Vector2d(x, y);
  return t;
}

TEST(DrawPreview, ScalesAndMarksTracksAndHorizon) {
  const cv::Mat out = draw_preview(frame_with_sky(), {track_at(1000, 200, true)}, 1000, {});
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
  const cv::Mat out =
      draw_preview(frame_with_sky(), {track_at(1000, 200, false), deleted}, 1000, {});
  const cv::Vec3b ring = out.at<cv::Vec3b>(100, 509);  // radius 9 px, yellow
  EXPECT_GT(ring[1], 200);
  EXPECT_GT(ring[2], 200);
  EXPECT_LT(ring[0], 50);
  EXPECT_EQ(out.at<cv::Vec3b>(300, 212), cv::Vec3b(128, 128, 128));
}

TEST(DrawPreview, OnlyTheCaptionedCamerasTracksAndTheCaptionAreDrawn) {
  auto other = track_at(1000, 200, true);
  other.camera_id = "right";
  const cv::Mat out = draw_preview(frame_with_sky(), {other}, 1000, {"left", 42, 0});
  EXPECT_EQ(out.at<cv::Vec3b>(100, 512), cv::Vec3b(128, 128, 128));  // no ring
  // The caption, white on a dark outline, along the bottom-left edge.
  int white = 0;
  for (int r = out.rows - 20; r < out.rows; ++r) {
    for (int c = 0; c < 300; ++c) {
      const cv::Vec3b p = out.at<cv::Vec3b>(r, c);
      white += p[0] > 200 && p[1] > 200 && p[2] > 200;
    }
  }
  EXPECT_GT(white, 50);
}

}  // namespace
}  // namespace aotrack::app
