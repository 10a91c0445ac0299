#pragma once
// Image-only sky mask for frames without meta: the horizon from the image itself.
//
// On a copy downsampled by a power of two to 300-600 px width, a per-pixel "sky-likeness"
// F = brightness - 2 x local texture (|Laplacian|, smoothed) is split per column at the row
// that maximises mean(F above) - mean(F below) (one change point per column; sky above, ground
// below). Columns whose best split is weaker than min_step_dn, or is no step across h/10 rows
// on either side (a smooth gradient of the sky), have no horizon. Of the lines through pairs of
// split rows, the one most rows agree with (within max(2, 1 % of the height) small pixels) is
// refitted to them: if at least 60 % of the rows agree, the horizon is that line (sea, plains,
// a tilted camera; columns whose split went to sea glint or the sun's halo are its outliers),
// else the per-column rows smoothed by a median (mountains), none below the line when at least
// 30 % agree with it (the columns whose split went to glint). Sky is everything above the
// horizon minus margin_px. No horizon in most columns: the whole frame is treated as sky, and
// `method` says so.
// Weak: bright ground (snow, sea glint, haze) and dark sky break the brightness prior.
// Threading: a plain function; allocates its small working images per call. The pipeline uses
// it for frames without a pose (terrain/ places the horizon when there is one) and
// `aotrack detect` without meta.

#include <opencv2/core.hpp>
#include <string>

namespace aotrack::detectors {

struct HorizonEstimate {
  // "line", "columns above the line", "columns" or "none (no horizon found: all sky)"
  std::string method;
  double sky_fraction = 0.0;
  double slope = 0.0;        // of the line, rows per column (full resolution)
  double row_at_centre = 0.0;  // horizon row at the centre column [px]
  int columns_used = 0;
  double line_fraction = 0.0;  // of the columns used, those within tolerance of the line
};

// image: CV_8UC1. mask: CV_8UC1 of the image size, 255 = sky.
HorizonEstimate estimate_sky_mask(const cv::Mat& image, cv::Mat& mask, int margin_px = 8,
                                  double min_step_dn = 12.0);

}  // namespace aotrack::detectors
