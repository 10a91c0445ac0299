#pragma once
// Robust weighted fit of a line through a fixed point (the principal point) to a set of points:
// the refinement step of the paper's Fig. 7 (alpha_new from the candidates' centroids).
//
// The line through c with direction d minimises sum_i w_i rho(n . (p_i - c)), rho Huber's loss
// of scale delta, by iteratively reweighted least squares: each step is the largest-eigenvalue
// direction of the weighted scatter sum_i w_i h_i (p_i - c)(p_i - c)^T (no centring: the line
// is pinned at c). Points far from c steer the angle most, as they should.

#include <Eigen/Core>
#include <vector>

namespace aotrack::flare {

struct WeightedPoint {
  Eigen::Vector2d p{0, 0};  // [px]
  double weight = 1.0;      // > 0
};

struct LineFitResult {
  bool ok = false;         // false with fewer than two usable points or a degenerate scatter
  double alpha_rad = 0.0;  // [0, pi), README convention
  int iterations = 0;      // IRLS steps taken
  double rms_px = 0.0;     // weighted RMS perpendicular residual at the solution [px]
  int inliers = 0;         // points within delta of the line
};

// alpha_start seeds the Huber weights (the current estimate). delta_px > 0.
LineFitResult fit_line_through_point(const std::vector<WeightedPoint>& points,
                                     const Eigen::Vector2d& c, double alpha_start, double delta_px,
                                     int max_irls = 20);

}  // namespace aotrack::flare
