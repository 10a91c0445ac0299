#include "flare/ghost_rim.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/angles.h"

namespace aotrack::flare {
namespace {

// Bilinear sample of a CV_32F image; nothing outside [0, cols - 1] x [0, rows - 1].
std::optional<float> sample(const cv::Mat& img, double x, double y) {
  if (!(x >= 0.0 && y >= 0.0 && x <= img.cols - 1.0 && y <= img.rows - 1.0)) return std::nullopt;
  const int x0 = std::min(static_cast<int>(x), img.cols - 2);
  const int y0 = std::min(static_cast<int>(y), img.rows - 2);
  const auto fx = static_cast<float>(x - x0);
  const auto fy = static_cast<float>(y - y0);
  const float* r0 = img.ptr<float>(y0);
  const float* r1 = img.ptr<float>(y0 + 1);
  const float top = r0[x0] + fx * (r0[x0 + 1] - r0[x0]);
  const float bottom = r1[x0] + fx * (r1[x0 + 1] - r1[x0]);
  return top + fy * (bottom - top);
}

struct Circle {
  Eigen::Vector2d centre{0, 0};
  double radius = 0.0;
};

// Algebraic (Kasa) fit: least squares of x^2 + y^2 + D x + E y + F over the points, about
// their mean for conditioning.
template <typename Points>
std::optional<Circle> fit_circle(const Points& pts) {
  if (pts.size() < 3) return std::nullopt;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& q : pts) mean += q.px;
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const auto& q : pts) {
    const Eigen::Vector2d d = q.px - mean;
    const Eigen::Vector3d row(d.x(), d.y(), 1.0);
    a += row * row.transpose();
    b -= row * d.squaredNorm();
  }
  const Eigen::Vector3d s = a.ldlt().solve(b);
  if (!s.allFinite()) return std::nullopt;
  Circle c;
  c.centre = mean + Eigen::Vector2d(-0.5 * s.x(), -0.5 * s.y());
  const double r2 = 0.25 * (s.x() * s.x() + s.y() * s.y()) - s.z();
  if (!(r2 > 0.0)) return std::nullopt;
  c.radius = std::sqrt(r2);
  return c;
}

double median_of(std::vector<double>& v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

std::optional<RimFit> GhostRimFitter::fit(const cv::Mat& grey, const Eigen::Vector2d& centre_px,
                                          double radius_px, const RimFitParams& p) {
  if (grey.empty() || grey.type() != CV_8UC1 || !(radius_px > 1.0) || p.rays < 8) {
    return std::nullopt;
  }
  // The neighbourhood the first pass searches, blurred a little (noise, the aperture's corners).
  const double sigma = std::max(1.0, 0.04 * radius_px);
  edge_half_px_ = std::max(1.5, 0.06 * radius_px);
  const int half =
      static_cast<int>(std::ceil(p.search_outer * radius_px + 2.0 * edge_half_px_ + 3.0 * sigma));
  const cv::Rect box =
      cv::Rect(static_cast<int>(std::lround(centre_px.x())) - half,
               static_cast<int>(std::lround(centre_px.y())) - half, 2 * half + 1, 2 * half + 1) &
      cv::Rect(0, 0, grey.cols, grey.rows);
  if (box.width < 8 || box.height < 8) return std::nullopt;
  origin_ = box.tl();
  cv::Mat& in = blur_in_.view(box.height, box.width, CV_32FC1);
  grey(box).convertTo(in, CV_32F);
  cv::Mat& out = patch_.view(box.height, box.width, CV_32FC1);
  cv::GaussianBlur(in, out, cv::Size(0, 0), sigma, sigma,
                   cv::BORDER_REPLICATE | cv::BORDER_ISOLATED);

  const auto first = pass(centre_px, std::max(2.0, p.search_inner * radius_px),
                          p.search_outer * radius_px, radius_px, p);
  if (!first) return std::nullopt;
  // From the circle's centre the rim lies near its radius along every ray.
  auto second =
      pass(first->centre_px, 0.5 * first->radius_px, 1.5 * first->radius_px, radius_px, p);
  if (!second) return std::nullopt;
  // The component is a part of its ghost: the circle holds its centroid, and the component's
  // extent along its major axis (2 sqrt(lambda_max) = R for a whole disc or one cut along a
  // chord) is not much more than the circle's.
  if ((second->centre_px - centre_px).norm() > second->radius_px) return std::nullopt;
  if (second->radius_px < 0.7 * radius_px) return std::nullopt;
  return second;
}

std::optional<RimFit> GhostRimFitter::pass(const Eigen::Vector2d& from, double inner, double outer,
                                           double radius_px, const RimFitParams& p) {
  const cv::Mat& img = patch_.view();
  const Eigen::Vector2d o = from - Eigen::Vector2d(origin_.x, origin_.y);
  const double h = edge_half_px_;
  points_.clear();
  for (int i = 0; i < p.rays; ++i) {
    const double angle = 2.0 * core::kPi * i / p.rays;
    const Eigen::Vector2d dir(std::cos(angle), std::sin(angle));
    // The steepest outward drop: the largest I(t - h) - I(t + h) for t in [inner, outer],
    // sampled every pixel.
    drops_.clear();
    for (double t = inner; t <= outer; t += 1.0) {
      const Eigen::Vector2d a = o + (t - h) * dir;
      const Eigen::Vector2d b = o + (t + h) * dir;
      const auto va = sample(img, a.x(), a.y());
      const auto vb = sample(img, b.x(), b.y());
      if (!va || !vb) break;
      drops_.push_back(static_cast<double>(*va) - static_cast<double>(*vb));
    }
    if (drops_.empty()) continue;
    const auto k =
        static_cast<std::size_t>(std::max_element(drops_.begin(), drops_.end()) - drops_.begin());
    const double best = drops_[k];
    if (best < p.min_drop) continue;
    // Sub-pixel: the vertex of the parabola through the peak and its neighbours.
    double shift = 0.0;
    if (k > 0 && k + 1 < drops_.size()) {
      const double den = drops_[k - 1] - 2.0 * best + drops_[k + 1];
      if (den < -1e-9) shift = std::clamp(0.5 * (drops_[k - 1] - drops_[k + 1]) / den, -0.5, 0.5);
    }
    const double best_t = inner + static_cast<double>(k);
    points_.push_back({from + (best_t + shift) * dir, angle});
  }
  const auto needed = static_cast<std::size_t>(std::ceil(p.min_ray_fraction * p.rays));
  if (points_.size() < std::max<std::size_t>(needed, 3)) return std::nullopt;
  auto c = fit_circle(points_);
  if (!c) return std::nullopt;
  // One pass of outlier rejection: a ray whose steepest drop is a texture edge beyond the rim.
  residuals_.clear();
  for (const auto& q : points_) {
    residuals_.push_back(std::abs((q.px - c->centre).norm() - c->radius));
  }
  // The median absolute residual as the scale (1.4826 x it: a Gaussian's sigma).
  const double scale = 1.4826 * median_of(residuals_);
  const double keep = std::max({1.5, 3.0 * scale, 0.02 * radius_px});
  const Circle first = *c;
  points_.erase(std::remove_if(points_.begin(), points_.end(),
                               [&first, keep](const RimPoint& q) {
                                 return std::abs((q.px - first.centre).norm() - first.radius) >
                                        keep;
                               }),
                points_.end());
  if (points_.size() < std::max<std::size_t>(needed, 3)) return std::nullopt;
  c = fit_circle(points_);
  if (!c) return std::nullopt;
  // Coverage: the largest angular gap between kept rays.
  double gap = 0.0;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const double next =
        i + 1 < points_.size() ? points_[i + 1].angle : points_.front().angle + 2.0 * core::kPi;
    gap = std::max(gap, next - points_[i].angle);
  }
  if (gap > core::deg2rad(p.max_gap_deg)) return std::nullopt;
  double ss = 0.0;
  for (const auto& q : points_) {
    const double r = (q.px - c->centre).norm() - c->radius;
    ss += r * r;
  }
  RimFit f;
  f.centre_px = c->centre;
  f.radius_px = c->radius;
  f.points = static_cast<int>(points_.size());
  f.rms_px = std::sqrt(ss / static_cast<double>(points_.size()));
  if (f.rms_px > p.max_rms_fraction * f.radius_px) return std::nullopt;
  return f;
}

}  // namespace aotrack::flare
