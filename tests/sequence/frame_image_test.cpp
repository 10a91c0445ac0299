#include "sequence/frame_image.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

namespace aotrack::sequence {
namespace {

namespace fs = std::filesystem;

TEST(FrameImage, Mono8And16RoundTripExactly) {
  cv::Mat m8(5, 7, CV_8UC1);
  cv::Mat m16(5, 7, CV_16UC1);
  for (int y = 0; y < 5; ++y) {
    for (int x = 0; x < 7; ++x) {
      m8.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(y * 40 + x);
      m16.at<std::uint16_t>(y, x) = static_cast<std::uint16_t>(y * 13000 + x * 7);
    }
  }
  const fs::path dir = fs::path(::testing::TempDir());
  for (const char* ext : {".png", ".pgm", ".tiff"}) {
    const fs::path p8 = dir / (std::string("fi8") + ext);
    const fs::path p16 = dir / (std::string("fi16") + ext);
    ASSERT_TRUE(write_frame_image(p8, m8)) << ext;
    ASSERT_TRUE(write_frame_image(p16, m16)) << ext;
    auto r8 = read_frame_image(p8);
    auto r16 = read_frame_image(p16);
    ASSERT_TRUE(r8) << r8.error().message;
    ASSERT_TRUE(r16) << r16.error().message;
    EXPECT_EQ(r8->type(), CV_8UC1);
    EXPECT_EQ(r16->type(), CV_16UC1);
    EXPECT_EQ(cv::countNonZero(*r8 != m8), 0) << ext;
    EXPECT_EQ(cv::countNonZero(*r16 != m16), 0) << ext;
    auto down = read_frame_image(p16, FrameDepth::k8);
    ASSERT_TRUE(down);
    EXPECT_EQ(down->type(), CV_8UC1);
    EXPECT_EQ(down->at<std::uint8_t>(4, 6),
              static_cast<int>(std::lround((4 * 13000 + 42) * 255.0 / 65535.0)));
  }
}

TEST(FrameImage, ColourBecomesBt601Luminance) {
  cv::Mat bgr(2, 2, CV_8UC3, cv::Scalar(0, 0, 0));
  bgr.at<cv::Vec3b>(0, 0) = {0, 0, 255};  // red
  bgr.at<cv::Vec3b>(0, 1) = {0, 255, 0};  // green
  bgr.at<cv::Vec3b>(1, 0) = {255, 0, 0};  // blue
  bgr.at<cv::Vec3b>(1, 1) = {255, 255, 255};
  auto m = to_mono(bgr);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->type(), CV_8UC1);
  EXPECT_NEAR(m->at<std::uint8_t>(0, 0), 0.299 * 255, 1.0);
  EXPECT_NEAR(m->at<std::uint8_t>(0, 1), 0.587 * 255, 1.0);
  EXPECT_NEAR(m->at<std::uint8_t>(1, 0), 0.114 * 255, 1.0);
  EXPECT_EQ(m->at<std::uint8_t>(1, 1), 255);
  const fs::path p = fs::path(::testing::TempDir()) / "colour.png";
  ASSERT_TRUE(write_frame_image(p, bgr));
  auto r = read_frame_image(p);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->type(), CV_8UC1);
}

TEST(FrameImage, MissingAndCorruptFilesAreErrorsNamingTheFile) {
  const fs::path dir = fs::path(::testing::TempDir());
  auto missing = read_frame_image(dir / "no_such_frame.png");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("no_such_frame.png"), std::string::npos);
  EXPECT_NE(missing.error().message.find("missing"), std::string::npos);
  const fs::path bad = dir / "corrupt.png";
  {
    FILE* f = std::fopen(bad.c_str(), "wb");
    std::fputs("\x89PNG not really", f);
    std::fclose(f);
  }
  auto corrupt = read_frame_image(bad);
  ASSERT_FALSE(corrupt);
  EXPECT_NE(corrupt.error().message.find("corrupt.png"), std::string::npos);
  EXPECT_FALSE(write_frame_image(dir / "f.png", cv::Mat(2, 2, CV_32FC1)));
}

}  // namespace
}  // namespace aotrack::sequence
