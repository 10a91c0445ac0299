#pragma once
// Conversion of one V4L2 frame (the bytes of a dequeued buffer) to an owned 8-bit mono image.
//
//   GREY  copied row by row (bytes_per_line may exceed width: the padding is skipped);
//   Y16   16-bit little-endian luma, reduced to 8 bits by taking the high byte (value >> 8), so the
//         full 16-bit range maps to 0..255; a sensor that puts 10/12-bit data LSB-aligned into Y16
//         (not what the spec says) would come out dark;
//   YUYV  the Y bytes (every other byte), chroma dropped;
//   MJPG  decoded with cv::imdecode(IMREAD_GRAYSCALE). The data must start with the SOI marker
//         and hold an EOI marker (trailing zero padding after EOI is allowed): a truncated frame
//         is rejected, not delivered half grey. The decoded size must equal width x height.
// A frame that is too short for its geometry, or a fourcc outside these four, is an error (the
// caller counts it). Pure functions, thread-safe.

#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

#include "core/result.h"

namespace aotrack::capture {

// The fourcc as text, trailing spaces trimmed ("GREY", "Y16", "YUYV", "MJPG"); non-printable
// bytes as '?'.
std::string fourcc_to_string(std::uint32_t fourcc);

// True for the four formats v4l2_to_mono8 converts.
bool v4l2_fourcc_supported(std::uint32_t fourcc);

struct V4l2FrameLayout {
  std::uint32_t fourcc = 0;
  int width = 0;
  int height = 0;
  std::size_t bytes_per_line = 0;  // ignored for MJPG
};

// `data` holds `bytes_used` bytes (the buffer's bytesused, already checked against its length).
core::Result<cv::Mat> v4l2_to_mono8(const V4l2FrameLayout& layout, const std::uint8_t* data,
                                    std::size_t bytes_used);

}  // namespace aotrack::capture
