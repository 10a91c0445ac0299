#pragma once
// Strip-parallel grey-level morphology, bit-identical to cv::morphologyEx on the whole image.
//
// OpenCV runs erosion and dilation on one thread. Here the region is cut into row strips that
// run as TBB tasks (in the caller's task arena). A single erosion or dilation of a strip reads
// the rows around it from the parent image (OpenCV's ROI semantics); the compound operations
// (open, close, top-hats) first compute the inner operation on the strip grown by the kernel's
// half-height (halo rows) and half-width into a per-strip buffer, then the outer operation, and
// keep the inner rows. Every output pixel therefore sees exactly the input pixels and borders it
// sees in the serial call: the output is bit-identical, whatever the strip count or schedule.
//
// Only the pixels inside `region` are written; the others of `dst` are left as they are (dst is
// (re)allocated to the source size and type when it differs, and then zero-filled).
// Threading: one StripMorphology per concurrent caller (it owns the per-strip buffers, which
// are reused from call to call: no allocation in the steady state for a fixed geometry).

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <cstdint>
#include <vector>

#include "detectors/detector_params.h"

namespace aotrack::detectors {

class StripMorphology {
 public:
  // op: cv::MORPH_ERODE, MORPH_DILATE, MORPH_OPEN, MORPH_CLOSE, MORPH_TOPHAT or MORPH_BLACKHAT.
  // kernel: CV_8U, odd width and height, anchor at the centre. src: CV_8UC1.
  // strips: number of row strips (>= 1); 1 still runs through the strip code path.
  // region: the pixels to compute; clipped to the image. Default border as in morphologyEx.
  void apply(const cv::Mat& src, cv::Mat& dst, int op, const cv::Mat& kernel, int strips,
             const cv::Rect& region);
  void apply(const cv::Mat& src, cv::Mat& dst, int op, const cv::Mat& kernel, int strips) {
    apply(src, dst, op, kernel, strips, cv::Rect(0, 0, src.cols, src.rows));
  }
  // Point-target top-hats from a pair of line elements (op cv::MORPH_TOPHAT or
  // MORPH_BLACKHAT; `horizontal` is w x 1, `vertical` 1 x h):
  //   white = I - max(open_h(I), open_v(I)) = min(tophat_h, tophat_v)
  //   black = min(close_h(I), close_v(I)) - I = min(blackhat_h, blackhat_v)
  // An object narrower than both lines responds in both; a strip or an edge long in one
  // direction passes the line along it unchanged and gives no response. Bit-identical to
  // that composition of whole-image cv::morphologyEx calls.
  void apply_line_pair(const cv::Mat& src, cv::Mat& dst, int op, const cv::Mat& horizontal,
                       const cv::Mat& vertical, int strips, const cv::Rect& region);

 private:
  struct StripBuffers {
    cv::Mat inner;     // the inner operation on the strip with its halo (a pair: horizontal)
    cv::Mat outer;     // the outer operation on that
    cv::Mat inner_v;   // a pair's vertical line: the inner operation (its own size) ...
    cv::Mat second;    // ... and the outer one
    cv::Mat combined;  // the pair's minimum or maximum
    cv::Mat table;     // the vertical line's sparse table, and its spare level
    cv::Mat spare;
    std::vector<std::uint8_t> row_a;  // the horizontal line's row levels
    std::vector<std::uint8_t> row_b;
  };
  // dst (re)allocated to the source's size and type; the strip count for the region (0 when
  // it is empty), with a buffer for each strip.
  int prepare(const cv::Mat& src, cv::Mat& dst, const cv::Rect& region, int strips);
  std::vector<StripBuffers> buffers_;
};

// The OpenCV structuring element (CV_8U, anchor at the centre) of a parameter block.
cv::Mat make_structuring_element(const StructuringElement& element);

}  // namespace aotrack::detectors
