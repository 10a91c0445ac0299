#include "terrain/transform_grid.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace aotrack::terrain::detail {

core::Result<TransformGrid> TransformGrid::build(const ExactTransform& exact, double lat0_deg,
                                                 double lat1_deg, double lon0_deg, double lon1_deg,
                                                 double tolerance_px, std::size_t max_nodes) {
  if (!(lat1_deg > lat0_deg) || !(lon1_deg > lon0_deg)) {
    return core::Error{"empty lat/lon extent for the transform table"};
  }
  int cells = 8;
  std::optional<TransformGrid> best;
  for (;;) {
    // Cells roughly square in ground distance: more cells across the longer side.
    const double mid_lat = 0.5 * (lat0_deg + lat1_deg) * M_PI / 180.0;
    const double w = (lon1_deg - lon0_deg) * std::max(0.05, std::cos(mid_lat));
    const double h = lat1_deg - lat0_deg;
    const int cx = std::max(2, static_cast<int>(std::ceil(cells * (w >= h ? 1.0 : w / h))));
    const int cy = std::max(2, static_cast<int>(std::ceil(cells * (h >= w ? 1.0 : h / w))));
    TransformGrid g;
    g.nx_ = cx + 1;
    g.ny_ = cy + 1;
    g.lat0_ = lat0_deg;
    g.lon0_ = lon0_deg;
    const double dlat = (lat1_deg - lat0_deg) / cy;
    const double dlon = (lon1_deg - lon0_deg) / cx;
    g.inv_dlat_ = 1.0 / dlat;
    g.inv_dlon_ = 1.0 / dlon;
    const std::size_t n = static_cast<std::size_t>(g.nx_) * g.ny_;
    std::vector<double> xs(n), ys(n);
    for (int j = 0; j < g.ny_; ++j) {
      for (int i = 0; i < g.nx_; ++i) {
        xs[j * g.nx_ + i] = lon0_deg + i * dlon;
        ys[j * g.nx_ + i] = lat0_deg + j * dlat;
      }
    }
    const std::vector<bool> ok = exact(xs, ys);
    g.nodes_.resize(n);
    std::size_t good = 0;
    for (std::size_t k = 0; k < n; ++k) {
      g.nodes_[k] = Node{xs[k], ys[k], ok[k] && std::isfinite(xs[k]) && std::isfinite(ys[k])};
      good += g.nodes_[k].ok;
    }
    if (good == 0) return core::Error{"no point of the extent could be transformed"};
    // Check points: each cell's centre and its left and bottom edge midpoints.
    std::vector<double> cxs, cys;
    cxs.reserve(3 * n);
    cys.reserve(3 * n);
    for (int j = 0; j < g.ny_ - 1; ++j) {
      for (int i = 0; i < g.nx_ - 1; ++i) {
        const double lon = lon0_deg + i * dlon;
        const double lat = lat0_deg + j * dlat;
        for (auto [a, b] : {std::pair{0.5, 0.5}, std::pair{0.5, 0.0}, std::pair{0.0, 0.5}}) {
          cxs.push_back(lon + a * dlon);
          cys.push_back(lat + b * dlat);
        }
      }
    }
    std::vector<double> ex = cxs, ey = cys;
    const std::vector<bool> cok = exact(ex, ey);
    double err = 0.0;
    for (std::size_t k = 0; k < cxs.size(); ++k) {
      if (!cok[k]) continue;
      const auto p = g.lookup(cys[k], cxs[k]);
      if (!p) continue;
      err = std::max(err, std::hypot(p->x - ex[k], p->y - ey[k]));
    }
    g.error_px_ = err;
    const std::size_t next_nodes = static_cast<std::size_t>(2 * cx + 1) * (2 * cy + 1);
    best = std::move(g);
    if (err <= tolerance_px || next_nodes > max_nodes) break;
    cells *= 2;
  }
  return std::move(*best);
}

}  // namespace aotrack::terrain::detail
