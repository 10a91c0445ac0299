#include "app/live_view.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>

#include "app/preview_drawing.h"
#include "tracking/track_json.h"

namespace aotrack::app {

LiveView::LiveView(LiveViewConfig config, std::vector<std::string> camera_ids)
    : cfg_(config),
      camera_ids_(std::move(camera_ids)),
      period_ns_(cfg_.max_fps > 0 ? static_cast<std::int64_t>(std::llround(1e9 / cfg_.max_fps))
                                  : 0),
      previews_(camera_ids_.size()) {}

LiveView::~LiveView() { stop(); }

void LiveView::start() {
  if (cfg_.max_fps > 0) worker_.start([this](Job& j) { encode(j); });
}

void LiveView::offer(const pipeline::FrameSet& set, const tracking::TrackerOutput& out) {
  {
    std::lock_guard<std::mutex> l(m_);
    frame_index_ = set.frame_index;
    utc_ns_ = set.utc_ns;
    tracks_.clear();
    for (const auto& t : out.tracks) {
      if (t.status != tracking::TrackStatus::kDeleted) tracks_.push_back(t);
    }
  }
  if (!worker_.running()) return;
  // Due by the frames' own time: a replay at any speed shows the same frames, and a stalled
  // clock cannot flood the encoder.
  if (any_due_ && set.utc_ns - last_due_ns_ < period_ns_ && set.utc_ns >= last_due_ns_) return;
  any_due_ = true;
  last_due_ns_ = set.utc_ns;
  Job j{set.frame_index, set.utc_ns, set.cameras, out.tracks};  // buffers shared, not copied
  if (!worker_.offer(std::move(j))) ++skipped_;
}

void LiveView::encode(const Job& job) {
  const std::vector<int> params{cv::IMWRITE_JPEG_QUALITY, cfg_.jpeg_quality};
  for (std::size_t i = 0; i < job.cameras.size() && i < camera_ids_.size(); ++i) {
    const pipeline::CameraFrame& cf = job.cameras[i];
    if (!cf.present || cf.image.empty()) continue;
    try {
      const cv::Mat img = draw_preview(cf, job.tracks, std::min(cfg_.width, cf.image.cols),
                                       {camera_ids_[i], job.frame_index, job.utc_ns});
      std::vector<unsigned char> bytes;
      if (img.empty() || !cv::imencode(".jpg", img, bytes, params)) {
        ++errors_;
        continue;
      }
      auto jpeg = std::make_shared<const std::string>(bytes.begin(), bytes.end());
      std::lock_guard<std::mutex> l(m_);
      previews_[i] = PreviewImage{std::move(jpeg), job.frame_index};
      ++encoded_;
    } catch (const cv::Exception& e) {
      spdlog::warn("live preview of camera {}: {}", camera_ids_[i], e.what());
      ++errors_;
    }
  }
}

PreviewImage LiveView::preview(const std::string& camera) const {
  std::lock_guard<std::mutex> l(m_);
  for (std::size_t i = 0; i < camera_ids_.size(); ++i) {
    if (camera_ids_[i] == camera) return previews_[i];
  }
  return {};
}

nlohmann::json LiveView::status_json() const {
  std::vector<tracking::TrackReport> tracks;
  nlohmann::json j;
  nlohmann::json cameras = nlohmann::json::array();
  {
    std::lock_guard<std::mutex> l(m_);
    tracks = tracks_;
    j["frame_index"] = frame_index_;
    j["utc"] = frame_index_ >= 0 ? core::format_utc(utc_ns_) : std::string();
    for (std::size_t i = 0; i < camera_ids_.size(); ++i) {
      cameras.push_back({{"id", camera_ids_[i]}, {"preview_frame", previews_[i].frame_index}});
    }
  }
  nlohmann::json list = nlohmann::json::array();
  for (const auto& t : tracks) list.push_back(tracking::track_to_json(t));  // off the lock
  j["tracks"] = std::move(list);
  j["cameras"] = std::move(cameras);
  j["preview"] = {{"fps", cfg_.max_fps},
                  {"width", cfg_.width},
                  {"encoded", encoded_.load()},
                  {"skipped_busy", skipped_.load()},
                  {"errors", errors_.load()}};
  return j;
}

}  // namespace aotrack::app
