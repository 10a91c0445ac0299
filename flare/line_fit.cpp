#include "flare/line_fit.h"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "core/angles.h"

namespace aotrack::flare {

namespace {

double residual(const Eigen::Vector2d& p, const Eigen::Vector2d& c, double alpha) {
  return std::sin(alpha) * (p.x() - c.x()) + std::cos(alpha) * (p.y() - c.y());
}

}  // namespace

LineFitResult fit_line_through_point(const std::vector<WeightedPoint>& points,
                                     const Eigen::Vector2d& c, double alpha_start, double delta_px,
                                     int max_irls) {
  LineFitResult r;
  r.alpha_rad = core::wrap_line_angle(alpha_start);
  int usable = 0;
  for (const auto& q : points) usable += (q.weight > 0 && (q.p - c).norm() > 1e-6) ? 1 : 0;
  if (usable < 2) return r;
  double alpha = r.alpha_rad;
  for (int it = 0; it < max_irls; ++it) {
    Eigen::Matrix2d m = Eigen::Matrix2d::Zero();
    for (const auto& q : points) {
      if (q.weight <= 0) continue;
      const Eigen::Vector2d d = q.p - c;
      const double e = std::abs(residual(q.p, c, alpha));
      const double h = e <= delta_px ? 1.0 : delta_px / e;
      m += q.weight * h * d * d.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(m);
    const Eigen::Vector2d ev = es.eigenvalues();
    if (!(ev(1) > 0) || ev(1) - ev(0) < 1e-9 * ev(1)) return r;  // isotropic: no direction
    const Eigen::Vector2d dir = es.eigenvectors().col(1);
    const double next = core::wrap_line_angle(std::atan2(-dir.y(), dir.x()));
    r.iterations = it + 1;
    const double change = core::line_angle_diff(next, alpha);
    alpha = next;
    if (change < 1e-7) break;
  }
  r.ok = true;
  r.alpha_rad = alpha;
  double sw = 0.0;
  double swe2 = 0.0;
  for (const auto& q : points) {
    if (q.weight <= 0) continue;
    const double e = residual(q.p, c, alpha);
    sw += q.weight;
    swe2 += q.weight * e * e;
    r.inliers += std::abs(e) <= delta_px ? 1 : 0;
  }
  r.rms_px = sw > 0 ? std::sqrt(swe2 / sw) : 0.0;
  return r;
}

}  // namespace aotrack::flare
