#include "sim/render_terrain.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aotrack::sim {
namespace {

double gaussian_radius(double lat_rad) {
  const double s = std::sin(lat_rad);
  const double w2 = 1.0 - core::wgs84::kE2 * s * s;
  const double n = core::wgs84::kA / std::sqrt(w2);
  const double m = core::wgs84::kA * (1.0 - core::wgs84::kE2) / (w2 * std::sqrt(w2));
  return std::sqrt(m * n);
}

}  // namespace

RenderTerrain::RenderTerrain(const core::Geodetic& anchor, double flat_alt_m)
    : frame_(core::Geodetic{anchor.lat_rad, anchor.lon_rad, 0.0}),
      R_WE_(core::R_NE(anchor.lat_rad, anchor.lon_rad)),
      radius_(gaussian_radius(anchor.lat_rad)),
      flat_alt_(flat_alt_m),
      max_h_(flat_alt_m) {}

RenderTerrain RenderTerrain::flat(const core::Geodetic& anchor, double ground_alt_m) {
  return RenderTerrain(anchor, ground_alt_m);
}

RenderTerrain RenderTerrain::from_heights(const core::Geodetic& anchor, double spacing_m, int n,
                                          const HeightFunction& height, double fallback_alt_m) {
  RenderTerrain t(anchor, fallback_alt_m);
  t.half_ = n;
  t.size_ = 2 * n + 1;
  t.spacing_ = spacing_m;
  t.inv_spacing_ = 1.0 / spacing_m;
  t.nodes_.resize(static_cast<std::size_t>(t.size_) * t.size_);
  const double r = t.radius_;
  const Eigen::Vector3d c{0, 0, r};
  double hmax = -1e9;
  for (int j = 0; j < t.size_; ++j) {
    for (int i = 0; i < t.size_; ++i) {
      const double x = (i - n) * spacing_m;
      const double y = (j - n) * spacing_m;
      const Eigen::Vector3d p = c + r * Eigen::Vector3d(x, y, -r).normalized();
      const core::Geodetic g = t.frame_.geodetic_from_ned(p);
      const double h = height(g.lat_rad, g.lon_rad).value_or(fallback_alt_m);
      const Eigen::Vector3d q = t.frame_.ned_from_geodetic(core::Geodetic{g.lat_rad, g.lon_rad, h});
      const double hs = t.sphere_height(q);
      t.nodes_[static_cast<std::size_t>(j) * t.size_ + i] = static_cast<float>(hs);
      hmax = std::max(hmax, hs);
    }
  }
  t.max_h_ = std::max(hmax, fallback_alt_m);
  // Steepest slope between neighbouring nodes bounds the safe ray-marching step.
  double smax = 0.05;
  for (int j = 0; j + 1 < t.size_; ++j) {
    for (int i = 0; i + 1 < t.size_; ++i) {
      const double h0 = t.node(i, j);
      smax = std::max({smax, std::abs(t.node(i + 1, j) - h0) * t.inv_spacing_,
                       std::abs(t.node(i, j + 1) - h0) * t.inv_spacing_});
    }
  }
  t.max_slope_ = smax;
  t.build_max_levels();
  return t;
}

void RenderTerrain::build_max_levels() {
  // Cells of the block (bi, bj) use the nodes bi * cells .. (bi + 1) * cells (inclusive).
  const int cells_total = size_ - 1;
  for (const int cells : {64, 8}) {
    if (cells_total < 2 * cells) continue;
    MaxLevel lv;
    lv.cells = cells;
    lv.nb = (cells_total + cells - 1) / cells;
    lv.max.assign(static_cast<std::size_t>(lv.nb) * lv.nb, -1e9f);
    for (int bj = 0; bj < lv.nb; ++bj) {
      for (int bi = 0; bi < lv.nb; ++bi) {
        float m = -1e9f;
        for (int j = bj * cells; j <= std::min(size_ - 1, (bj + 1) * cells); ++j) {
          for (int i = bi * cells; i <= std::min(size_ - 1, (bi + 1) * cells); ++i) {
            m = std::max(m, nodes_[static_cast<std::size_t>(j) * size_ + i]);
          }
        }
        lv.max[static_cast<std::size_t>(bj) * lv.nb + bi] = m;
      }
    }
    // Slopes as for max_slope_ (between neighbouring nodes), per block, then over neighbours.
    std::vector<float> own(lv.max.size(), 0.05f);
    for (int j = 0; j + 1 < size_; ++j) {
      for (int i = 0; i + 1 < size_; ++i) {
        const double h0 = node(i, j);
        const auto s = static_cast<float>(
            std::max(std::abs(node(i + 1, j) - h0), std::abs(node(i, j + 1) - h0)) * inv_spacing_);
        const std::size_t b = static_cast<std::size_t>(std::min(j / cells, lv.nb - 1)) * lv.nb +
                              std::min(i / cells, lv.nb - 1);
        own[b] = std::max(own[b], s);
      }
    }
    lv.slope.assign(own.size(), 0.05f);
    for (int bj = 0; bj < lv.nb; ++bj) {
      for (int bi = 0; bi < lv.nb; ++bi) {
        float m = 0.05f;
        for (int nj = std::max(0, bj - 1); nj <= std::min(lv.nb - 1, bj + 1); ++nj) {
          for (int ni = std::max(0, bi - 1); ni <= std::min(lv.nb - 1, bi + 1); ++ni) {
            m = std::max(m, own[static_cast<std::size_t>(nj) * lv.nb + ni]);
          }
        }
        lv.slope[static_cast<std::size_t>(bj) * lv.nb + bi] = m;
      }
    }
    max_levels_.push_back(std::move(lv));
  }
}

std::optional<RenderTerrain::Cell> RenderTerrain::cell_at(const Eigen::Vector2d& xy) const {
  const double gx = xy.x() * inv_spacing_ + half_;
  const double gy = xy.y() * inv_spacing_ + half_;
  if (!(gx >= 0.0 && gy >= 0.0 && gx < size_ - 1 && gy < size_ - 1)) return std::nullopt;
  return Cell{static_cast<int>(gx), static_cast<int>(gy)};
}

double RenderTerrain::local_lipschitz_step(Cell cell, double clearance, double climb) const {
  if (max_levels_.empty()) return 0.0;
  const MaxLevel& lv = max_levels_.back();  // the finest
  const int bi = cell.i / lv.cells;
  const int bj = cell.j / lv.cells;
  const double slope = lv.slope[static_cast<std::size_t>(bj) * lv.nb + bi];
  // One block length in the map keeps the ray among the neighbours; a unit step in t moves
  // the map point by at most |d| R / (R - z) < 1.001 at the altitudes rendered.
  const double cap = 0.99 * lv.cells * spacing_;
  return std::min(cap, clearance / (slope + std::max(0.0, -climb)));
}

double RenderTerrain::block_step(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t,
                                 const Eigen::Vector3d& p, Cell cell, double hs,
                                 double climb) const {
  const double den = radius_ - p.z();
  for (const MaxLevel& lv : max_levels_) {
    const int bi = cell.i / lv.cells;
    const int bj = cell.j / lv.cells;
    const double above = hs - lv.max[static_cast<std::size_t>(bj) * lv.nb + bi];
    if (!(above > 0.0)) continue;  // try the finer level
    // Map coordinate m(t) = (o + t d).xy R / (R - o.z - t d.z): moving toward the block edge
    // in the direction of dm/dt, reached where m(t) = edge.
    double s = std::numeric_limits<double>::infinity();
    const double edges[2][2] = {
        {(bi * lv.cells - half_) * spacing_, ((bi + 1) * lv.cells - half_) * spacing_},
        {(bj * lv.cells - half_) * spacing_, ((bj + 1) * lv.cells - half_) * spacing_}};
    for (int a = 0; a < 2; ++a) {
      const double rate = d[a] * den + p[a] * d.z();  // sign of dm_a/dt
      if (rate == 0.0) continue;
      const double edge = edges[a][rate > 0 ? 1 : 0];
      // (o_a + t' d_a) R = edge (R - o_z - t' d_z)  =>  t'
      const double q = d[a] * radius_ + edge * d.z();
      if (q == 0.0) continue;
      const double t_edge = (edge * (radius_ - o.z()) - o[a] * radius_) / q;
      if (t_edge > t) s = std::min(s, t_edge - t);
    }
    if (climb < 0.0) s = std::min(s, above / -climb);
    if (std::isfinite(s) && s > 0.0) return s;
  }
  return 0.0;
}

double RenderTerrain::node(int i, int j) const {
  return nodes_[static_cast<std::size_t>(j) * size_ + i];
}

double RenderTerrain::sphere_height(const Eigen::Vector3d& p) const {
  const double dz = radius_ - p.z();
  return std::sqrt(p.x() * p.x() + p.y() * p.y() + dz * dz) - radius_;
}

Eigen::Vector2d RenderTerrain::map_xy(const Eigen::Vector3d& p) const {
  const double s = radius_ / std::max(1.0, radius_ - p.z());
  return {p.x() * s, p.y() * s};
}

double RenderTerrain::height_at(double x, double y) const {
  if (nodes_.empty()) return flat_alt_;
  const double gx = x * inv_spacing_ + half_;
  const double gy = y * inv_spacing_ + half_;
  if (!(gx >= 0.0 && gy >= 0.0 && gx < size_ - 1 && gy < size_ - 1)) return flat_alt_;
  const int i = static_cast<int>(gx);
  const int j = static_cast<int>(gy);
  const double u = gx - i;
  const double v = gy - j;
  const std::size_t k = static_cast<std::size_t>(j) * size_ + i;
  const double a = nodes_[k] + (nodes_[k + 1] - nodes_[k]) * u;
  const double b = nodes_[k + size_] + (nodes_[k + size_ + 1] - nodes_[k + size_]) * u;
  return a + (b - a) * v;
}

Eigen::Vector2d RenderTerrain::gradient_at(double x, double y) const {
  if (nodes_.empty()) return {0.0, 0.0};
  const double e = 0.5 * spacing_;
  return {(height_at(x + e, y) - height_at(x - e, y)) / (2 * e),
          (height_at(x, y + e) - height_at(x, y - e)) / (2 * e)};
}

std::optional<double> RenderTerrain::intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                               double t_min, double t_max) const {
  if (nodes_.empty()) {
    // |o + t d - C|^2 = (R + h)^2, nearest root >= t_min.
    const Eigen::Vector3d oc = o - Eigen::Vector3d(0, 0, radius_);
    const double rr = radius_ + flat_alt_;
    const double b = oc.dot(d);
    const double c = oc.squaredNorm() - rr * rr;
    const double disc = b * b - c;
    if (disc < 0) return std::nullopt;
    const double sq = std::sqrt(disc);
    double t = -b - sq;
    if (t < t_min) t = -b + sq;
    if (c < 0) return t_min;  // origin below ground
    if (t < t_min || t > t_max) return std::nullopt;
    return t;
  }
  // Conservative ray marching: the step never exceeds the distance over which terrain of the
  // steepest slope could rise to meet the ray; then bisection on the bracketing step.
  double t = t_min;
  double t_prev = t;
  const double min_step = 0.2 * spacing_;
  for (int it = 0; it < 4000 && t <= t_max; ++it) {
    const Eigen::Vector3d p = o + t * d;
    const double hs = sphere_height(p);
    const Eigen::Vector2d xy = map_xy(p);
    const double clearance = hs - height_at(xy.x(), xy.y());
    if (clearance < 0.0) {
      if (it == 0) return t;
      double lo = t_prev;
      double hi = t;
      for (int k = 0; k < 12; ++k) {
        const double mid = 0.5 * (lo + hi);
        const Eigen::Vector3d q = o + mid * d;
        const Eigen::Vector2d qxy = map_xy(q);
        if (sphere_height(q) - height_at(qxy.x(), qxy.y()) < 0.0) {
          hi = mid;
        } else {
          lo = mid;
        }
      }
      return hi;
    }
    // Rate at which the ray's height changes: the radial component of d.
    const Eigen::Vector3d radial = (p - Eigen::Vector3d(0, 0, radius_)).normalized();
    const double climb = d.dot(radial);  // dh/dt
    if (hs > max_h_ && climb >= 0.0) return std::nullopt;
    const double closing = max_slope_ + std::max(0.0, -climb);
    // Relative precision 0.3 % of the distance at least: below a pixel's footprint for a
    // 1 km DTM seen from a few km, and it bounds the step count over 200 km to a few hundred.
    double step = std::max(clearance / closing, std::max(min_step, 3e-3 * t));
    if (const auto cell = cell_at(xy)) {
      step = std::max({step, local_lipschitz_step(*cell, clearance, climb),
                       block_step(o, d, t, p, *cell, hs, climb) + 1e-3 * spacing_});
    }
    t_prev = t;
    t += step;
  }
  return std::nullopt;
}

}  // namespace aotrack::sim
