#include "flare/flare_result.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>

namespace aotrack::flare {

std::string_view method_name(FlareMethod m) {
  switch (m) {
    case FlareMethod::kSun:
      return "sun";
    case FlareMethod::kSunInFrame:
      return "sun_in_frame";
    case FlareMethod::kImage:
      break;
  }
  return "image";
}

std::string_view reject_name(RejectReason r) {
  switch (r) {
    case RejectReason::kNone:
      return "none";
    case RejectReason::kTooSmall:
      return "too_small";
    case RejectReason::kBlooming:
      return "blooming";
    case RejectReason::kSunDisk:
      return "sun_disk";
    case RejectReason::kElongated:
      return "elongated";
    case RejectReason::kClutter:
      return "clutter";
    case RejectReason::kOffLine:
      break;
  }
  return "off_line";
}

bool FlareMask::contains(const Eigen::Vector2d& uv) const { return touches(uv, 0.0); }

bool FlareMask::touches(const Eigen::Vector2d& uv, double radius_px) const {
  for (const auto& d : discs) {
    const double r = d.radius_px + std::max(radius_px, 0.0);
    if ((uv - d.centre_px).squaredNorm() <= r * r) return true;
  }
  return false;
}

void FlareMask::render(cv::Mat& out) const {
  out.create(height, width, CV_8UC1);
  out.setTo(0);
  for (const auto& d : discs) {
    // cv::circle with a shift of 4 fractional bits keeps sub-pixel centres.
    constexpr int kShift = 4;
    constexpr double kScale = 1 << kShift;
    cv::circle(out,
               cv::Point(static_cast<int>(std::lround(d.centre_px.x() * kScale)),
                         static_cast<int>(std::lround(d.centre_px.y() * kScale))),
               static_cast<int>(std::lround(d.radius_px * kScale)), cv::Scalar(255), cv::FILLED,
               cv::LINE_8, kShift);
  }
}

}  // namespace aotrack::flare
