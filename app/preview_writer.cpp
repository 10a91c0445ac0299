#include "app/preview_writer.h"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <system_error>

#include "flare/flare_detector.h"

namespace aotrack::app {

cv::Mat draw_preview(const pipeline::CameraFrame& cf, const std::vector<tracking::TrackReport>& tracks,
                     int out_width) {
  cv::Mat out;
  if (cf.image.empty()) return out;
  const double scale = static_cast<double>(out_width) / cf.image.cols;
  if (cf.flare) {
    out = flare::draw_flare_overlay(cf.image, *cf.flare, out_width);
  } else {
    cv::Mat small;
    cv::resize(cf.image, small, cv::Size(), scale, scale, cv::INTER_AREA);
    cv::cvtColor(small, out, cv::COLOR_GRAY2BGR);
  }
  if (!cf.sky.empty()) {  // the horizon: where the sky region ends
    cv::Mat sky;
    cv::resize(cf.sky, sky, out.size(), 0, 0, cv::INTER_NEAREST);
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(sky, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    cv::drawContours(out, contours, -1, cv::Scalar(255, 255, 0), 1);
  }
  auto at = [&](const Eigen::Vector2d& p) {
    return cv::Point(static_cast<int>(std::lround(p.x() * scale)),
                     static_cast<int>(std::lround(p.y() * scale)));
  };
  for (const auto& d : cf.morph) {
    cv::rectangle(out, at(d.centroid_px) - cv::Point(4, 4), at(d.centroid_px) + cv::Point(4, 4),
                  cv::Scalar(0, 200, 0), 1);
  }
  for (const auto& d : cf.diff) {
    cv::rectangle(out, at(d.centroid_px) - cv::Point(6, 6), at(d.centroid_px) + cv::Point(6, 6),
                  cv::Scalar(255, 64, 0), 1);
  }
  for (const auto& t : tracks) {
    if (!t.pixel || t.status == tracking::TrackStatus::kDeleted) continue;
    const cv::Scalar colour = t.valid ? cv::Scalar(0, 0, 255) : cv::Scalar(0, 255, 255);
    cv::circle(out, at(*t.pixel), t.valid ? 12 : 9, colour, t.valid ? 2 : 1);
    cv::putText(out, std::to_string(t.id), at(*t.pixel) + cv::Point(14, -6),
                cv::FONT_HERSHEY_SIMPLEX, 0.45, colour, 1);
  }
  return out;
}

PreviewWriter::PreviewWriter(std::filesystem::path dir, int every_n)
    : dir_(std::move(dir)), every_n_(every_n > 0 ? every_n : 1) {}

PreviewWriter::~PreviewWriter() { stop(); }

core::Status PreviewWriter::start() {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec || !std::filesystem::is_directory(dir_)) {
    return core::Error{"preview_dir " + dir_.string() + ": cannot create the directory" +
                       (ec ? " (" + ec.message() + ")" : std::string())};
  }
  thread_ = std::thread([this] { loop(); });
  return core::ok_status();
}

void PreviewWriter::offer(const pipeline::FrameSet& set, const tracking::TrackerOutput& out) {
  if (!thread_.joinable() || set.cameras.empty() || !set.cameras[0].present) return;
  if (set.frame_index % every_n_.load() != 0) return;
  std::lock_guard<std::mutex> l(m_);
  if (busy_ || job_) {
    ++skipped_;
    return;
  }
  Job j;
  j.frame_index = set.frame_index;
  j.camera = set.cameras[0];  // shares the pixel buffers (reference-counted), no copy
  j.tracks = out.tracks;
  job_ = std::move(j);
  cv_.notify_one();
}

void PreviewWriter::stop() {
  {
    std::lock_guard<std::mutex> l(m_);
    stop_ = true;
  }
  cv_.notify_one();
  if (thread_.joinable()) thread_.join();
}

void PreviewWriter::loop() {
  for (;;) {
    Job j;
    {
      std::unique_lock<std::mutex> l(m_);
      cv_.wait(l, [&] { return stop_ || job_; });
      if (!job_) return;  // stopping, nothing pending
      j = std::move(*job_);
      job_.reset();
      busy_ = true;
    }
    write(j);
    std::lock_guard<std::mutex> l(m_);
    busy_ = false;
  }
}

void PreviewWriter::write(const Job& job) {
  char name[48];
  std::snprintf(name, sizeof name, "preview_%08lld.png", static_cast<long long>(job.frame_index));
  const std::filesystem::path file = dir_ / name;
  try {
    const cv::Mat img = draw_preview(job.camera, job.tracks, 1024);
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
