#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/angles.h"
#include "flare/flare_detector.h"

namespace aotrack::flare {

namespace {

cv::Scalar reject_colour(RejectReason r) {
  switch (r) {
    case RejectReason::kNone:
      return {0, 255, 255};  // yellow: accepted candidate, not (yet) a declared flare
    case RejectReason::kBlooming:
      return {255, 0, 255};  // magenta
    case RejectReason::kSunDisk:
      return {0, 128, 255};  // orange
    case RejectReason::kElongated:
      return {255, 128, 0};  // light blue
    case RejectReason::kClutter:
      return {128, 64, 0};  // dark blue
    case RejectReason::kOffLine:
    case RejectReason::kTooSmall:
      break;
  }
  return {160, 160, 160};  // grey
}

}  // namespace

cv::Mat draw_flare_overlay(const cv::Mat& image, const FlareResult& r, int out_width) {
  const double s = static_cast<double>(out_width) / image.cols;
  cv::Mat small;
  cv::resize(image, small, cv::Size(out_width, static_cast<int>(std::lround(image.rows * s))), 0, 0,
             cv::INTER_AREA);
  // 64 grey levels: invisible on a thumbnail, and it keeps the PNG small.
  if (small.depth() == CV_8U) small &= cv::Scalar::all(0xFC);
  cv::Mat out;
  if (small.channels() == 1) {
    cv::cvtColor(small, out, cv::COLOR_GRAY2BGR);
  } else {
    out = small;
  }
  const auto pt = [s](const Eigen::Vector2d& p) {
    return cv::Point(static_cast<int>(std::lround(p.x() * s)),
                     static_cast<int>(std::lround(p.y() * s)));
  };
  const Eigen::Vector2d c = r.principal_point_px;
  const Eigen::Vector2d d(std::cos(r.alpha_rad), -std::sin(r.alpha_rad));
  const Eigen::Vector2d n(std::sin(r.alpha_rad), std::cos(r.alpha_rad));
  const double len = std::hypot(image.cols, image.rows);
  const double hw = 0.5 * r.window_width_px;
  // Initial line (thin red), window edges (green) and final line (thin green).
  const Eigen::Vector2d d0(std::cos(r.alpha_initial_rad), -std::sin(r.alpha_initial_rad));
  cv::line(out, pt(c - len * d0), pt(c + len * d0), {0, 0, 255}, 1, cv::LINE_AA);
  for (double side : {-1.0, 1.0}) {
    cv::line(out, pt(c + side * hw * n - len * d), pt(c + side * hw * n + len * d), {0, 200, 0}, 1,
             cv::LINE_AA);
  }
  cv::line(out, pt(c - len * d), pt(c + len * d), {0, 255, 0}, 1, cv::LINE_AA);
  cv::drawMarker(out, pt(c), {0, 255, 0}, cv::MARKER_CROSS, 12, 1);
  if (r.sun_px) {
    const int rad = std::max(6, static_cast<int>(std::lround(r.sun_radius_px * s)));
    cv::circle(out, pt(*r.sun_px), rad, {0, 128, 255}, 1, cv::LINE_AA);
  }
  for (const auto& cand : r.candidates) {
    const int rad = std::max(3, static_cast<int>(std::lround(cand.radius_px * s)));
    cv::circle(out, pt(cand.centre_px), rad, reject_colour(cand.reject), 1, cv::LINE_AA);
  }
  for (const auto& f : r.flares) {
    const int rad = std::max(5, static_cast<int>(std::lround(f.radius_px * s)) + 3);
    cv::circle(out, pt(f.centre_px), rad, {0, 0, 255}, 2, cv::LINE_AA);
  }
  std::string label = std::string(method_name(r.method)) + "  alpha " +
                      std::to_string(core::rad2deg(r.alpha_rad)).substr(0, 6) + " deg  it " +
                      std::to_string(r.iterations) + (r.converged ? " conv" : " not conv") +
                      "  flares " + std::to_string(r.flares.size());
  cv::putText(out, label, {10, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {0, 0, 0}, 3, cv::LINE_AA);
  cv::putText(out, label, {10, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {255, 255, 255}, 1, cv::LINE_AA);
  return out;
}

}  // namespace aotrack::flare
