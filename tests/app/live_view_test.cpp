// The live page's data: each camera's preview encoded as JPEG at most at the configured rate of
// frame time (never queued behind a busy encoder), and the latest frame's live tracks as the
// tracks.jsonl records.
#include "app/live_view.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <opencv2/imgcodecs.hpp>

namespace aotrack::app {
namespace {

pipeline::CameraFrame camera_frame() {
  pipeline::CameraFrame cf;
  cf.present = true;
  cf.image = cv::Mat(480, 640, CV_8UC1, cv::Scalar(90));
  return cf;
}

tracking::TrackReport track(std::int64_t id, tracking::TrackStatus status) {
  tracking::TrackReport t;
  t.id = id;
  t.status = status;
  t.valid = status == tracking::TrackStatus::kConfirmed;
  t.camera_id = "left";
  t.pixel = Eigen::Vector2d(320, 200);
  return t;
}

TEST(LiveView, EncodesEachCameraAtMostAtTheRateOfFrameTime) {
  LiveView v({2.0, 400, 80}, {"left", "right"});
  v.start();
  pipeline::FrameSet set;
  set.cameras = {camera_frame(), camera_frame()};
  set.cameras[1].present = false;  // the right camera has no frame: no preview for it
  tracking::TrackerOutput out;
  int due = 0;
  for (int i = 0; i < 20; ++i) {  // 10 Hz of frame time: previews due at frames 0, 5, 10, 15
    set.frame_index = i;
    set.utc_ns = 1'000'000'000'000 + i * 100'000'000LL;
    v.offer(set, out);
    if (i % 5 != 0) continue;
    ++due;
    // Wait for this due frame's preview (or its skip) before the next offer.
    for (int k = 0; k < 500 && v.encoded() + v.skipped_busy() < static_cast<std::uint64_t>(due);
         ++k) {
      ::usleep(2'000);
    }
  }
  v.stop();
  EXPECT_EQ(v.encoded() + v.skipped_busy(), 4u);
  EXPECT_EQ(v.errors(), 0u);
  const PreviewImage left = v.preview("left");
  ASSERT_TRUE(left.jpeg);
  EXPECT_EQ(left.frame_index % 5, 0);
  const std::vector<unsigned char> bytes(left.jpeg->begin(), left.jpeg->end());
  const cv::Mat img = cv::imdecode(bytes, cv::IMREAD_COLOR);
  EXPECT_EQ(img.cols, 400);
  EXPECT_EQ(img.rows, 300);
  EXPECT_FALSE(v.preview("right").jpeg);
  EXPECT_FALSE(v.preview("nosuch").jpeg);
}

TEST(LiveView, ListsTheLatestFramesLiveTracksAsTrackRecords) {
  LiveView v({0.0, 800, 75}, {"left"});  // no previews: the tracks are still kept
  v.start();
  pipeline::FrameSet set;
  set.cameras = {camera_frame()};
  set.frame_index = 12;
  set.utc_ns = 1'661'420'000'000'000'000;
  tracking::TrackerOutput out;
  out.tracks = {track(3, tracking::TrackStatus::kConfirmed),
                track(4, tracking::TrackStatus::kTentative),
                track(2, tracking::TrackStatus::kDeleted)};
  v.offer(set, out);
  const nlohmann::json j = v.status_json();
  EXPECT_EQ(j["frame_index"], 12);
  EXPECT_EQ(j["utc"], core::format_utc(set.utc_ns));
  ASSERT_EQ(j["tracks"].size(), 2u);  // the deleted one is not live
  EXPECT_EQ(j["tracks"][0]["id"], 3);
  EXPECT_EQ(j["tracks"][0]["status"], "confirmed");
  EXPECT_EQ(j["tracks"][0]["valid"], true);
  EXPECT_EQ(j["tracks"][1]["status"], "tentative");
  ASSERT_EQ(j["cameras"].size(), 1u);
  EXPECT_EQ(j["cameras"][0]["id"], "left");
  EXPECT_EQ(j["cameras"][0]["preview_frame"], -1);
  EXPECT_EQ(j["preview"]["encoded"], 0);
  EXPECT_FALSE(v.preview("left").jpeg);
}

}  // namespace
}  // namespace aotrack::app
