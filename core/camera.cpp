#include "core/camera.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/angles.h"

namespace aotrack::core {

Intrinsics Intrinsics::from_hfov(int width, int height, double hfov_rad) {
  Intrinsics k;
  k.width = width;
  k.height = height;
  k.fx = k.fy = 0.5 * width / std::tan(0.5 * hfov_rad);
  k.cx = 0.5 * (width - 1);
  k.cy = 0.5 * (height - 1);
  return k;
}

std::string Intrinsics::validate() const {
  std::ostringstream e;
  if (width < kMinImageSide || width > kMaxImageSide) {
    e << "width " << width << " outside " << kMinImageSide << ".." << kMaxImageSide << "; ";
  }
  if (height < kMinImageSide || height > kMaxImageSide) {
    e << "height " << height << " outside " << kMinImageSide << ".." << kMaxImageSide << "; ";
  }
  if (!(fx > 0) || !std::isfinite(fx)) e << "fx " << fx << " must be positive; ";
  if (!(fy > 0) || !std::isfinite(fy)) e << "fy " << fy << " must be positive; ";
  if (!std::isfinite(cx) || cx < -0.5 * width || cx > 1.5 * width) {
    e << "cx " << cx << " outside [-w/2, 1.5 w]; ";
  }
  if (!std::isfinite(cy) || cy < -0.5 * height || cy > 1.5 * height) {
    e << "cy " << cy << " outside [-h/2, 1.5 h]; ";
  }
  const Distortion& d = distortion;
  for (double v : {d.k1, d.k2, d.p1, d.p2, d.k3}) {
    if (!std::isfinite(v)) {
      e << "distortion coefficient is not finite; ";
      break;
    }
  }
  std::string s = e.str();
  if (s.size() >= 2) s.resize(s.size() - 2);
  return s;
}

std::string check_image_size(int width, int height) {
  if (width >= kMinImageSide && width <= kMaxImageSide && height >= kMinImageSide &&
      height <= kMaxImageSide) {
    return {};
  }
  std::ostringstream e;
  e << "image is " << width << "x" << height << ": each side must be " << kMinImageSide << ".."
    << kMaxImageSide << " px";
  return e.str();
}

CameraModel::CameraModel(const Intrinsics& k, const Eigen::Matrix3d& R_CB) : k_(k), R_CB_(R_CB) {
  // Normalised radius of the farthest image corner (pinhole, ignoring distortion), with margin.
  double r2 = 0.0;
  for (double u : {-0.5, k.width - 0.5}) {
    for (double v : {-0.5, k.height - 0.5}) {
      const double x = (u - k.cx) / k.fx;
      const double y = (v - k.cy) / k.fy;
      r2 = std::max(r2, x * x + y * y);
    }
  }
  max_r_ = std::sqrt(r2);
}

Eigen::Matrix3d CameraModel::K() const {
  Eigen::Matrix3d K;
  K << k_.fx, 0, k_.cx, 0, k_.fy, k_.cy, 0, 0, 1;
  return K;
}

Eigen::Vector2d CameraModel::distort(const Eigen::Vector2d& p) const {
  const Distortion& d = k_.distortion;
  const double x = p.x();
  const double y = p.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
  return {x * radial + 2.0 * d.p1 * x * y + d.p2 * (r2 + 2.0 * x * x),
          y * radial + d.p1 * (r2 + 2.0 * y * y) + 2.0 * d.p2 * x * y};
}

std::optional<Eigen::Vector2d> CameraModel::undistort(const Eigen::Vector2d& target) const {
  const Distortion& d = k_.distortion;
  if (d.is_zero()) return target;
  Eigen::Vector2d p = target;
  for (int it = 0; it < 50; ++it) {
    const Eigen::Vector2d f = distort(p) - target;
    if (f.squaredNorm() < 1e-26) return p;
    // Analytic Jacobian of distort().
    const double x = p.x();
    const double y = p.y();
    const double r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
    const double dradial_dr2 = d.k1 + r2 * (2.0 * d.k2 + 3.0 * r2 * d.k3);
    Eigen::Matrix2d J;
    J(0, 0) = radial + 2.0 * x * x * dradial_dr2 + 2.0 * d.p1 * y + 6.0 * d.p2 * x;
    J(0, 1) = 2.0 * x * y * dradial_dr2 + 2.0 * d.p1 * x + 2.0 * d.p2 * y;
    J(1, 0) = 2.0 * x * y * dradial_dr2 + 2.0 * d.p1 * x + 2.0 * d.p2 * y;
    J(1, 1) = radial + 2.0 * y * y * dradial_dr2 + 6.0 * d.p1 * y + 2.0 * d.p2 * x;
    const double det = J.determinant();
    if (!(std::abs(det) > 1e-12)) return std::nullopt;
    p -= J.inverse() * f;
    if (!p.allFinite()) return std::nullopt;
  }
  if ((distort(p) - target).squaredNorm() < 1e-20) return p;
  return std::nullopt;
}

std::optional<Eigen::Vector3d> CameraModel::pixel_to_ray(const Eigen::Vector2d& uv) const {
  const Eigen::Vector2d xd{(uv.x() - k_.cx) / k_.fx, (uv.y() - k_.cy) / k_.fy};
  const auto xu = undistort(xd);
  if (!xu) return std::nullopt;
  return Eigen::Vector3d(xu->x(), xu->y(), 1.0).normalized();
}

Eigen::Vector2d CameraModel::project_pinhole(const Eigen::Vector3d& d) const {
  return {k_.fx * d.x() / d.z() + k_.cx, k_.fy * d.y() / d.z() + k_.cy};
}

Projection CameraModel::project(const Eigen::Vector3d& d) const {
  Projection p;
  if (!(d.z() > 0.0)) {
    p.behind = true;
    return p;
  }
  const Eigen::Vector2d xy{d.x() / d.z(), d.y() / d.z()};
  const Eigen::Vector2d xd = distort(xy);
  p.pixel = {k_.fx * xd.x() + k_.cx, k_.fy * xd.y() + k_.cy};
  // Beyond the calibrated field the polynomial can fold back into the image; only trust it
  // inside 1.2x the corner radius.
  const bool model_valid = xy.norm() <= 1.2 * max_r_;
  p.in_image = model_valid && p.pixel.x() >= -0.5 && p.pixel.x() < k_.width - 0.5 &&
               p.pixel.y() >= -0.5 && p.pixel.y() < k_.height - 0.5;
  return p;
}

double alpha_of_pixel(const Eigen::Vector2d& uv, double cx, double cy) {
  return wrap_line_angle(std::atan2(-(uv.y() - cy), uv.x() - cx));
}

double CameraModel::angle_outside_fov(const Eigen::Vector3d& d_cam) const {
  const Eigen::Vector3d s = d_cam.normalized();
  const double off_axis = std::acos(std::clamp(s.z(), -1.0, 1.0));
  // The azimuth about the axis, in normalised image coordinates (x / z, y / z), where the
  // border is expressed below.
  const double phi = std::atan2(s.y(), s.x());
  const double cphi = std::cos(phi);
  const double sphi = std::sin(phi);
  const double x0 = (-0.5 - k_.cx) / k_.fx;
  const double x1 = (k_.width - 0.5 - k_.cx) / k_.fx;
  const double y0 = (-0.5 - k_.cy) / k_.fy;
  const double y1 = (k_.height - 0.5 - k_.cy) / k_.fy;
  double re = 1e9;  // normalised radius of the border along phi
  if (cphi > 1e-9) re = std::min(re, x1 / cphi);
  if (cphi < -1e-9) re = std::min(re, x0 / cphi);
  if (sphi > 1e-9) re = std::min(re, y1 / sphi);
  if (sphi < -1e-9) re = std::min(re, y0 / sphi);
  return off_axis - std::atan(std::max(re, 1e-6));
}

FlareLine CameraModel::flare_line(const Eigen::Vector3d& d) const {
  FlareLine line;
  line.behind = !(d.z() > 0.0);
  double du = 0.0;
  double dv = 0.0;
  const bool use_distorted =
      !line.behind && std::hypot(d.x() / d.z(), d.y() / d.z()) <= 1.2 * max_r_;
  if (use_distorted) {
    const Projection p = project(d);
    du = p.pixel.x() - k_.cx;
    dv = p.pixel.y() - k_.cy;
  } else {
    // Direction components in the image plane, scaled to pixels. For a source behind the
    // camera these point to where the source is "toward", not where a pinhole would map it.
    du = k_.fx * d.x();
    dv = k_.fy * d.y();
  }
  if (std::hypot(du, dv) < 1e-9) {
    line.side = LineSide::kCentre;
    line.alpha_rad = 0.0;
    return line;
  }
  const double a = std::atan2(-dv, du);
  line.alpha_rad = wrap_line_angle(a);
  // Positive side: along (cos alpha, -sin alpha) in pixel coordinates.
  const double along = du * std::cos(line.alpha_rad) - dv * std::sin(line.alpha_rad);
  line.side = along >= 0 ? LineSide::kPositive : LineSide::kNegative;
  return line;
}

}  // namespace aotrack::core
