#pragma once
// The terrain horizon around an observer: for every azimuth, the elevation angle of the highest
// terrain point (relative to the observer's local horizontal plane, normal to the WGS84
// ellipsoid), its distance, and whether the DTM covered the whole way.
//
// Geometry: each azimuth's ray follows the ellipsoid's normal section through the observer's
// vertical in that azimuth, so every sample lies at exactly that azimuth as seen from the
// observer. Sample points are WGS84 positions (surface point + height along the normal,
// interpolated between exact nodes at least 2 km apart with the arc's sagitta restored: within
// a few cm), and the elevation angle is computed in ECEF against the observer's ellipsoid
// normal, so the earth's curvature is in it without approximation. Refraction with coefficient k raises a point at surface distance
// s by k s / (2 R) in apparent elevation (R = 6371 km; the model in ray_terrain.h).
//
// Sampling: steps of max(min_step, s * range_step_ratio) along the ray (min_step defaults to
// half the finest post spacing), so the sample spacing near the observer matches the DTM and
// grows with range where an angle, not a distance, is what matters. Marching stops at
// max_range_m, when leaving the DTM's extent, or when no terrain below max_terrain_m could rise
// above the horizon found so far.
//
// Heights: the observer's altitude is in the DTM's vertical datum (MSL for SRTM/DTED unless the
// Dtm corrects to the ellipsoid).
//
// Threading: compute_horizon is a pure function of its inputs using the caller's sampler; a
// HorizonCache owns a sampler and is for one thread.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/angles.h"
#include "core/geodesy.h"
#include "terrain/coverage.h"
#include "terrain/dtm.h"

namespace aotrack::terrain {

struct HorizonOptions {
  double azimuth_step_rad = core::deg2rad(0.25);  // rays at 0, step, 2 step, ... < 2 pi
  double max_range_m = 100e3;                     // surface distance [m]
  double refraction_k = 0.0;                      // 0..1
  double min_step_m = 0.0;                        // [m]; 0 = half the DTM's finest post spacing
  double range_step_ratio = 1e-3;                 // step grows as s * ratio (1 mrad)
  double max_terrain_m = 9000.0;                  // no terrain is higher [m] (early stop)
  // The ellipsoid's horizon is that of the ellipsoid raised by this height [m]: the flat
  // ground of a sequence without a DTM, or the ground beyond one.
  double surface_height_m = 0.0;
  std::string validate() const;  // every violated constraint, named; empty when valid
};

struct HorizonRay {
  double azimuth_rad = 0.0;
  // Elevation of the highest DTM point in this azimuth [rad]; -pi/2 when no sample was known.
  double elevation_rad = -core::kPi / 2;
  double distance_m = 0.0;  // slant distance to that point [m]; 0 when none
  // Elevation of the sky boundary [rad]: max(elevation_rad, ellipsoid_rad). The ellipsoid's
  // (sea-level) horizon bounds the true one from below wherever terrain is at or above it, so
  // this is what the sky mask uses, also where the DTM ends before the geometric horizon.
  double boundary_rad = 0.0;
  double ellipsoid_rad = 0.0;  // dip of the ellipsoid's horizon in this azimuth [rad] (<= 0)
  Coverage coverage = Coverage::kInside;  // kInside: every sample to the end was known
  double covered_m = 0.0;  // surface distance known without a gap from the observer [m]
};

struct HorizonProfile {
  core::Geodetic observer;
  HorizonOptions options;
  bool from_ellipsoid = false;   // no DTM: only the ellipsoid horizon
  std::vector<HorizonRay> rays;  // ray i at azimuth i * options.azimuth_step_rad
  // Smallest distance of a known horizon point [m] (infinity when none): moving by d changes
  // the horizon by at most about d / min_distance_m [rad].
  double min_distance_m = 0.0;
  std::uint64_t samples = 0;  // DTM queries made

  // Sky-boundary elevation at any azimuth, linear between rays [rad].
  double boundary_at(double azimuth_rad) const;
  // Terrain elevation at any azimuth, linear between rays; nullopt where a neighbouring ray
  // had no known sample.
  std::optional<double> elevation_at(double azimuth_rad) const;
};

// The horizon from the DTM behind `sampler`.
core::Result<HorizonProfile> compute_horizon(DtmSampler& sampler, const core::Geodetic& observer,
                                             const HorizonOptions& options = {});

// The fallback without a DTM: the ellipsoid's horizon, dip acos(R'/(R' + h)) with R' the
// ellipsoid's normal-section radius of curvature in each azimuth divided by (1 - k).
// from_ellipsoid = true; coverage kOutside on every ray.
core::Result<HorizonProfile> ellipsoid_horizon(const core::Geodetic& observer,
                                               const HorizonOptions& options = {});

// Dip of the horizon [rad] (<= 0) of the ellipsoid raised by surface_m, seen from height h_m
// above the ellipsoid in one azimuth; 0 at or below the surface.
double ellipsoid_dip_rad(double lat_rad, double azimuth_rad, double h_m, double refraction_k,
                         double surface_m = 0.0);

// Keeps one horizon profile and recomputes it only when the observer has moved by more than
// min(max_move_m, max_error_rad * profile.min_distance_m) since it was computed: the bound on
// the angular error of re-use is then about max_error_rad. With a null Dtm it serves the
// ellipsoid horizon. One instance per thread.
class HorizonCache {
 public:
  struct Reuse {
    double max_move_m = 500.0;    // [m]
    double max_error_rad = 2e-3;  // [rad]
    // Whether `profile` still serves `observer` under this rule.
    bool covers(const HorizonProfile& profile, const core::Geodetic& observer) const;
  };
  HorizonCache(std::shared_ptr<const Dtm> dtm, const HorizonOptions& options, const Reuse& reuse);
  HorizonCache(std::shared_ptr<const Dtm> dtm, const HorizonOptions& options)
      : HorizonCache(std::move(dtm), options, Reuse{}) {}

  // The profile valid for `observer` (recomputed if needed). Fails only for invalid options or
  // positions.
  core::Result<const HorizonProfile*> at(const core::Geodetic& observer);
  bool recomputed_last() const { return recomputed_last_; }
  std::uint64_t recomputations() const { return recomputations_; }

 private:
  std::shared_ptr<const Dtm> dtm_;
  std::optional<DtmSampler> sampler_;
  HorizonOptions options_;
  Reuse reuse_;
  std::optional<HorizonProfile> profile_;
  bool recomputed_last_ = false;
  std::uint64_t recomputations_ = 0;
};

}  // namespace aotrack::terrain
