#pragma once
// The apparent extent of a detected object, for its range from a size prior
// (tracking/range_estimate.h): the largest side of the connected region around the detection's
// strongest pixel whose contrast to the local background is at least `noise_sigmas` times the
// local noise (and `fraction` of the peak). The detectors' boxes come from a higher threshold
// made for finding objects, not measuring them: they keep a small aircraft's dark fuselage and
// engine and lose its thin, faint wings, which set its span.

#include <opencv2/core.hpp>
#include <vector>

#include "core/detection.h"

namespace aotrack::detectors {

struct ExtentParams {
  double noise_sigmas = 3.0;     // the local noise (the background ring's MAD) times this
  double fraction = 0.1;         // of the peak contrast, at least
  double min_contrast_dn = 2.0;  // and at least this [DN]
  int margin_px = 8;             // the background ring's distance outside the detection's box [px]
  int max_side_px = 256;         // the region searched around the box, at most [px]
};

// extent_px of every detection (CV_8UC1 image); 0 where it cannot be measured (a box at the
// image's edge, no contrast).
void measure_extents(const cv::Mat& image, std::vector<core::Detection>& detections,
                     const ExtentParams& params = {});

}  // namespace aotrack::detectors
