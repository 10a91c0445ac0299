#pragma once
// Image-only sky mask for frames without meta: the horizon from the image itself.
//
// On a copy downsampled to ~300 px width, a per-pixel "sky-likeness" F = brightness - 2 x local
// texture (|Laplacian|, smoothed) is split per column at the row that maximises
// mean(F above) - mean(F below) (one change point per column; sky above, ground below). Columns
// whose best split is weaker than min_step_dn have no horizon. A straight line is fitted to the
// split rows by least squares with three rounds of trimming (residuals beyond 2.5 robust
// sigmas): if it explains them (robust sigma <= 2 small pixels) the horizon is that line (sea,
// plains, a tilted camera), else the per-column rows smoothed by a median (mountains). Sky is
// everything above the horizon minus margin_px. No horizon in most columns: the whole frame is
// treated as sky, and `method` says so.
// Weak: bright ground (snow, sea glint, haze) and dark sky break the brightness prior.
// Threading: a plain function; allocates its small working images per call (a CLI helper, not
// a per-frame stage: the pipeline gets its sky mask from terrain/).

#include <opencv2/core.hpp>
#include <string>

namespace aotrack::detectors {

struct HorizonEstimate {
  std::string method;        // "line", "columns" or "none (no horizon found: all sky)"
  double sky_fraction = 0.0;
  double slope = 0.0;        // of the line, rows per column (full resolution)
  double row_at_centre = 0.0;  // horizon row at the centre column [px]
  int columns_used = 0;
};

// image: CV_8UC1. mask: CV_8UC1 of the image size, 255 = sky.
HorizonEstimate estimate_sky_mask(const cv::Mat& image, cv::Mat& mask, int margin_px = 8,
                                  double min_step_dn = 12.0);

}  // namespace aotrack::detectors
