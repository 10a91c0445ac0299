#include "sequence/frame_reader.h"

#include <opencv2/videoio.hpp>

namespace aotrack::sequence {

using core::Error;
using core::Result;

struct FrameReader::Video {
  cv::VideoCapture cap;
  std::int64_t next = 0;  // index of the frame the next grab() returns
};

FrameReader::~FrameReader() = default;

core::Result<std::unique_ptr<FrameReader>> FrameReader::open(
    const std::filesystem::path& seq_dir, const core::CameraSpec& camera,
    std::vector<core::FrameTimestamp> table, sequence::FrameDepth depth) {
  if (!camera.frames) return core::Error{"camera '" + camera.id + "': no frames location"};
  std::unique_ptr<FrameReader> r(new FrameReader());
  r->camera_ = camera;
  r->frames_path_ = sequence::resolve_path(seq_dir, camera.frames->path);
  r->table_ = std::move(table);
  r->depth_ = depth;
  std::error_code ec;
  if (camera.frames->kind == core::FramesKind::kImages) {
    if (!std::filesystem::is_directory(r->frames_path_, ec)) {
      return core::Error{r->frames_path_.string() + ": frames folder missing (camera '" +
                         camera.id + "')"};
    }
  } else {
    if (!std::filesystem::is_regular_file(r->frames_path_, ec)) {
      return core::Error{r->frames_path_.string() + ": video file missing (camera '" + camera.id +
                         "')"};
    }
    r->video_ = std::make_unique<Video>();
    bool ok = false;
    try {
      ok = r->video_->cap.open(r->frames_path_.string(), cv::CAP_ANY);
    } catch (const cv::Exception& e) {
      return core::Error{r->frames_path_.string() + ": cannot open video (" + e.what() + ")"};
    }
    if (!ok) return core::Error{r->frames_path_.string() + ": cannot open video"};
  }
  return r;
}

std::filesystem::path FrameReader::file_of(std::size_t row) const {
  if (video_ || row >= table_.size()) return {};
  const auto& t = table_[row];
  if (!t.file.empty()) return frames_path_ / t.file;
  auto name = sequence::frame_file_name(camera_.frames->pattern, t.frame_index);
  return name ? frames_path_ / *name : std::filesystem::path{};
}

core::Result<cv::Mat> FrameReader::check_size(cv::Mat m, const std::string& what) const {
  const auto& k = camera_.intrinsics;
  if (m.cols != k.width || m.rows != k.height) {
    return core::Error{what + ": frame is " + std::to_string(m.cols) + "x" +
                       std::to_string(m.rows) + ", camera '" + camera_.id + "' is " +
                       std::to_string(k.width) + "x" + std::to_string(k.height)};
  }
  return m;
}

core::Result<cv::Mat> FrameReader::read(std::size_t row) {
  if (row >= table_.size()) {
    return core::Error{"camera '" + camera_.id + "': frame row " + std::to_string(row) +
                       " beyond the frame table (" + std::to_string(table_.size()) + " rows)"};
  }
  const core::FrameTimestamp& t = table_[row];
  if (!video_) {
    const auto file = file_of(row);
    if (file.empty()) return core::Error{"camera '" + camera_.id + "': bad frame pattern"};
    const auto& k = camera_.intrinsics;
    auto m = sequence::read_frame_image(file, depth_, cv::Size(k.width, k.height));
    if (!m) return core::Error{m.error().message + " (camera '" + camera_.id + "')"};
    return check_size(std::move(*m), file.string());
  }
  Video& v = *video_;
  const std::string what = frames_path_.string() + " frame " + std::to_string(t.frame_index);
  try {
    if (t.frame_index < v.next) {
      v.cap.set(cv::CAP_PROP_POS_FRAMES, static_cast<double>(t.frame_index));
      v.next = t.frame_index;
    }
    while (v.next < t.frame_index) {
      if (!v.cap.grab()) return core::Error{what + ": video ends before this frame"};
      ++v.next;
    }
    cv::Mat img;
    if (!v.cap.read(img) || img.empty())
      return core::Error{what + ": video ends before this frame"};
    ++v.next;
    auto m = sequence::to_mono(img, depth_);
    if (!m) return core::Error{what + ": " + m.error().message};
    return check_size(std::move(*m), what);
  } catch (const cv::Exception& e) {
    return core::Error{what + ": decode error (" + e.what() + ")"};
  }
}

}  // namespace aotrack::sequence
