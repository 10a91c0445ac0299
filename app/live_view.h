#pragma once
// What the live page shows: each camera's latest annotated preview as JPEG (app/preview_drawing.h)
// and the latest frame's tracks, kept for the status server to hand out.
//
// Threading: offer() is called from the tracker stage once per frame; it copies the frame's
// track reports and, when a preview is due (at most `max_fps` per second of frame time), hands
// the frame's buffers (shared, not copied) to the encoder thread's one-frame mailbox. A preview
// due while the previous one is still being encoded is skipped and counted: a slow encoder or
// browser never holds up a frame. preview() and status_json() are called from the server's
// threads and only copy a pointer or the track list.

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/latest_job_worker.h"
#include "app/status_server.h"
#include "pipeline/frame_chain.h"
#include "tracking/track_report.h"

namespace aotrack::app {

struct LiveViewConfig {
  double max_fps = 4.0;  // previews per camera and second of frame time; 0: none
  int width = 800;       // [px]
  int jpeg_quality = 75;
};

class LiveView {
 public:
  // camera_ids: the sequence's cameras, in the order of FrameSet::cameras.
  LiveView(LiveViewConfig config, std::vector<std::string> camera_ids);
  ~LiveView();
  LiveView(const LiveView&) = delete;
  LiveView& operator=(const LiveView&) = delete;

  void start();
  void offer(const pipeline::FrameSet& set, const tracking::TrackerOutput& out);
  // Finishes the preview being encoded, then stops the encoder.
  void stop() { worker_.stop(); }

  PreviewImage preview(const std::string& camera) const;
  // {"frame_index", "utc", "tracks": [the tracks.jsonl records of the live tracks], "cameras":
  // [{"id", "preview_frame"}], "preview": {"fps", "width", "encoded", "skipped_busy", "errors"}}
  nlohmann::json status_json() const;

  std::uint64_t encoded() const { return encoded_; }
  std::uint64_t skipped_busy() const { return skipped_; }
  std::uint64_t errors() const { return errors_; }

 private:
  struct Job {
    std::int64_t frame_index = 0;
    core::UtcNs utc_ns = 0;
    std::vector<pipeline::CameraFrame> cameras;
    std::vector<tracking::TrackReport> tracks;
  };
  void encode(const Job& job);

  LiveViewConfig cfg_;
  std::vector<std::string> camera_ids_;
  std::int64_t period_ns_ = 0;
  std::int64_t last_due_ns_ = 0;  // the tracker stage's only
  bool any_due_ = false;
  mutable std::mutex m_;  // guards the four below
  std::int64_t frame_index_ = -1;
  core::UtcNs utc_ns_ = 0;
  std::vector<tracking::TrackReport> tracks_;
  std::vector<PreviewImage> previews_;  // by camera
  std::atomic<std::uint64_t> encoded_{0}, skipped_{0}, errors_{0};
  LatestJobWorker<Job> worker_;  // last: stopped before the members it writes go
};

}  // namespace aotrack::app
