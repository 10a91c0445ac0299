#include "app/preview_drawing.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "flare/flare_detector.h"

namespace aotrack::app {
namespace {

// Text with a dark outline, legible on sky and terrain alike.
void label(cv::Mat& img, const std::string& text, cv::Point at, const cv::Scalar& colour,
           double scale = 0.45) {
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

}  // namespace

cv::Mat draw_preview(const pipeline::CameraFrame& cf,
                     const std::vector<tracking::TrackReport>& tracks, int out_width,
                     const PreviewCaption& caption) {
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
    if (!caption.camera_id.empty() && t.camera_id != caption.camera_id) continue;
    const cv::Scalar colour = t.valid ? cv::Scalar(0, 0, 255) : cv::Scalar(0, 255, 255);
    // A square, unlike the flare stage's circles (declared flares are red circles).
    const cv::Point half(t.valid ? 12 : 9, t.valid ? 12 : 9);
    cv::rectangle(out, at(*t.pixel) - half, at(*t.pixel) + half, colour, t.valid ? 2 : 1);
    // The label right of the square, or left of it where it would leave the image.
    const std::string text =
        std::to_string(t.id) + " " + std::string(tracking::status_name(t.status));
    int base = 0;
    const int w = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, 0.45, 3, &base).width;
    cv::Point where = at(*t.pixel) + cv::Point(half.x + 3, -6);
    if (where.x + w > out.cols) where.x = at(*t.pixel).x - half.x - 3 - w;
    label(out, text, where, colour);
  }
  label(out,
        caption.camera_id + "  frame " + std::to_string(caption.frame_index) + "  " +
            core::format_utc(caption.utc_ns),
        cv::Point(6, out.rows - 8), cv::Scalar(255, 255, 255), 0.5);
  return out;
}

}  // namespace aotrack::app
