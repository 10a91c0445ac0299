#include "tracking/range_estimate.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace aotrack::tracking {
namespace {

double seconds(core::UtcNs dt) { return static_cast<double>(dt) * 1e-9; }

}  // namespace

void prune_size_samples(std::deque<SizeSample>& samples, const RangeConfig& config) {
  if (samples.empty()) return;
  const core::UtcNs newest = samples.back().utc_ns;
  while (!samples.empty() && seconds(newest - samples.front().utc_ns) > config.window_s) {
    samples.pop_front();
  }
}

std::optional<RangeEstimate> estimate_range(const std::deque<SizeSample>& samples, core::UtcNs now,
                                            const RangeConfig& config) {
  // The inverse apparent size y = 1 / theta = range / span is linear in time for a target
  // closing at a constant speed: y(t) = c + d t, t in seconds before `now` (t <= 0). Weighted
  // least squares on y (sigma_y = sigma_theta / theta^2) gives range = span c and
  // tau = -c / d, the time until the range reaches zero.
  struct Point {
    double t, y, w;
  };
  std::vector<Point> pts;
  bool resolved = false;
  double newest_px = 0.0;  // the newest sample's size [px]
  for (const SizeSample& s : samples) {
    const double t = seconds(s.utc_ns - now);
    if (t > 0 || -t > config.window_s || s.sigma_rad <= 0 || s.theta_rad <= 0) continue;
    const double sigma_y = s.sigma_rad / (s.theta_rad * s.theta_rad);
    pts.push_back({t, 1.0 / s.theta_rad, 1.0 / (sigma_y * sigma_y)});
    const double px = s.theta_rad * config.size_noise_px / s.sigma_rad;
    resolved = resolved || px >= config.min_size_px;
    newest_px = px;
  }
  if (pts.empty() || !resolved) return std::nullopt;
  double sw = 0, st = 0, stt = 0, sy = 0, sty = 0;
  for (const Point& p : pts) {
    sw += p.w;
    st += p.w * p.t;
    stt += p.w * p.t * p.t;
    sy += p.w * p.y;
    sty += p.w * p.t * p.y;
  }
  const int n = static_cast<int>(pts.size());
  double c = sy / sw, d = 0.0, var_c = 1.0 / sw, var_d = 0.0;
  const double det = sw * stt - st * st;
  const bool fit = n >= config.min_samples && det > 1e-12 * sw * stt;
  if (fit) {
    c = (stt * sy - st * sty) / det;
    d = (sw * sty - st * sy) / det;
    // The nominal variances, inflated when the points scatter more than their noise says.
    double chi2 = 0.0;
    for (const Point& p : pts) {
      const double r = p.y - (c + d * p.t);
      chi2 += r * r * p.w;
    }
    const double scale = std::max(1.0, chi2 / std::max(1, n - 2));
    var_c = scale * stt / det;
    var_d = scale * sw / det;
  }
  if (!(c > 0)) return std::nullopt;
  RangeEstimate e;
  e.range_m = config.span_m * c;
  const double rel_c = std::sqrt(var_c) / c;
  e.range_sigma_m = e.range_m * std::hypot(config.span_sigma_rel, rel_c);
  // Closing significantly (ttc_min_significance sigma) and large enough that its whole span is
  // seen: independent of the real size.
  if (fit && newest_px >= config.ttc_min_size_px && d < 0 &&
      -d > config.ttc_min_significance * std::sqrt(var_d)) {
    const double tau = -c / d;
    if (tau <= config.max_ttc_s) {
      e.ttc_s = tau;
      // Beside the fit's own: the model's error (config.ttc_model_sigma_rel).
      const double stat = std::hypot(rel_c, std::sqrt(var_d) / -d);
      e.ttc_sigma_s = tau * std::hypot(stat, config.ttc_model_sigma_rel);
    }
  }
  return e;
}

}  // namespace aotrack::tracking
