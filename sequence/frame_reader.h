#pragma once
// Reads a camera's frames from a sequence, as listed in its frame table, either from an image
// folder (any row, in any order) or from a video file (OpenCV videoio; fastest in order,
// backward reads re-seek). Frames come out mono by the rule of sequence/frame_image.h (colour ->
// BT.601 luminance; 8-bit stays 8-bit, 16-bit stays 16-bit unless FrameDepth::k8).
// A frame whose size differs from the camera's intrinsics is an error naming the file.
// Not thread-safe: one reader per thread (an image-folder reader may be copied per thread).

#include <filesystem>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <vector>

#include "core/meta_samples.h"
#include "core/result.h"
#include "sequence/frame_image.h"
#include "sequence/sequence.h"

namespace aotrack::sequence {

class FrameReader {
 public:
  // seq_dir: the sequence directory; camera must have frames; table: its timestamps.csv rows.
  static core::Result<std::unique_ptr<FrameReader>> open(
      const std::filesystem::path& seq_dir, const core::CameraSpec& camera,
      std::vector<core::FrameTimestamp> table,
      sequence::FrameDepth depth = sequence::FrameDepth::kKeep);
  ~FrameReader();

  std::size_t size() const { return table_.size(); }
  const core::FrameTimestamp& timestamp(std::size_t row) const { return table_.at(row); }
  // The image file of a row (image folders only; empty for a video).
  std::filesystem::path file_of(std::size_t row) const;
  // Decodes the frame of row `row` of the frame table.
  core::Result<cv::Mat> read(std::size_t row);

 private:
  struct Video;
  FrameReader() = default;
  core::Result<cv::Mat> check_size(cv::Mat m, const std::string& what) const;
  core::CameraSpec camera_;
  std::filesystem::path frames_path_;  // folder or video file, absolute
  std::vector<core::FrameTimestamp> table_;
  sequence::FrameDepth depth_ = sequence::FrameDepth::kKeep;
  std::unique_ptr<Video> video_;
};

}  // namespace aotrack::sequence
