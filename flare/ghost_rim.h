#pragma once
// A ghost's centre and radius measured from its rim (docs/flare.md step 7). The threshold's
// component of a ghost that straddles a change of background (the bright haze over the horizon
// raises the local mean over the ghost's upper part) is only part of the ghost, and its centroid
// lies tens of px from the ghost's centre. The rim, where the image drops outward from the
// ghost's level, is where it is whatever the background: rays from the component's centre look
// for the steepest outward drop, a circle is fitted to those drops (algebraic least squares, one
// pass of outlier rejection), and the rays are cast again from the circle's centre.
//
// Not thread-safe: keeps its buffers between calls. One per stage (camera).

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "flare/scratch_buffer.h"

namespace aotrack::flare {

struct RimFitParams {
  int rays = 48;                   // rays cast from the centre, evenly spaced
  double search_inner = 0.15;      // rim searched from this x the radius along each ray ...
  double search_outer = 2.5;       // ... to this x the radius (first pass)
  double min_drop = 4.0;           // grey levels from inside to outside across the edge
  double min_ray_fraction = 0.5;   // rays whose rim point the fit keeps, at least
  double max_gap_deg = 120.0;      // largest angular gap between kept rays
  double max_rms_fraction = 0.12;  // rms distance of the kept points to the circle / radius
};

struct RimFit {
  Eigen::Vector2d centre_px{0, 0};
  double radius_px = 0.0;
  double rms_px = 0.0;  // of the kept rim points about the circle
  int points = 0;       // rim points kept
};

class GhostRimFitter {
 public:
  // The circle of the ghost whose threshold component has centroid `centre_px` and radius
  // `radius_px` (2 sqrt(lambda_max)), or nothing when too few rays find a rim, the rim points
  // leave a large gap or lie far from one circle, or the circle does not contain the component's
  // centroid (then it is not the component's ghost).
  std::optional<RimFit> fit(const cv::Mat& grey, const Eigen::Vector2d& centre_px, double radius_px,
                            const RimFitParams& p = {});

 private:
  struct RimPoint {
    Eigen::Vector2d px;
    double angle = 0.0;
  };
  // One pass: rays from `from` searching [inner, outer] px; the circle through the kept points.
  std::optional<RimFit> pass(const Eigen::Vector2d& from, double inner, double outer,
                             double radius_px, const RimFitParams& p);

  ScratchBuffer patch_;  // the blurred neighbourhood, CV_32F
  ScratchBuffer blur_in_;
  cv::Point origin_{0, 0};  // image position of patch_'s (0, 0)
  double edge_half_px_ = 1.5;
  std::vector<RimPoint> points_;
  std::vector<double> residuals_;
  std::vector<double> drops_;  // along one ray
};

}  // namespace aotrack::flare
