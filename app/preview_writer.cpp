#include "app/preview_writer.h"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <system_error>

#include "app/preview_drawing.h"

namespace aotrack::app {

PreviewWriter::PreviewWriter(std::filesystem::path dir, int every_n, std::string camera_id)
    : dir_(std::move(dir)), every_n_(every_n > 0 ? every_n : 1), camera_id_(std::move(camera_id)) {}

PreviewWriter::~PreviewWriter() { stop(); }

core::Status PreviewWriter::start() {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec || !std::filesystem::is_directory(dir_)) {
    return core::Error{"preview_dir " + dir_.string() + ": cannot create the directory" +
                       (ec ? " (" + ec.message() + ")" : std::string())};
  }
  worker_.start([this](Job& j) { write(j); });
  return core::ok_status();
}

void PreviewWriter::offer(const pipeline::FrameSet& set, const tracking::TrackerOutput& out) {
  if (!worker_.running() || set.cameras.empty() || !set.cameras[0].present) return;
  if (set.frame_index % every_n_.load() != 0) return;
  // The job shares the frame's pixel buffers (reference-counted), no copy.
  if (!worker_.offer(Job{set.frame_index, set.utc_ns, set.cameras[0], out.tracks})) ++skipped_;
}

void PreviewWriter::write(const Job& job) {
  char name[48];
  std::snprintf(name, sizeof name, "preview_%08lld.png", static_cast<long long>(job.frame_index));
  const std::filesystem::path file = dir_ / name;
  try {
    const cv::Mat img =
        draw_preview(job.camera, job.tracks, 1024, {camera_id_, job.frame_index, job.utc_ns});
    if (!img.empty() && cv::imwrite(file.string(), img)) {
      ++written_;
      return;
    }
  } catch (const cv::Exception& e) {
    spdlog::warn("preview {}: {}", file.string(), e.what());
  }
  ++errors_;
}

}  // namespace aotrack::app
