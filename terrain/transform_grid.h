#pragma once
// A tabulated map from WGS84 (lat, lon) to a raster's fractional pixel coordinates: PROJ's exact
// transformation evaluated once on a regular lat/lon grid, bilinearly interpolated afterwards.
// It makes queries cheap and lock-free (no PROJ object is touched after construction).
// Internal to terrain/.

#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

#include "core/result.h"

namespace aotrack::terrain::detail {

// Exact transform of n points in place: in lon/lat degrees (x = lon, y = lat), out pixel x/y.
// Returns per-point success.
using ExactTransform =
    std::function<std::vector<bool>(std::vector<double>& x, std::vector<double>& y)>;

class TransformGrid {
 public:
  struct Pixel {
    double x = 0;
    double y = 0;
  };

  // Tabulates over [lat0, lat1] x [lon0, lon1] (degrees, lon1 may exceed 180 for sources over
  // the antimeridian), refining from 8 cells until the interpolation error at every cell centre
  // and edge midpoint is <= tolerance_px, or until max_nodes is reached.
  static core::Result<TransformGrid> build(const ExactTransform& exact, double lat0_deg,
                                           double lat1_deg, double lon0_deg, double lon1_deg,
                                           double tolerance_px, std::size_t max_nodes);

  // Interpolated pixel of (lat, lon) in degrees, lon already unwrapped into [lon0, lon0 + 360).
  // nullopt outside the table or where a node could not be transformed.
  std::optional<Pixel> lookup(double lat_deg, double lon_deg) const {
    const double fy = (lat_deg - lat0_) * inv_dlat_;
    const double fx = (lon_deg - lon0_) * inv_dlon_;
    if (!(fy >= 0.0 && fx >= 0.0 && fy <= ny_ - 1 && fx <= nx_ - 1)) return std::nullopt;
    int j = static_cast<int>(fy);
    int i = static_cast<int>(fx);
    if (j > ny_ - 2) j = ny_ - 2;
    if (i > nx_ - 2) i = nx_ - 2;
    const double ty = fy - j;
    const double tx = fx - i;
    const std::size_t k = static_cast<std::size_t>(j) * nx_ + i;
    const Node& a = nodes_[k];
    const Node& b = nodes_[k + 1];
    const Node& c = nodes_[k + nx_];
    const Node& d = nodes_[k + nx_ + 1];
    if (!(a.ok && b.ok && c.ok && d.ok)) return std::nullopt;
    const double w00 = (1 - tx) * (1 - ty), w10 = tx * (1 - ty), w01 = (1 - tx) * ty, w11 = tx * ty;
    return Pixel{w00 * a.x + w10 * b.x + w01 * c.x + w11 * d.x,
                 w00 * a.y + w10 * b.y + w01 * c.y + w11 * d.y};
  }

  double achieved_error_px() const { return error_px_; }
  int nodes_x() const { return nx_; }
  int nodes_y() const { return ny_; }

 private:
  struct Node {
    double x = 0;
    double y = 0;
    bool ok = false;
  };
  double lat0_ = 0, lon0_ = 0, inv_dlat_ = 1, inv_dlon_ = 1;
  int nx_ = 0, ny_ = 0;
  std::vector<Node> nodes_;
  double error_px_ = 0;
};

}  // namespace aotrack::terrain::detail
