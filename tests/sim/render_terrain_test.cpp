// RenderTerrain's ray casting (the safe steps: global and local Lipschitz, two-level max map)
// against a brute-force march in 5 m steps, on a synthetic height field with broad hills, a
// steep narrow ridge and a single-node spike: the same rays hit, at the same place. The march
// never steps less than max(0.2 spacing, 0.3 % of the distance) (sub-pixel at the distances
// rendered), so a ray that only grazes the terrain for less than that may pass; any longer
// passage below the terrain must be found.
#include "sim/render_terrain.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace aotrack::sim {
namespace {

struct BruteHit {
  double t = 0.0;       // first point below the terrain
  double length = 0.0;  // how long the ray stays below it from there
};

// Brute force: the first t (5 m resolution, then bisection) where the ray is below the terrain.
std::optional<BruteHit> brute_force(const RenderTerrain& t, const Eigen::Vector3d& o,
                                    const Eigen::Vector3d& d, double t_max) {
  auto below = [&](double s) {
    const Eigen::Vector3d p = o + s * d;
    const Eigen::Vector2d xy = t.map_xy(p);
    return t.sphere_height(p) < t.height_at(xy.x(), xy.y());
  };
  double prev = 0.0;
  for (double s = 0.0; s <= t_max; s += 5.0) {
    if (below(s)) {
      double lo = prev, hi = s;
      for (int k = 0; k < 30; ++k) {
        const double mid = 0.5 * (lo + hi);
        (below(mid) ? hi : lo) = mid;
      }
      double end = s;
      while (end <= t_max && below(end)) end += 5.0;
      return BruteHit{hi, end - hi};
    }
    prev = s;
  }
  return std::nullopt;
}

TEST(RenderTerrain, RayCastingFindsTheSameHitsAsABruteForceMarch) {
  const core::Geodetic anchor = core::Geodetic::from_deg(46.5, 8.0, 0.0);
  const core::LocalNed ned(anchor);
  // Heights by distance from the anchor: hills, a 2 km high ridge 300 m wide at 12 km north,
  // a spike of 1500 m at one node 20 km east; 100 m spacing over +-30 km.
  const double spacing = 100.0;
  const int n = 300;
  const auto height = [&](double lat, double lon) -> std::optional<double> {
    const Eigen::Vector3d p = ned.ned_from_geodetic(core::Geodetic{lat, lon, 0.0});
    const double x = p.x(), y = p.y();
    double h = 600.0 + 300.0 * std::sin(x / 4000.0) * std::cos(y / 5500.0);
    h += 2000.0 * std::exp(-std::pow((x - 12000.0) / 150.0, 2));
    if (std::abs(x) < 50.0 && std::abs(y - 20000.0) < 50.0) h += 1500.0;
    return h;
  };
  const RenderTerrain t = RenderTerrain::from_heights(anchor, spacing, n, height, 400.0);

  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> az(-M_PI, M_PI);
  std::uniform_real_distribution<double> el(-0.25, 0.05);
  std::uniform_real_distribution<double> alt(1200.0, 2600.0);
  int hits = 0, agree = 0, rays = 0, grazing = 0;
  for (int k = 0; k < 400; ++k) {
    const Eigen::Vector3d o = ned.ned_from_geodetic(core::Geodetic::from_deg(46.5, 8.0, alt(rng)));
    const double a = az(rng), e = el(rng);
    const Eigen::Vector3d d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), -std::sin(e));
    const double t_max = 40000.0;
    const auto fast = t.intersect(o, d, 0.0, t_max);
    const auto ref = brute_force(t, o, d, t_max);
    ++rays;
    if (!ref) {
      EXPECT_FALSE(fast.has_value()) << "ray " << k << ": a hit where there is none";
      continue;
    }
    const double floor_m = std::max(0.2 * spacing, 3e-3 * ref->t);
    if (ref->length < 2.0 * floor_m) {
      ++grazing;
      if (!fast) continue;  // a graze shorter than the step floor may pass
    }
    ASSERT_TRUE(fast.has_value()) << "ray " << k << " az " << a << " el " << e << ": missed "
                                  << ref->length << " m below the terrain at " << ref->t;
    ++hits;
    // The same surface point: within a few metres along the ray (bisection of the bracket).
    if (std::abs(*fast - ref->t) < 5.0) ++agree;
  }
  std::printf("%d rays, %d hits (%d grazing), %d within 5 m of the brute-force hit\n", rays, hits,
              grazing, agree);
  EXPECT_GT(hits, 100);
  EXPECT_EQ(agree, hits);
}

}  // namespace
}  // namespace aotrack::sim
