#include "sequence/frame_image.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/camera.h"
#include "sequence/image_header.h"

namespace aotrack::sequence {

core::Result<cv::Mat> to_mono(const cv::Mat& image, FrameDepth depth) {
  if (image.empty()) return core::Error{"empty image"};
  const int d = image.depth();
  if (d != CV_8U && d != CV_16U) {
    return core::Error{"unsupported pixel depth (only 8-bit and 16-bit unsigned frames)"};
  }
  cv::Mat mono;
  switch (image.channels()) {
    case 1:
      mono = image;
      break;
    case 3:
      cv::cvtColor(image, mono, cv::COLOR_BGR2GRAY);
      break;
    case 4:
      cv::cvtColor(image, mono, cv::COLOR_BGRA2GRAY);
      break;
    default:
      return core::Error{"unsupported channel count " + std::to_string(image.channels())};
  }
  if (depth == FrameDepth::k8 && mono.depth() == CV_16U) {
    cv::Mat m8;
    mono.convertTo(m8, CV_8U, 255.0 / 65535.0);
    return m8;
  }
  return mono;
}

core::Result<cv::Mat> read_frame_image(const std::filesystem::path& file, FrameDepth depth,
                                       std::optional<cv::Size> expected) {
  auto header = read_image_header(file);
  if (!header) return header.error();
  // A sequence's frame (a size is expected) must be of a format whose header is checked here:
  // OpenCV would otherwise try its other decoders (JPEG 2000, EXR, ...) at any declared size.
  if (!*header && expected) {
    return core::Error{file.string() + ": not a PNG, PGM/PPM, TIFF or JPEG file (not decoded)"};
  }
  if (*header) {
    const ImageHeader& h = **header;
    const std::string size = std::to_string(h.width) + "x" + std::to_string(h.height);
    if (expected && (h.width != expected->width || h.height != expected->height)) {
      return core::Error{file.string() + ": frame is " + size + " (its header; not decoded), " +
                         "expected " + std::to_string(expected->width) + "x" +
                         std::to_string(expected->height)};
    }
    if (h.width > core::kMaxImageSide || h.height > core::kMaxImageSide) {
      return core::Error{file.string() + ": header declares " + size + ", more than " +
                         std::to_string(core::kMaxImageSide) + " px a side (not decoded)"};
    }
    if (auto s = check_image_complete(file, h); !s) return s.error();
  }
  cv::Mat img;
  try {
    img = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    return core::Error{file.string() + ": cannot decode image (" + e.what() + ")"};
  }
  if (img.empty()) return core::Error{file.string() + ": cannot decode image"};
  auto mono = to_mono(img, depth);
  if (!mono) return core::Error{file.string() + ": " + mono.error().message};
  return mono;
}

core::Status write_frame_image(const std::filesystem::path& file, const cv::Mat& image) {
  if (image.empty()) return core::Error{file.string() + ": empty image"};
  const int t = image.type();
  if (t != CV_8UC1 && t != CV_16UC1 && t != CV_8UC3 && t != CV_16UC3) {
    return core::Error{file.string() + ": unsupported image type (need 8/16-bit mono or BGR)"};
  }
  bool ok = false;
  try {
    // PNG compression 1: fast; frames are large and written often.
    ok = cv::imwrite(file.string(), image, {cv::IMWRITE_PNG_COMPRESSION, 1});
  } catch (const cv::Exception& e) {
    return core::Error{file.string() + ": cannot write image (" + e.what() + ")"};
  }
  if (!ok) return core::Error{file.string() + ": cannot write image"};
  return core::ok_status();
}

}  // namespace aotrack::sequence
