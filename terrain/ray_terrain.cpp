#include "terrain/ray_terrain.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "terrain/geodetic_march.h"

namespace aotrack::terrain {

namespace {

constexpr double kRefractionRadius = 6371000.0;  // R in the k s^2 / (2R) model [m]

}  // namespace

std::string RayOptions::validate() const {
  std::ostringstream e;
  if (!(max_range_m > 0) || max_range_m > 2e6)
    e << "max_range_m " << max_range_m << " outside (0, 2e6]; ";
  if (!(refraction_k >= 0) || refraction_k > 1)
    e << "refraction_k " << refraction_k << " outside [0, 1]; ";
  if (!(min_step_m >= 0) || min_step_m > 1e4)
    e << "min_step_m " << min_step_m << " outside [0, 1e4]; ";
  if (!(tolerance_m > 0) || tolerance_m > 1e3)
    e << "tolerance_m " << tolerance_m << " outside (0, 1e3]; ";
  if (!std::isfinite(max_terrain_m)) e << "max_terrain_m is not finite; ";
  std::string s = e.str();
  if (s.size() >= 2) s.resize(s.size() - 2);
  return s;
}

RayHit intersect_terrain(DtmSampler& sampler, const core::Geodetic& observer,
                         const Eigen::Vector3d& dir_ned, const RayOptions& options) {
  RayHit out;
  const double norm = dir_ned.norm();
  if (!(norm > 0) || !std::isfinite(norm)) {
    out.status = RayStatus::kUnknown;
    return out;
  }
  const Eigen::Vector3d o = core::ecef_from_geodetic(observer);
  const Eigen::Vector3d d =
      core::R_NE(observer.lat_rad, observer.lon_rad).transpose() * (dir_ned / norm);
  const double min_step =
      options.min_step_m > 0 ? options.min_step_m : 0.5 * sampler.dtm().min_post_spacing_m();
  const double k_over_2r = options.refraction_k / (2.0 * kRefractionRadius);

  detail::GeodeticMarch march(observer.lat_rad);
  struct Probe {
    double t;
    core::Geodetic g;
    double gap;  // ray height above terrain [m]; valid when known
    bool known;
    Coverage cov;
  };
  auto probe = [&](double t) {
    Probe p;
    p.t = t;
    p.g = march.geodetic(o + t * d);
    p.g.alt_m -= k_over_2r * t * t;  // refraction lowers the ray relative to the ground
    const HeightSample h = sampler.height(p.g.lat_rad, p.g.lon_rad);
    p.known = h.ok();
    p.cov = h.coverage;
    p.gap = p.known ? p.g.alt_m - h.height_m : 0.0;
    return p;
  };

  Probe prev = probe(0.0);
  if (prev.known && prev.gap <= 0.0) {
    out.status = RayStatus::kObserverBelow;
    out.distance_m = 0.0;
    out.ground = prev.g;
    out.ground.alt_m = prev.g.alt_m - prev.gap;
    out.ground_ecef = core::ecef_from_geodetic(out.ground);
    return out;
  }
  bool gap_seen = !prev.known;
  if (gap_seen) out.first_gap = prev.cov;
  double covered = 0.0;
  bool contiguous = prev.known;  // known from the start without interruption
  double last_alt = prev.g.alt_m;
  while (prev.t < options.max_range_m) {
    const double step = prev.known ? std::max(min_step, 0.3 * prev.gap) : min_step;
    const double t = std::min(options.max_range_m, prev.t + step);
    Probe cur = probe(t);
    if (cur.known && cur.gap <= 0.0 && prev.known) {
      // Bracketed: bisect to tolerance.
      Probe a = prev, b = cur;
      while (b.t - a.t > options.tolerance_m) {
        Probe m = probe(0.5 * (a.t + b.t));
        if (!m.known) break;
        (m.gap > 0.0 ? a : b) = m;
      }
      // Final secant step inside the bracket, then the ground point on the ray there.
      const double denom = a.gap - b.gap;
      const double t_hit = denom > 0 ? a.t + (b.t - a.t) * (a.gap / denom) : b.t;
      Probe h = probe(t_hit);
      if (!h.known) h = b;
      out.status = RayStatus::kHit;
      out.distance_m = h.t;
      out.ground = h.g;
      out.ground.alt_m = h.g.alt_m - h.gap;  // the terrain height there
      out.ground_ecef = core::ecef_from_geodetic(out.ground);
      out.covered_until_m = contiguous ? h.t : covered;
      return out;
    }
    if (cur.known && cur.gap <= 0.0 && !prev.known) {
      // Entered known terrain already below it: the crossing lies in the unknown stretch.
      out.status = RayStatus::kHit;
      out.distance_m = cur.t;
      out.ground = cur.g;
      out.ground.alt_m = cur.g.alt_m - cur.gap;
      out.ground_ecef = core::ecef_from_geodetic(out.ground);
      out.covered_until_m = covered;
      return out;
    }
    if (cur.known) {
      if (contiguous) covered = cur.t;
    } else {
      if (!gap_seen) out.first_gap = cur.cov;
      gap_seen = true;
      contiguous = false;
    }
    // Above every possible terrain and rising: nothing more to hit.
    if (cur.g.alt_m > options.max_terrain_m && cur.g.alt_m > last_alt) break;
    last_alt = cur.g.alt_m;
    prev = cur;
  }
  out.status = gap_seen ? RayStatus::kUnknown : RayStatus::kNoHit;
  out.covered_until_m = gap_seen ? covered : prev.t;
  return out;
}

RayHit intersect_ellipsoid(const core::Geodetic& observer, const Eigen::Vector3d& dir_ned,
                           const RayOptions& options, double surface_height_m) {
  RayHit out;
  out.from_ellipsoid = true;
  const double norm = dir_ned.norm();
  if (!(norm > 0) || !std::isfinite(norm)) return out;
  const Eigen::Vector3d o = core::ecef_from_geodetic(observer);
  const Eigen::Vector3d d =
      core::R_NE(observer.lat_rad, observer.lon_rad).transpose() * (dir_ned / norm);
  const double k_over_2r = options.refraction_k / (2.0 * kRefractionRadius);
  detail::GeodeticMarch march(observer.lat_rad);
  auto gap = [&](double t) {
    core::Geodetic g = march.geodetic(o + t * d);
    return g.alt_m - k_over_2r * t * t - surface_height_m;
  };
  if (gap(0.0) <= 0.0) {
    out.status = RayStatus::kObserverBelow;
    out.ground = observer;
    out.ground.alt_m = surface_height_m;
    out.ground_ecef = core::ecef_from_geodetic(out.ground);
    return out;
  }
  // March with steps of half the height above the surface (a unit ray cannot lose more than
  // that per step), then bisect.
  double ta = 0.0, ga = gap(0.0);
  while (ta < options.max_range_m) {
    const double tb = std::min(options.max_range_m, ta + std::max(1.0, 0.5 * ga));
    const double gb = gap(tb);
    if (gb <= 0.0) {
      double lo = ta, hi = tb;
      while (hi - lo > options.tolerance_m) {
        const double mid = 0.5 * (lo + hi);
        (gap(mid) > 0.0 ? lo : hi) = mid;
      }
      const double glo = gap(lo), ghi = gap(hi);
      const double t_hit = glo - ghi > 0 ? lo + (hi - lo) * glo / (glo - ghi) : hi;
      out.status = RayStatus::kHit;
      out.distance_m = t_hit;
      out.ground = march.geodetic(o + t_hit * d);
      out.ground.alt_m = surface_height_m;
      out.ground_ecef = core::ecef_from_geodetic(out.ground);
      out.covered_until_m = t_hit;
      return out;
    }
    // Past the tangent point and climbing away: no hit.
    // The height above a convex surface along a line is unimodal (refraction with k < 1 keeps
    // the effective surface convex): once it grows, it never comes back.
    if (gb > ga) break;
    ta = tb;
    ga = gb;
  }
  out.status = RayStatus::kNoHit;
  out.covered_until_m = std::min(options.max_range_m, ta);
  return out;
}

}  // namespace aotrack::terrain
