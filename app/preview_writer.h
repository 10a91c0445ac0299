#pragma once
// The daemon's annotated previews on disk (outputs.preview_dir): every N-th frame of the first
// camera (app/preview_drawing.h), 1024 px wide, as PNG files <dir>/preview_<frame index>.png.
//
// Threading: offer() is called from the tracker stage; drawing and PNG encoding run on the
// writer's own thread with a one-frame mailbox, so a slow disk never delays a frame: a frame
// offered while the previous one is still being written is skipped and counted.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <string>

#include "app/latest_job_worker.h"
#include "core/status.h"
#include "pipeline/frame_chain.h"
#include "tracking/track_report.h"

namespace aotrack::app {

class PreviewWriter {
 public:
  // camera_id: the first camera's (the caption; its tracks are drawn).
  PreviewWriter(std::filesystem::path dir, int every_n, std::string camera_id);
  ~PreviewWriter();
  PreviewWriter(const PreviewWriter&) = delete;
  PreviewWriter& operator=(const PreviewWriter&) = delete;

  // Creates the directory and starts the writer thread; the error names the directory.
  core::Status start();
  void offer(const pipeline::FrameSet& set, const tracking::TrackerOutput& out);
  void set_every_n(int n) { every_n_ = n > 0 ? n : 1; }
  // Waits for the frame being written, then stops the thread.
  void stop() { worker_.stop(); }

  std::uint64_t written() const { return written_; }
  std::uint64_t skipped_busy() const { return skipped_; }
  std::uint64_t errors() const { return errors_; }

 private:
  struct Job {
    std::int64_t frame_index = 0;
    core::UtcNs utc_ns = 0;
    pipeline::CameraFrame camera;
    std::vector<tracking::TrackReport> tracks;
  };
  void write(const Job& job);

  std::filesystem::path dir_;
  std::atomic<int> every_n_;
  std::string camera_id_;
  std::atomic<std::uint64_t> written_{0}, skipped_{0}, errors_{0};
  LatestJobWorker<Job> worker_;  // last: stopped before the members it writes go
};

}  // namespace aotrack::app
