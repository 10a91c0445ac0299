// The daemon's annotated previews on disk: written for every N-th frame only, 1024 px wide.
#include "app/preview_writer.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "tests/app/preview_frames.h"

namespace aotrack::app {
namespace {

namespace fs = std::filesystem;

using test::frame_with_sky;

TEST(PreviewWriter, WritesEveryNthFrameAsPng) {
  const fs::path dir =
      fs::path(::testing::TempDir()) / ("aotrack_preview_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  {
    PreviewWriter w(dir, 3, "left");
    ASSERT_TRUE(w.start().ok());
    pipeline::FrameSet set;
    set.cameras.push_back(frame_with_sky());
    tracking::TrackerOutput out;
    for (int i = 0; i < 10; ++i) {
      set.frame_index = i;
      w.offer(set, out);
      // Give the writer time so that no frame is skipped as busy (the count is checked below).
      for (int k = 0; k < 200 && w.written() + w.errors() + w.skipped_busy() <
                                     static_cast<std::uint64_t>(i / 3 + 1);
           ++k) {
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
  PreviewWriter w("/proc/aotrack-no-such/preview", 1, "left");
  const auto s = w.start();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("/proc/aotrack-no-such/preview"), std::string::npos);
}

}  // namespace
}  // namespace aotrack::app
