#include "terrain/sky_mask.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <sstream>

namespace aotrack::terrain {

double fast_atan2(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  const double mx = std::max(ax, ay);
  if (mx == 0.0) return 0.0;
  const double t = std::min(ax, ay) / mx;  // in [0, 1]
  const double t2 = t * t;
  // Abramowitz & Stegun 4.4.49: |error| <= 1e-5 on [0, 1].
  double r =
      t * (0.9998660 + t2 * (-0.3302995 + t2 * (0.1801410 + t2 * (-0.0851330 + t2 * 0.0208351))));
  if (ay > ax) r = core::kPi / 2 - r;
  if (x < 0) r = core::kPi - r;
  return y < 0 ? -r : r;
}

std::string SkyMaskOptions::validate() const {
  std::ostringstream e;
  if (!(margin_rad >= 0) || margin_rad > core::deg2rad(30)) {
    e << "margin " << core::rad2deg(margin_rad) << " deg outside [0, 30]; ";
  }
  if (cell_px < 2 || cell_px > 256) e << "cell_px " << cell_px << " outside 2..256; ";
  if (!(max_interp_error_px > 0) || max_interp_error_px > 5) {
    e << "max_interp_error_px " << max_interp_error_px << " outside (0, 5]; ";
  }
  std::string s = e.str();
  if (s.size() >= 2) s.resize(s.size() - 2);
  return s;
}

core::Result<SkyMasker> SkyMasker::create(const core::CameraModel& camera,
                                          const SkyMaskOptions& options) {
  if (const std::string v = options.validate(); !v.empty()) return core::Error{"sky mask: " + v};
  if (const std::string v = camera.intrinsics().validate(); !v.empty()) {
    return core::Error{"sky mask: camera: " + v};
  }
  const int W = camera.intrinsics().width, H = camera.intrinsics().height;
  SkyMasker m;
  m.camera_ = camera;
  m.options_ = options;
  for (int cell = options.cell_px;; cell = std::max(2, cell / 2)) {
    m.cell_ = cell;
    m.us_.clear();
    m.vs_.clear();
    for (int u = 0; u < W - 1; u += cell) m.us_.push_back(u);
    m.us_.push_back(W - 1);
    for (int v = 0; v < H - 1; v += cell) m.vs_.push_back(v);
    m.vs_.push_back(H - 1);
    if (m.us_.size() < 2) m.us_.push_back(W - 1);  // 1-pixel-wide image: a degenerate cell
    if (m.vs_.size() < 2) m.vs_.push_back(H - 1);
    m.nx_ = static_cast<int>(m.us_.size());
    m.ny_ = static_cast<int>(m.vs_.size());
    const std::size_t n = static_cast<std::size_t>(m.nx_) * m.ny_;
    m.xy_.assign(n, Eigen::Vector2d::Zero());
    m.node_ok_.assign(n, 0);
    for (int j = 0; j < m.ny_; ++j) {
      for (int i = 0; i < m.nx_; ++i) {
        const auto ray = camera.pixel_to_ray(Eigen::Vector2d(m.us_[i], m.vs_[j]));
        const std::size_t k = static_cast<std::size_t>(j) * m.nx_ + i;
        if (ray && ray->z() > 1e-9) {
          m.xy_[k] = ray->head<2>() / ray->z();
          m.node_ok_[k] = 1;
        }
      }
    }
    // Interpolation error at cell centres, and the largest cell diagonal in angle.
    double err = 0.0, diag2 = 0.0;
    for (int j = 0; j + 1 < m.ny_; ++j) {
      for (int i = 0; i + 1 < m.nx_; ++i) {
        const std::size_t k = static_cast<std::size_t>(j) * m.nx_ + i;
        const std::size_t ks[4] = {k, k + 1, k + m.nx_, k + m.nx_ + 1};
        if (!(m.node_ok_[ks[0]] && m.node_ok_[ks[1]] && m.node_ok_[ks[2]] && m.node_ok_[ks[3]])) {
          continue;
        }
        const Eigen::Vector2d c =
            0.25 * (m.xy_[ks[0]] + m.xy_[ks[1]] + m.xy_[ks[2]] + m.xy_[ks[3]]);
        const core::Projection p = camera.project(Eigen::Vector3d(c.x(), c.y(), 1.0));
        const Eigen::Vector2d centre(0.5 * (m.us_[i] + m.us_[i + 1]),
                                     0.5 * (m.vs_[j] + m.vs_[j + 1]));
        if (!p.behind) err = std::max(err, (p.pixel - centre).norm());
        auto unit = [&](std::size_t q) {
          return Eigen::Vector3d(m.xy_[q].x(), m.xy_[q].y(), 1.0).normalized();
        };
        diag2 = std::max({diag2, (unit(ks[0]) - unit(ks[3])).squaredNorm(),
                          (unit(ks[1]) - unit(ks[2])).squaredNorm()});
      }
    }
    m.interp_error_px_ = err;
    m.cell_angle2_ = diag2;
    if (err <= options.max_interp_error_px || cell == 2) break;
  }
  return m;
}

SkyMaskStats SkyMasker::compute(const HorizonProfile& horizon, const Eigen::Matrix3d& R_BN,
                                cv::Mat& mask) {
  const int W = camera_.intrinsics().width, H = camera_.intrinsics().height;
  mask.create(H, W, CV_8UC1);
  SkyMaskStats st;
  st.from_ellipsoid = horizon.from_ellipsoid;
  for (const HorizonRay& r : horizon.rays) st.partial_rays += r.coverage != Coverage::kInside;

  const Eigen::Matrix3d R_NC = R_BN.transpose() * camera_.R_CB().transpose();
  const std::size_t n_nodes = xy_.size();
  ned_.resize(n_nodes);
  az_.resize(n_nodes);
  el_.resize(n_nodes);
  for (std::size_t k = 0; k < n_nodes; ++k) {
    const Eigen::Vector3d v = R_NC * Eigen::Vector3d(xy_[k].x(), xy_[k].y(), 1.0);
    ned_[k] = v;
    double az = fast_atan2(v.y(), v.x());
    if (az < 0) az += core::kTwoPi;
    az_[k] = az;
    el_[k] = fast_atan2(-v.z(), std::sqrt(v.x() * v.x() + v.y() * v.y()));
  }
  // Boundary per ray with one wrap-around element.
  const int n_rays = static_cast<int>(horizon.rays.size());
  std::vector<double>& b = boundary_;
  b.resize(static_cast<std::size_t>(n_rays) + 1);
  for (int i = 0; i < n_rays; ++i) b[i] = horizon.rays[i].boundary_rad;
  b[n_rays] = b[0];
  const double b_all_lo = *std::min_element(b.begin(), b.end());
  const double b_all_hi = *std::max_element(b.begin(), b.end());
  const double step = horizon.options.azimuth_step_rad;
  const double inv_step = 1.0 / step;
  const double margin = options_.margin_rad;

  auto classify = [&](const Eigen::Vector3d& v) -> std::uint8_t {
    double az = fast_atan2(v.y(), v.x());
    if (az < 0) az += core::kTwoPi;
    const double el = fast_atan2(-v.z(), std::sqrt(v.x() * v.x() + v.y() * v.y()));
    const double f = az * inv_step;
    int i = static_cast<int>(f);
    if (i >= n_rays) i = n_rays - 1;
    const double t = f - i;
    const double bb = b[i] + t * (b[i + 1] - b[i]);
    if (el > bb + margin) return kMaskSky;
    if (el < bb - margin) return kMaskTerrain;
    return kMaskMargin;
  };
  std::size_t counts[3] = {0, 0, 0};  // terrain, margin, sky
  auto count = [&](std::uint8_t label, std::size_t n) {
    counts[label == kMaskTerrain ? 0 : label == kMaskMargin ? 1 : 2] += n;
  };
  // A region whose corner directions have these azimuths/elevations: one label for all of it,
  // or kMixed. angle2: its squared angular diagonal (bounds the interior excess).
  constexpr int kMixed = -1;
  auto classify_region = [&](const double* az, const double* el, double angle2) -> int {
    const double a0 = az[0];
    double lo = 0, hi = 0, el_lo = el[0], el_hi = el[0];
    for (int c = 1; c < 4; ++c) {
      double d = az[c] - a0;  // both in [0, 2 pi): d in (-2 pi, 2 pi)
      if (d >= core::kPi) d -= core::kTwoPi;
      if (d < -core::kPi) d += core::kTwoPi;
      lo = std::min(lo, d);
      hi = std::max(hi, d);
      el_lo = std::min(el_lo, el[c]);
      el_hi = std::max(el_hi, el[c]);
    }
    const double tol = 1e-4 + 1.8 * angle2;
    // Wholly above or below the boundary at every azimuth: no azimuth needed (this settles
    // regions at the zenith and nadir, where the azimuth is ill-conditioned). Along a cell's
    // edges the elevation has no interior minimum above the horizontal nor interior maximum
    // below it, so the corners bound it on the side that matters.
    if (el_lo - tol > b_all_hi + margin) return kMaskSky;
    if (el_hi + tol < b_all_lo - margin) return kMaskTerrain;
    // Near the zenith or nadir azimuth is ill-conditioned: decide pixel by pixel.
    if (hi - lo >= core::kPi / 2 || std::max(std::abs(el_lo), std::abs(el_hi)) >= 1.3) {
      return kMixed;
    }
    // Boundary range over the rays bracketing [a0 + lo, a0 + hi] (linear interpolation between
    // rays stays inside their range).
    long r_lo = static_cast<long>(std::floor((a0 + lo) * inv_step));
    const long r_hi = static_cast<long>(std::ceil((a0 + hi) * inv_step));
    double b_lo = 1e9, b_hi = -1e9;
    long q = r_lo % n_rays;
    if (q < 0) q += n_rays;
    for (; r_lo <= r_hi; ++r_lo) {
      b_lo = std::min(b_lo, b[q]);
      b_hi = std::max(b_hi, b[q]);
      if (++q == n_rays) q = 0;
    }
    if (el_lo - tol > b_hi + margin) return kMaskSky;
    if (el_hi + tol < b_lo - margin) return kMaskTerrain;
    if (el_lo - tol > b_hi - margin && el_hi + tol < b_lo + margin) return kMaskMargin;
    return kMixed;
  };
  auto az_el = [&](const Eigen::Vector3d& v, double* az, double* el) {
    *az = fast_atan2(v.y(), v.x());
    if (*az < 0) *az += core::kTwoPi;
    *el = fast_atan2(-v.z(), std::sqrt(v.x() * v.x() + v.y() * v.y()));
  };
  auto fill = [&](int ua, int ub, int va, int vb, std::uint8_t label) {
    for (int v = va; v <= vb; ++v) std::memset(mask.ptr<std::uint8_t>(v) + ua, label, ub - ua + 1);
    count(label, static_cast<std::size_t>(ub - ua + 1) * (vb - va + 1));
  };
  // Inside one grid cell: rays interpolated bilinearly between the cell's corner rays (exact for
  // a pinhole). Blocks [ua, ub] x [va, vb] (inclusive) are classified from their corner rays
  // and split in four until uniform or at most 4 x 4, then done pixel by pixel.
  struct CellFrame {
    Eigen::Vector3d n00, n10, n01, n11;
    double u0, v0, inv_du, inv_dv;
    double angle2_per_px2;
  };
  auto ray_at = [](const CellFrame& c, double u, double v) {
    const double tx = (u - c.u0) * c.inv_du, ty = (v - c.v0) * c.inv_dv;
    return Eigen::Vector3d((1 - ty) * ((1 - tx) * c.n00 + tx * c.n10) +
                           ty * ((1 - tx) * c.n01 + tx * c.n11));
  };
  auto per_pixel = [&](const CellFrame& c, int ua, int ub, int va, int vb) {
    for (int v = va; v <= vb; ++v) {
      const Eigen::Vector3d left = ray_at(c, ua, v);
      const Eigen::Vector3d du = (ray_at(c, ua + 1, v) - left);
      std::uint8_t* row = mask.ptr<std::uint8_t>(v);
      Eigen::Vector3d ray = left;
      for (int u = ua; u <= ub; ++u, ray += du) {
        row[u] = classify(ray);
        count(row[u], 1);
      }
    }
    st.exact_pixels += static_cast<std::size_t>(ub - ua + 1) * (vb - va + 1);
  };
  std::function<void(const CellFrame&, int, int, int, int)> block;
  block = [&](const CellFrame& c, int ua, int ub, int va, int vb) {
    const int w = ub - ua + 1, h = vb - va + 1;
    if (w <= 4 && h <= 4) {
      per_pixel(c, ua, ub, va, vb);
      return;
    }
    double az[4], el[4];
    az_el(ray_at(c, ua, va), &az[0], &el[0]);
    az_el(ray_at(c, ub, va), &az[1], &el[1]);
    az_el(ray_at(c, ua, vb), &az[2], &el[2]);
    az_el(ray_at(c, ub, vb), &az[3], &el[3]);
    const double diag2 =
        static_cast<double>(w - 1) * (w - 1) + static_cast<double>(h - 1) * (h - 1);
    const int label = classify_region(az, el, c.angle2_per_px2 * diag2);
    if (label != kMixed) {
      fill(ua, ub, va, vb, static_cast<std::uint8_t>(label));
      return;
    }
    const int um = ua + w / 2 - 1, vm = va + h / 2 - 1;
    if (w > 1 && h > 1) {
      block(c, ua, um, va, vm);
      block(c, um + 1, ub, va, vm);
      block(c, ua, um, vm + 1, vb);
      block(c, um + 1, ub, vm + 1, vb);
    } else if (w > 1) {
      block(c, ua, um, va, vb);
      block(c, um + 1, ub, va, vb);
    } else {
      block(c, ua, ub, va, vm);
      block(c, ua, ub, vm + 1, vb);
    }
  };

  std::vector<int>& labels = cell_labels_;
  labels.resize(static_cast<std::size_t>(nx_));
  for (int j = 0; j + 1 < ny_; ++j) {
    const int v0 = vs_[j];
    const int v1 = (j + 2 == ny_) ? vs_[j + 1] : vs_[j + 1] - 1;  // inclusive
    // 1. Classify the row's cells from the node rays.
    for (int i = 0; i + 1 < nx_; ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * nx_ + i;
      const std::size_t ks[4] = {k, k + 1, k + nx_, k + nx_ + 1};
      if (!(node_ok_[ks[0]] && node_ok_[ks[1]] && node_ok_[ks[2]] && node_ok_[ks[3]])) {
        labels[i] = -2;  // outside the distortion model's valid range
        continue;
      }
      const double az[4] = {az_[ks[0]], az_[ks[1]], az_[ks[2]], az_[ks[3]]};
      const double el[4] = {el_[ks[0]], el_[ks[1]], el_[ks[2]], el_[ks[3]]};
      labels[i] = classify_region(az, el, cell_angle2_);
    }
    // 2. Uniform cells: one memset per run of equal labels per pixel row.
    for (int i = 0; i + 1 < nx_;) {
      if (labels[i] < 0) {
        ++i;
        continue;
      }
      int e = i;
      while (e + 2 < nx_ && labels[e + 1] == labels[i]) ++e;
      const int ua = us_[i];
      const int ub = (e + 2 == nx_) ? us_[e + 1] : us_[e + 1] - 1;
      fill(ua, ub, v0, v1, static_cast<std::uint8_t>(labels[i]));
      i = e + 1;
    }
    // 3. Mixed cells: subdivide.
    for (int i = 0; i + 1 < nx_; ++i) {
      if (labels[i] >= 0) continue;
      const int u0 = us_[i];
      const int u1 = (i + 2 == nx_) ? us_[i + 1] : us_[i + 1] - 1;
      const std::size_t k = static_cast<std::size_t>(j) * nx_ + i;
      if (labels[i] == -2) {
        // Exact per pixel; margin where the camera model gives no ray.
        for (int v = v0; v <= v1; ++v) {
          std::uint8_t* row = mask.ptr<std::uint8_t>(v);
          for (int u = u0; u <= u1; ++u) {
            const auto ray = camera_.pixel_to_ray(Eigen::Vector2d(u, v));
            row[u] = ray ? classify(R_NC * *ray) : kMaskMargin;
            count(row[u], 1);
          }
        }
        st.exact_pixels += static_cast<std::size_t>(u1 - u0 + 1) * (v1 - v0 + 1);
        continue;
      }
      CellFrame c{ned_[k],
                  ned_[k + 1],
                  ned_[k + nx_],
                  ned_[k + nx_ + 1],
                  static_cast<double>(u0),
                  static_cast<double>(v0),
                  1.0 / std::max(1, us_[i + 1] - u0),
                  1.0 / std::max(1, vs_[j + 1] - v0),
                  0.0};
      const double cell_px2 = static_cast<double>(us_[i + 1] - u0) * (us_[i + 1] - u0) +
                              static_cast<double>(vs_[j + 1] - v0) * (vs_[j + 1] - v0);
      c.angle2_per_px2 = cell_angle2_ / std::max(1.0, cell_px2);
      block(c, u0, u1, v0, v1);
    }
  }
  const double total = static_cast<double>(W) * H;
  st.terrain_fraction = counts[0] / total;
  st.margin_fraction = counts[1] / total;
  st.sky_fraction = counts[2] / total;
  return st;
}

}  // namespace aotrack::terrain
