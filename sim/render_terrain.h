#pragma once
// The terrain as the renderer sees it: a height field for fast ray casting with earth curvature.
//
// World frame W: NED at an anchor point on the ellipsoid (altitude 0). The earth is a sphere of
// the anchor's Gaussian radius R, centre C = (0, 0, R) in W. A point's "sphere height" is
// |p - C| - R. Map coordinates (x, y) [m] are the gnomonic projection onto the tangent plane at
// the anchor (x north, y east). Grid nodes store the sphere height of the true terrain point
// (computed through the ellipsoid), so a ray compared against them sees the terrain where an
// ellipsoidal model puts it, to well below a metre over the scenario area.
//
// Ray casting marches with steps that cannot miss the terrain: the largest of a Lipschitz step
// (clearance over the steepest slope, of the whole grid or of the blocks around the ray) and a
// max-map step (clearing a block's highest node until
// the ray leaves the block: a line maps to a line under the gnomonic projection, and the sphere
// height along a line lies above its tangent), then bisects the bracketing step.
//
// Threading: immutable after construction; all queries are thread-safe.

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <vector>

#include "core/geodesy.h"

namespace aotrack::sim {

// Terrain height above the ellipsoid [m] at a geodetic position; nullopt where unknown.
using HeightFunction = std::function<std::optional<double>(double lat_rad, double lon_rad)>;

class RenderTerrain {
 public:
  // Flat ground at a constant height above the ellipsoid: analytic ray-sphere intersection.
  static RenderTerrain flat(const core::Geodetic& anchor, double ground_alt_m);
  // A grid of (2 n + 1)^2 nodes at `spacing_m` around the anchor sampled from `height`; nodes it
  // does not know get `fallback_alt_m`.
  static RenderTerrain from_heights(const core::Geodetic& anchor, double spacing_m, int n,
                                    const HeightFunction& height, double fallback_alt_m);

  bool is_flat() const { return nodes_.empty(); }
  const core::LocalNed& frame() const { return frame_; }
  double radius_m() const { return radius_; }

  // W coordinates of an ECEF point and rotation of ECEF vectors into W.
  Eigen::Vector3d w_from_ecef(const Eigen::Vector3d& ecef) const {
    return frame_.ned_from_ecef(ecef);
  }
  const Eigen::Matrix3d& R_WE() const { return R_WE_; }

  double sphere_height(const Eigen::Vector3d& p_w) const;
  Eigen::Vector2d map_xy(const Eigen::Vector3d& p_w) const;
  // Terrain sphere height at map coordinates (bilinear), and its gradient [m/m].
  double height_at(double x, double y) const;
  Eigen::Vector2d gradient_at(double x, double y) const;
  double max_height() const { return max_h_; }

  // First intersection of the ray o + t d (d unit, W frame) with the terrain for t in
  // [t_min, t_max]; nullopt when it reaches the sky (or t_max).
  std::optional<double> intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min,
                                  double t_max) const;

 private:
  RenderTerrain(const core::Geodetic& anchor, double flat_alt_m);
  double node(int i, int j) const;

  core::LocalNed frame_;
  Eigen::Matrix3d R_WE_;
  double radius_ = 6371000.0;
  double flat_alt_ = 0.0;
  // Grid (empty = flat): nodes_[j * size_ + i], i along x (north), j along y (east).
  std::vector<float> nodes_;
  int size_ = 0;
  int half_ = 0;
  double spacing_ = 0.0;
  double inv_spacing_ = 0.0;
  double max_h_ = 0.0;
  double max_slope_ = 1.0;
  // Maximum heights over square blocks of grid cells (a two-level max map), for long safe steps
  // of rays above the terrain's local maximum: blocks of `cells` cells, nb per side.
  struct MaxLevel {
    int cells = 0;
    int nb = 0;
    std::vector<float> max;    // max[bj * nb + bi]
    std::vector<float> slope;  // steepest slope over the block and its 8 neighbours
  };
  std::vector<MaxLevel> max_levels_;  // coarse first
  void build_max_levels();
  // The grid cell (i, j) holding map coordinates xy; nullopt outside the grid.
  struct Cell {
    int i = 0, j = 0;
  };
  std::optional<Cell> cell_at(const Eigen::Vector2d& xy) const;
  // The Lipschitz step with the steepest slope near the ray's position in `cell` (the finest
  // level's block and its neighbours), capped so that the step stays among them.
  double local_lipschitz_step(Cell cell, double clearance, double climb) const;
  // The longest step from t (the ray at p = o + t d, in `cell`) that provably stays above the
  // terrain: inside the largest block whose maximum the ray clears, up to where it leaves the
  // block or descends to the maximum. 0 when no block helps.
  double block_step(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t,
                    const Eigen::Vector3d& p, Cell cell, double hs, double climb) const;
};

}  // namespace aotrack::sim
