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

void render_flare_mask(const FlareMask& mask, cv::Mat& out) {
  out.create(mask.height, mask.width, CV_8UC1);
  out.setTo(0);
  for (const auto& d : mask.discs) {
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

core::FlareObservation FlareResult::observation() const {
  core::FlareObservation o;
  o.alpha_rad = alpha_rad;
  o.principal_point_px = principal_point_px;
  o.sun_px = sun_px;
  o.mask = mask;
  return o;
}

}  // namespace aotrack::flare
