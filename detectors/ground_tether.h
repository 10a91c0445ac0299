#pragma once
// Whether a detection is the top of something standing on the ground: a mast, a pole, a tree
// or an antenna whose thin body joins it to the ground below. Above the horizon such a top is a
// compact blob against the sky, as an aircraft is; what tells them apart is the body under it.
//
// From the detection's box down to the ground (the first row the sky mask leaves), each row is
// tested for a pixel in the detection's column band (its centroid +- max(2, box width / 2))
// that differs from the sky beside it (the mean of the columns 6-12 px outside the band on both
// sides) by at least min_step_dn, of either sign. The detection is tethered when the ground is
// at most max_drop_px below the box and at least min_fraction of those rows hold such a pixel.
// Where no ground lies below the detection (the sky mask has none there, or there is no mask)
// nothing is tethered.
//
// Threading: a plain function of its arguments.

#include <opencv2/core.hpp>

#include "core/detection.h"

namespace aotrack::detectors {

struct TetherParams {
  double min_step_dn = 6.0;
  double min_fraction = 0.85;
  int max_drop_px = 400;
};

// image: CV_8UC1; sky: CV_8UC1 of its size, non-zero = sky (empty: no ground known).
bool tethered_to_ground(const cv::Mat& image, const cv::Mat& sky, const core::Detection& d,
                        const TetherParams& p);

}  // namespace aotrack::detectors
