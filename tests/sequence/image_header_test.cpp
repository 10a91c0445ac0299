#include "sequence/image_header.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "sequence/frame_image.h"
#include "tests/file_text.h"

namespace aotrack::sequence {
namespace {

namespace fs = std::filesystem;
using test::slurp;
using test::spit;

fs::path temp(const std::string& name) { return fs::path(::testing::TempDir()) / name; }

TEST(ImageHeader, ReadsSizeChannelsAndDepthOfEachFormatWithoutDecoding) {
  const cv::Mat mono(48, 64, CV_8UC1, cv::Scalar(100));
  const cv::Mat colour(30, 40, CV_8UC3, cv::Scalar(10, 20, 30));
  const cv::Mat deep(20, 24, CV_16UC1, cv::Scalar(4000));
  struct Case {
    std::string file;
    cv::Mat image;
    std::string format;
    int channels, bits;
  };
  const Case cases[] = {{"h.png", mono, "png", 1, 8},    {"h16.png", deep, "png", 1, 16},
                        {"hc.png", colour, "png", 3, 8}, {"h.pgm", mono, "pnm", 1, 8},
                        {"h.ppm", colour, "pnm", 3, 8},  {"h16.pgm", deep, "pnm", 1, 16},
                        {"h.tiff", mono, "tiff", 1, 8},  {"h.jpg", colour, "jpeg", 3, 8}};
  for (const Case& c : cases) {
    const fs::path p = temp(c.file);
    ASSERT_TRUE(cv::imwrite(p.string(), c.image)) << c.file;
    auto h = read_image_header(p);
    ASSERT_TRUE(h) << c.file << ": " << h.error().message;
    ASSERT_TRUE(*h) << c.file;
    EXPECT_EQ((*h)->format, c.format) << c.file;
    EXPECT_EQ((*h)->width, c.image.cols) << c.file;
    EXPECT_EQ((*h)->height, c.image.rows) << c.file;
    EXPECT_EQ((*h)->channels, c.channels) << c.file;
    EXPECT_EQ((*h)->bits, c.bits) << c.file;
    EXPECT_TRUE(check_image_complete(p, **h)) << c.file;
  }
}

// libtiff writes the directory after the image data: for a frame of megabytes it lies far
// beyond the first bytes, and is read where it is.
TEST(ImageHeader, ReadsATiffWhoseDirectoryFollowsTheData) {
  const fs::path p = temp("large.tiff");
  ASSERT_TRUE(cv::imwrite(p.string(), cv::Mat(1200, 1600, CV_8UC1, cv::Scalar(90)),
                          {cv::IMWRITE_TIFF_COMPRESSION, 1}));
  ASSERT_GT(fs::file_size(p), 1'000'000u);
  auto h = read_image_header(p);
  ASSERT_TRUE(h) << h.error().message;
  ASSERT_TRUE(*h);
  EXPECT_EQ((*h)->width, 1600);
  EXPECT_EQ((*h)->height, 1200);
  EXPECT_TRUE(read_frame_image(p, FrameDepth::k8, cv::Size(1600, 1200)));
}

// Metadata segments (EXIF, ICC, XMP) before a JPEG's frame header may take more than the first
// 64 KB: the segments are walked by their lengths through the file.
TEST(ImageHeader, ReadsAJpegWhoseFrameHeaderFollowsLargeMetadata) {
  const fs::path plain = temp("plain.jpg");
  ASSERT_TRUE(cv::imwrite(plain.string(), cv::Mat(48, 64, CV_8UC1, cv::Scalar(90))));
  const std::string bytes = slurp(plain);
  std::string app;  // two APP1 segments of 60000 bytes of payload each
  for (int k = 0; k < 2; ++k) {
    const int len = 60000 + 2;
    app += std::string{'\xFF', '\xE1', static_cast<char>(len >> 8), static_cast<char>(len & 0xFF)};
    app += std::string(60000, 'm');
  }
  const fs::path p = temp("metadata.jpg");
  spit(p, bytes.substr(0, 2) + app + bytes.substr(2));
  auto h = read_image_header(p);
  ASSERT_TRUE(h) << h.error().message;
  ASSERT_TRUE(*h);
  EXPECT_EQ((*h)->width, 64);
  EXPECT_EQ((*h)->height, 48);
  EXPECT_TRUE(read_frame_image(p, FrameDepth::k8, cv::Size(64, 48)));
}

TEST(ImageHeader, BrokenFilesAreErrorsNamingTheFile) {
  const fs::path png = temp("whole.png");
  ASSERT_TRUE(cv::imwrite(png.string(), cv::Mat(48, 64, CV_8UC1, cv::Scalar(7))));
  const std::string bytes = slurp(png);
  const fs::path empty = temp("empty.png");
  spit(empty, "");
  auto e = read_image_header(empty);
  ASSERT_FALSE(e);
  EXPECT_NE(e.error().message.find(empty.string() + ": empty file"), std::string::npos);
  const fs::path cut_header = temp("cut_header.png");
  spit(cut_header, bytes.substr(0, 20));
  EXPECT_FALSE(read_image_header(cut_header));
  const fs::path cut_data = temp("cut_data.png");
  spit(cut_data, bytes.substr(0, bytes.size() - 20));
  auto h = read_image_header(cut_data);
  ASSERT_TRUE(h && *h);
  auto complete = check_image_complete(cut_data, **h);
  ASSERT_FALSE(complete);
  EXPECT_NE(complete.error().message.find("truncated PNG"), std::string::npos);
  // Bytes after IEND (some writers append metadata) do not make a PNG incomplete.
  const fs::path trailing = temp("trailing.png");
  spit(trailing, bytes + "appended by some tool");
  auto ht = read_image_header(trailing);
  ASSERT_TRUE(ht && *ht);
  EXPECT_TRUE(check_image_complete(trailing, **ht));
  // A binary PGM shorter than its header says.
  const fs::path pgm = temp("cut.pgm");
  spit(pgm, "P5\n# a comment\n64 48\n255\n" + std::string(1000, '\x10'));
  auto hp = read_image_header(pgm);
  ASSERT_TRUE(hp && *hp);
  EXPECT_EQ((*hp)->width, 64);
  auto cp = check_image_complete(pgm, **hp);
  ASSERT_FALSE(cp);
  EXPECT_NE(cp.error().message.find("needs 3097"), std::string::npos) << cp.error().message;
  // A TIFF whose directory offset is near 2^32 (found by fuzz_frame: the offset wrapped).
  const fs::path wraps = temp("wraps.tiff");
  spit(wraps, std::string("II*\0", 4) + std::string(54, '\xff'));
  auto hw = read_image_header(wraps);
  ASSERT_FALSE(hw);
  EXPECT_NE(hw.error().message.find("TIFF directory at byte 4294967295"), std::string::npos)
      << hw.error().message;
  // Bytes of no known format have no header here: the decoder decides.
  const fs::path other = temp("other.bin");
  spit(other, std::string(100, 'x'));
  auto ho = read_image_header(other);
  ASSERT_TRUE(ho);
  EXPECT_FALSE(*ho);
}

TEST(ReadFrameImage, RefusesAnotherSizeFromTheHeaderBeforeDecoding) {
  const fs::path p = temp("frame.png");
  ASSERT_TRUE(cv::imwrite(p.string(), cv::Mat(48, 64, CV_8UC1, cv::Scalar(7))));
  EXPECT_TRUE(read_frame_image(p, FrameDepth::k8, cv::Size(64, 48)));
  auto wrong = read_frame_image(p, FrameDepth::k8, cv::Size(640, 480));
  ASSERT_FALSE(wrong);
  EXPECT_NE(
      wrong.error().message.find("frame is 64x48 (its header; not decoded), expected 640x480"),
      std::string::npos)
      << wrong.error().message;
}

}  // namespace
}  // namespace aotrack::sequence
