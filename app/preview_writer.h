#pragma once
// The daemon's annotated preview: every N-th frame of the first camera, reduced to 1024 px wide,
// with the flare stage's drawing (flare line, window, candidates, declared flares), the horizon
// (edge of the sky mask, cyan), the detections (morphological green, differencing blue) and the
// tracks (valid red, others yellow, with their id), written as PNG files
// <dir>/preview_<frame index>.png.
//
// Threading: offer() is called from the tracker stage; drawing and PNG encoding run on the
// writer's own thread with a one-frame mailbox, so a slow disk never delays a frame: a frame
// offered while the previous one is still being written is skipped and counted.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <optional>
#include <thread>

#include "core/status.h"
#include "pipeline/frame_chain.h"
#include "tracking/track_report.h"

namespace aotrack::app {

class PreviewWriter {
 public:
  PreviewWriter(std::filesystem::path dir, int every_n);
  ~PreviewWriter();
  PreviewWriter(const PreviewWriter&) = delete;
  PreviewWriter& operator=(const PreviewWriter&) = delete;

  // Creates the directory and starts the writer thread; the error names the directory.
  core::Status start();
  void offer(const pipeline::FrameSet& set, const tracking::TrackerOutput& out);
  void set_every_n(int n) { every_n_ = n > 0 ? n : 1; }
  // Waits for the frame being written, then stops the thread.
  void stop();

  std::uint64_t written() const { return written_; }
  std::uint64_t skipped_busy() const { return skipped_; }
  std::uint64_t errors() const { return errors_; }

 private:
  struct Job {
    std::int64_t frame_index = 0;
    pipeline::CameraFrame camera;
    std::vector<tracking::TrackReport> tracks;
  };
  void loop();
  void write(const Job& job);

  std::filesystem::path dir_;
  std::atomic<int> every_n_;
  std::mutex m_;
  std::condition_variable cv_;
  std::optional<Job> job_;
  bool busy_ = false;
  bool stop_ = false;
  std::thread thread_;
  std::atomic<std::uint64_t> written_{0}, skipped_{0}, errors_{0};
};

// Draws one preview image (BGR, `out_width` wide); exposed for tests.
cv::Mat draw_preview(const pipeline::CameraFrame& camera,
                     const std::vector<tracking::TrackReport>& tracks, int out_width);

}  // namespace aotrack::app
