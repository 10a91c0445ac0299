#include "detectors/strip_morphology.h"

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>

namespace aotrack::detectors {
namespace {

bool is_compound(int op) {
  return op == cv::MORPH_OPEN || op == cv::MORPH_CLOSE || op == cv::MORPH_TOPHAT ||
         op == cv::MORPH_BLACKHAT;
}
// Opening (and the white top-hat) erodes first; closing (and the black top-hat) dilates first.
int inner_op(int op) {
  return (op == cv::MORPH_OPEN || op == cv::MORPH_TOPHAT) ? cv::MORPH_ERODE : cv::MORPH_DILATE;
}
int outer_op(int op) {
  return inner_op(op) == cv::MORPH_ERODE ? cv::MORPH_DILATE : cv::MORPH_ERODE;
}
// Default border of cv::morphologyEx (values outside the image never win). A source that is a
// ROI is read around it from its parent, as in OpenCV.
void basic(int op, const cv::Mat& src, cv::Mat& dst, const cv::Mat& kernel) {
  if (op == cv::MORPH_ERODE) {
    cv::erode(src, dst, kernel);
  } else {
    cv::dilate(src, dst, kernel);
  }
}

}  // namespace

cv::Mat make_structuring_element(const StructuringElement& e) {
  int shape = cv::MORPH_RECT;
  if (e.shape == ElementShape::kEllipse) shape = cv::MORPH_ELLIPSE;
  if (e.shape == ElementShape::kCross) shape = cv::MORPH_CROSS;
  return cv::getStructuringElement(shape, cv::Size(e.width_px, e.height_px));
}

void StripMorphology::apply(const cv::Mat& src, cv::Mat& dst, int op, const cv::Mat& kernel,
                            int strips, const cv::Rect& region_in) {
  const cv::Rect image(0, 0, src.cols, src.rows);
  const cv::Rect region = region_in & image;
  if (dst.size() != src.size() || dst.type() != src.type()) {
    dst.create(src.size(), src.type());
    dst.setTo(0);
  }
  if (region.empty()) return;
  const int n = std::clamp(strips, 1, region.height);
  if (static_cast<int>(buffers_.size()) < n) buffers_.resize(static_cast<std::size_t>(n));
  const int hx = kernel.cols / 2;
  const int hy = kernel.rows / 2;

  oneapi::tbb::parallel_for(0, n, [&](int i) {
    const int a = region.y + static_cast<int>(static_cast<long long>(region.height) * i / n);
    const int b = region.y + static_cast<int>(static_cast<long long>(region.height) * (i + 1) / n);
    const cv::Rect out(region.x, a, region.width, b - a);
    cv::Mat d = dst(out);
    if (!is_compound(op)) {
      basic(op, src(out), d, kernel);
      return;
    }
    // The inner operation on the strip grown by the halo: its rows and columns next to the
    // strip are exactly those of the whole-image inner result, because the grown ROI is read
    // with its surroundings. The outer operation then runs on that standalone buffer; only its
    // halo pixels see the buffer's edge, and they are dropped.
    const cv::Rect grown =
        cv::Rect(out.x - hx, out.y - hy, out.width + 2 * hx, out.height + 2 * hy) & image;
    StripBuffers& buf = buffers_[static_cast<std::size_t>(i)];
    basic(inner_op(op), src(grown), buf.inner, kernel);
    basic(outer_op(op), buf.inner, buf.outer, kernel);
    const cv::Mat kept = buf.outer(cv::Rect(out.x - grown.x, out.y - grown.y, out.width,
                                            out.height));
    if (op == cv::MORPH_TOPHAT) {
      cv::subtract(src(out), kept, d);
    } else if (op == cv::MORPH_BLACKHAT) {
      cv::subtract(kept, src(out), d);
    } else {
      kept.copyTo(d);
    }
  });
}

}  // namespace aotrack::detectors
