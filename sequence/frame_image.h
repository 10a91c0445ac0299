#pragma once
// Reading and writing one frame image file of a sequence (PNG, PGM or TIFF; 8 or 16 bit; mono
// or colour), with the sequence format's conversion rule to mono:
//   - colour (3 or 4 channels, BGR[A] as OpenCV decodes) -> luminance by cv::COLOR_BGR2GRAY
//     (ITU-R BT.601 weights 0.299 R + 0.587 G + 0.114 B); alpha is dropped;
//   - the bit depth is kept: CV_8UC1 stays 8-bit, 16-bit files give CV_16UC1 (full 0..65535
//     scale; a 12-bit sensor stored in 16 bit is not rescaled). FrameDepth::k8 converts 16-bit
//     to 8-bit by v * 255 / 65535 rounded.
// Video files are read by sequence/frame_reader.h (OpenCV videoio).
// Thread-safe.

#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <optional>

#include "core/result.h"
#include "core/status.h"

namespace aotrack::sequence {

enum class FrameDepth { kKeep, k8 };

// The header is read first (sequence/image_header.h): a file whose header is cut short, whose
// data is truncated, that declares more than core::kMaxImageSide a side or, with `expected`,
// another size, is an error naming the file, and is not decoded. With `expected` (a sequence's
// frame) the file must be PNG, PGM/PPM, TIFF or JPEG; without it other formats OpenCV reads are
// decoded as they are.
core::Result<cv::Mat> read_frame_image(const std::filesystem::path& file,
                                       FrameDepth depth = FrameDepth::kKeep,
                                       std::optional<cv::Size> expected = std::nullopt);
// Converts a decoded image (any of the above types) to mono by the same rule.
core::Result<cv::Mat> to_mono(const cv::Mat& image, FrameDepth depth = FrameDepth::kKeep);
// Writes CV_8UC1/CV_16UC1/CV_8UC3/CV_16UC3 as PNG (or PGM/TIFF by the extension).
core::Status write_frame_image(const std::filesystem::path& file, const cv::Mat& image);

}  // namespace aotrack::sequence
