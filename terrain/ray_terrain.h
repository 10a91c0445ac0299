#pragma once
// Ray-terrain intersection: where a line of sight from an observer first meets the ground.
// Used by the tracker's ground-clutter filter (a track whose ground point stays put in the world
// is not an aircraft) and available to the simulator.
//
// Geometry: exact WGS84 (ECEF), earth curvature included. With a refraction coefficient k the
// line of sight bends toward the earth with curvature k / R (R = 6371 km): at distance s along
// the ray, the ray point's height is lowered by k s^2 / (2 R), the standard geodetic model
// (k = 0.13 is typical by day; 0 = straight rays).
//
// Method: marching along the ray with a step of max(min_step, 0.3 x height above terrain), so
// that terrain slopes up to about 65 deg (in the bilinear DTM surface) cannot be stepped over,
// then bisection between the last point above and the first point below the surface to
// `tolerance_m`. The first crossing is reported.
//
// Threading: pure function of its inputs; uses the caller's sampler (one per thread).

#include <Eigen/Core>
#include <string>

#include "core/geodesy.h"
#include "terrain/coverage.h"
#include "terrain/dtm.h"

namespace aotrack::terrain {

struct RayOptions {
  double max_range_m = 100e3;     // stop marching after this slant distance [m]
  double refraction_k = 0.0;      // coefficient of refraction, 0..1
  double min_step_m = 0.0;        // smallest march step [m]; 0 = half the DTM's finest post spacing
  double tolerance_m = 0.5;       // bisection stops when the bracket is this short [m]
  double max_terrain_m = 9000.0;  // no terrain above this height: a ray above it and rising
                                  // cannot hit any more [m]
  std::string validate() const;   // every violated constraint, named; empty when valid
};

enum class RayStatus {
  kHit,            // the ray meets the terrain at `distance_m`; ground point valid
  kNoHit,          // clear to max range (or rose above max_terrain_m) over known terrain
  kUnknown,        // no hit over the known part, but part of the path had no DTM coverage
  kObserverBelow,  // the observer is at or below the terrain surface (distance 0)
};

struct RayHit {
  RayStatus status = RayStatus::kUnknown;
  double distance_m = 0.0;                 // slant distance observer -> ground point [m] (kHit)
  core::Geodetic ground;                   // the hit point; alt_m = terrain height (kHit)
  Eigen::Vector3d ground_ecef{0, 0, 0};    // [m] (kHit)
  Coverage first_gap = Coverage::kInside;  // kind of the first uncovered stretch, if any
  double covered_until_m = 0.0;  // the ray is known clear (or hit) up to this distance [m]
  bool from_ellipsoid = false;   // answered by the ellipsoid fallback, not a DTM
};

// First intersection of the ray from `observer` (height in the DTM's vertical datum) along the
// NED direction `dir_ned` (need not be unit) with the DTM surface.
RayHit intersect_terrain(DtmSampler& sampler, const core::Geodetic& observer,
                         const Eigen::Vector3d& dir_ned, const RayOptions& options = {});

// The fallback without a DTM: intersection with the WGS84 ellipsoid raised by `surface_height_m`
// (refraction as above; from_ellipsoid = true). kNoHit when the ray misses it within max range.
RayHit intersect_ellipsoid(const core::Geodetic& observer, const Eigen::Vector3d& dir_ned,
                           const RayOptions& options = {}, double surface_height_m = 0.0);

}  // namespace aotrack::terrain
