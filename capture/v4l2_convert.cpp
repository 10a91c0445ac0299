#include "capture/v4l2_convert.h"

#include <linux/videodev2.h>

#include <opencv2/imgcodecs.hpp>

namespace aotrack::capture {
namespace {

std::string short_frame(const char* what, std::size_t used, std::size_t needed) {
  return std::string(what) + " frame too short: " + std::to_string(used) + " bytes, " +
         std::to_string(needed) + " needed";
}

// Bytes a packed frame of `bpp` bytes per pixel needs: all rows but the last at full stride.
std::size_t needed_bytes(const V4l2FrameLayout& l, std::size_t bpp) {
  return l.bytes_per_line * static_cast<std::size_t>(l.height - 1) +
         bpp * static_cast<std::size_t>(l.width);
}

bool has_eoi(const std::uint8_t* data, std::size_t n) {
  while (n > 0 && data[n - 1] == 0) --n;  // some cameras pad the buffer after EOI
  return n >= 4 && data[n - 2] == 0xFF && data[n - 1] == 0xD9;
}

}  // namespace

std::string fourcc_to_string(std::uint32_t fourcc) {
  std::string s;
  for (int i = 0; i < 4; ++i) {
    const char c = static_cast<char>((fourcc >> (8 * i)) & 0xFFu);
    s.push_back(c >= 0x20 && c < 0x7F ? c : '?');
  }
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

bool v4l2_fourcc_supported(std::uint32_t fourcc) {
  return fourcc == V4L2_PIX_FMT_GREY || fourcc == V4L2_PIX_FMT_Y16 || fourcc == V4L2_PIX_FMT_YUYV ||
         fourcc == V4L2_PIX_FMT_MJPEG;
}

core::Result<cv::Mat> v4l2_to_mono8(const V4l2FrameLayout& l, const std::uint8_t* data,
                                    std::size_t bytes_used) {
  if (l.width <= 0 || l.height <= 0) return core::Error{"frame size is not positive"};
  if (data == nullptr) return core::Error{"no frame data"};
  // OpenCV takes a non-const pointer for a header over external data; it is only read here.
  auto* p = const_cast<std::uint8_t*>(data);
  switch (l.fourcc) {
    case V4L2_PIX_FMT_GREY: {
      if (l.bytes_per_line < static_cast<std::size_t>(l.width)) {
        return core::Error{"GREY bytesperline " + std::to_string(l.bytes_per_line) + " < width " +
                           std::to_string(l.width)};
      }
      const std::size_t need = needed_bytes(l, 1);
      if (bytes_used < need) return core::Error{short_frame("GREY", bytes_used, need)};
      return cv::Mat(l.height, l.width, CV_8UC1, p, l.bytes_per_line).clone();
    }
    case V4L2_PIX_FMT_Y16:
    case V4L2_PIX_FMT_YUYV: {
      const bool y16 = l.fourcc == V4L2_PIX_FMT_Y16;
      const char* name = y16 ? "Y16" : "YUYV";
      if (l.bytes_per_line < 2 * static_cast<std::size_t>(l.width)) {
        return core::Error{std::string(name) + " bytesperline " + std::to_string(l.bytes_per_line) +
                           " < 2 x width " + std::to_string(l.width)};
      }
      const std::size_t need = needed_bytes(l, 2);
      if (bytes_used < need) return core::Error{short_frame(name, bytes_used, need)};
      // Two bytes per pixel: Y16 little-endian (byte 1 = high byte), YUYV Y0 U Y1 V (byte 0 = Y).
      const cv::Mat pairs(l.height, l.width, CV_8UC2, p, l.bytes_per_line);
      cv::Mat out;
      cv::extractChannel(pairs, out, y16 ? 1 : 0);
      return out;
    }
    case V4L2_PIX_FMT_MJPEG: {
      if (bytes_used < 4 || data[0] != 0xFF || data[1] != 0xD8) {
        return core::Error{"MJPG frame does not start with a JPEG SOI marker"};
      }
      if (!has_eoi(data, bytes_used)) return core::Error{"MJPG frame truncated (no EOI marker)"};
      const cv::Mat encoded(1, static_cast<int>(bytes_used), CV_8UC1, p);
      cv::Mat out;
      try {
        out = cv::imdecode(encoded, cv::IMREAD_GRAYSCALE);
      } catch (const cv::Exception& e) {
        return core::Error{std::string("MJPG decode failed: ") + e.what()};
      }
      if (out.empty()) return core::Error{"MJPG decode failed (corrupt JPEG)"};
      if (out.cols != l.width || out.rows != l.height) {
        return core::Error{"MJPG frame decoded to " + std::to_string(out.cols) + "x" +
                           std::to_string(out.rows) + ", expected " + std::to_string(l.width) +
                           "x" + std::to_string(l.height)};
      }
      if (out.type() != CV_8UC1) return core::Error{"MJPG frame did not decode to 8-bit mono"};
      return out;
    }
    default:
      return core::Error{"unsupported pixel format " + fourcc_to_string(l.fourcc)};
  }
}

}  // namespace aotrack::capture
