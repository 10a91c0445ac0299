#include "terrain/horizon.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "terrain/geodetic_march.h"

namespace aotrack::terrain {

namespace {

constexpr double kRefractionRadius = 6371000.0;  // R in k s / (2 R) [m]
constexpr double kMinNodeSpacing = 2000.0;  // path nodes along each ray, at least [m]

// Radii of curvature of the ellipsoid at a latitude: meridian M and prime vertical N [m].
void radii(double lat, double* m, double* n) {
  namespace w = core::wgs84;
  const double s = std::sin(lat);
  const double q = 1.0 - w::kE2 * s * s;
  *n = w::kA / std::sqrt(q);
  *m = w::kA * (1.0 - w::kE2) / (q * std::sqrt(q));
}

double normal_section_radius(double lat, double az) {
  double m = 0, n = 0;
  radii(lat, &m, &n);
  const double c = std::cos(az), s = std::sin(az);
  return 1.0 / (c * c / m + s * s / n);
}

// Upper bound on tan(elevation) of any point at most `top_m` high at surface distance s or
// beyond, for an observer at height h_m; valid where it decreases with s (see caller).
double elevation_bound_tan(double top_m, double h_m, double s, double r_eff) {
  const double th = s / r_eff;
  const double num = (r_eff + top_m) * std::cos(th) - (r_eff + h_m);
  return num / ((r_eff + top_m) * std::sin(th));
}

struct Node {
  double s = 0;
  double lat = 0, lon = 0;
  Eigen::Vector3d surf{0, 0, 0};
  Eigen::Vector3d normal{0, 0, 0};
};

}  // namespace

std::string HorizonOptions::validate() const {
  std::ostringstream e;
  if (!(azimuth_step_rad >= core::deg2rad(0.001)) || azimuth_step_rad > core::deg2rad(45)) {
    e << "azimuth step " << core::rad2deg(azimuth_step_rad) << " deg outside [0.001, 45]; ";
  }
  if (!(max_range_m >= 100) || max_range_m > 1e6)
    e << "max_range_m " << max_range_m << " outside [100, 1e6]; ";
  if (!(refraction_k >= 0) || refraction_k > 1)
    e << "refraction_k " << refraction_k << " outside [0, 1]; ";
  if (!(min_step_m >= 0) || min_step_m > 1e4)
    e << "min_step_m " << min_step_m << " outside [0, 1e4]; ";
  if (!(range_step_ratio > 0) || range_step_ratio > 0.1)
    e << "range_step_ratio " << range_step_ratio << " outside (0, 0.1]; ";
  if (!std::isfinite(max_terrain_m)) e << "max_terrain_m is not finite; ";
  if (!(std::abs(surface_height_m) <= 1e4))
    e << "surface_height_m " << surface_height_m << " outside [-1e4, 1e4]; ";
  std::string s = e.str();
  if (s.size() >= 2) s.resize(s.size() - 2);
  return s;
}

double ellipsoid_dip_rad(double lat_rad, double azimuth_rad, double h_m, double refraction_k,
                         double surface_m) {
  if (!(h_m > surface_m)) return 0.0;
  const double r = normal_section_radius(lat_rad, azimuth_rad) / (1.0 - refraction_k);
  return -std::acos((r + surface_m) / (r + h_m));
}

namespace {

core::Result<HorizonProfile> check(const core::Geodetic& observer, const HorizonOptions& options) {
  if (const std::string v = options.validate(); !v.empty()) return core::Error{"horizon: " + v};
  if (!std::isfinite(observer.lat_rad) || std::abs(observer.lat_rad) > core::kPi / 2 ||
      !std::isfinite(observer.lon_rad) || !std::isfinite(observer.alt_m) ||
      std::abs(observer.alt_m) > 1e5) {
    return core::Error{"horizon: observer position out of range"};
  }
  HorizonProfile p;
  p.observer = observer;
  p.options = options;
  const int n = std::max(1, static_cast<int>(std::round(core::kTwoPi / options.azimuth_step_rad)));
  p.options.azimuth_step_rad = core::kTwoPi / n;  // a whole number of rays round the circle
  p.rays.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    HorizonRay& r = p.rays[static_cast<std::size_t>(i)];
    r.azimuth_rad = i * p.options.azimuth_step_rad;
    r.ellipsoid_rad = ellipsoid_dip_rad(observer.lat_rad, r.azimuth_rad, observer.alt_m,
                                        options.refraction_k, options.surface_height_m);
  }
  return p;
}

}  // namespace

core::Result<HorizonProfile> ellipsoid_horizon(const core::Geodetic& observer,
                                               const HorizonOptions& options) {
  auto p = check(observer, options);
  if (!p) return p;
  p->from_ellipsoid = true;
  p->min_distance_m = std::numeric_limits<double>::infinity();
  for (HorizonRay& r : p->rays) {
    r.boundary_rad = r.ellipsoid_rad;
    r.coverage = Coverage::kOutside;
    r.covered_m = 0.0;
    const double rr =
        normal_section_radius(observer.lat_rad, r.azimuth_rad) / (1.0 - options.refraction_k) +
        options.surface_height_m;
    const double h = std::max(0.0, observer.alt_m - options.surface_height_m);
    r.distance_m = std::sqrt(h * (2.0 * rr + h));  // to the tangent point
  }
  return p;
}

core::Result<HorizonProfile> compute_horizon(DtmSampler& sampler, const core::Geodetic& observer,
                                             const HorizonOptions& options) {
  auto result = check(observer, options);
  if (!result) return result;
  HorizonProfile& prof = *result;
  const Dtm& dtm = sampler.dtm();
  const HorizonOptions& opt = prof.options;
  const double min_step = opt.min_step_m > 0 ? opt.min_step_m : 0.5 * dtm.min_post_spacing_m();
  const double k_over_2r = opt.refraction_k / (2.0 * kRefractionRadius);
  // Nodes at least 8 samples apart: interpolating lat/lon linearly over a node interval L
  // strays from the section by about L^2 / (8 R) (0.25 m at 3.6 km), far below a post.
  const double node_spacing = std::max(kMinNodeSpacing, 8.0 * min_step);
  const double inv_node_spacing = 1.0 / node_spacing;
  const double top_m = std::min(opt.max_terrain_m, dtm.max_height_m());
  const double r_bound = 6.4e6 / (1.0 - std::min(opt.refraction_k, 0.99));
  const double s_star =
      observer.alt_m > top_m ? std::sqrt(2.0 * r_bound * (observer.alt_m - top_m)) : 0.0;
  const double lat0 = dtm.lat_min_deg(), lat1 = dtm.lat_max_deg();
  const double lon0 = dtm.lon_min_deg(), lon1 = dtm.lon_max_deg();

  const Eigen::Vector3d o = core::ecef_from_geodetic(observer);
  const Eigen::Matrix3d r_ne = core::R_NE(observer.lat_rad, observer.lon_rad);
  const Eigen::Vector3d north = r_ne.row(0).transpose();
  const Eigen::Vector3d east = r_ne.row(1).transpose();
  const Eigen::Vector3d up = -r_ne.row(2).transpose();
  core::Geodetic foot = observer;
  foot.alt_m = 0.0;
  const Eigen::Vector3d o_s = core::ecef_from_geodetic(foot);

  double min_dist = std::numeric_limits<double>::infinity();
  std::uint64_t samples = 0;
  for (HorizonRay& ray : prof.rays) {
    const double az = ray.azimuth_rad;
    const Eigen::Vector3d h_a = std::cos(az) * north + std::sin(az) * east;
    const double r_a = normal_section_radius(observer.lat_rad, az);
    const double sag = node_spacing * node_spacing / (8.0 * r_a);
    detail::GeodeticMarch march(observer.lat_rad);
    auto make_node = [&](double s) {
      Node nd;
      nd.s = s;
      const double th = s / r_a;
      const Eigen::Vector3d x = o_s + r_a * std::sin(th) * h_a - r_a * (1.0 - std::cos(th)) * up;
      const detail::MarchPoint g = march.point(x);
      nd.lat = g.lat_rad;
      nd.lon = g.lon_rad;
      nd.normal = g.normal();
      nd.surf = g.surface();
      return nd;
    };
    Node a = make_node(0.0);
    Node b = make_node(node_spacing);
    double b_lon_unwrapped = b.lon;
    while (b_lon_unwrapped - a.lon > core::kPi) b_lon_unwrapped -= core::kTwoPi;
    while (b_lon_unwrapped - a.lon < -core::kPi) b_lon_unwrapped += core::kTwoPi;

    double best_vv = -1.0, best_h2 = 0.0;  // tan(el)^2 with sign = best_vv / best_h2
    double best_el = -core::kPi / 2;
    double best_dist2 = 0.0;
    bool any_known = false;
    bool gap = false;
    Coverage first_gap = Coverage::kInside;
    double covered = 0.0;
    double s = min_step;
    for (; s <= opt.max_range_m; s += std::max(min_step, s * opt.range_step_ratio)) {
      while (s > b.s) {
        a = b;
        b = make_node(a.s + node_spacing);
        b_lon_unwrapped = b.lon;
        while (b_lon_unwrapped - a.lon > core::kPi) b_lon_unwrapped -= core::kTwoPi;
        while (b_lon_unwrapped - a.lon < -core::kPi) b_lon_unwrapped += core::kTwoPi;
      }
      const double t = (s - a.s) * inv_node_spacing;
      const double lat = a.lat + t * (b.lat - a.lat);
      const double lon = a.lon + t * (b_lon_unwrapped - a.lon);
      const double lat_deg = core::rad2deg(lat);
      double lon_deg = core::rad2deg(lon);
      if (lon_deg < lon0) lon_deg += 360.0;
      if (lon_deg >= lon0 + 360.0) lon_deg -= 360.0;
      if (lat_deg < lat0 || lat_deg > lat1 || lon_deg > lon1) {
        if (!gap) first_gap = Coverage::kOutside;
        gap = true;
        break;  // left the DTM's extent
      }
      const HeightSample hs = sampler.height(lat, lon);
      ++samples;
      if (!hs.ok()) {
        if (!gap) first_gap = hs.coverage;
        gap = true;
        continue;
      }
      if (!gap) covered = s;
      any_known = true;
      const Eigen::Vector3d n = a.normal + t * (b.normal - a.normal);
      const Eigen::Vector3d p =
          a.surf + t * (b.surf - a.surf) + (4.0 * sag * t * (1.0 - t) + hs.height_m) * n;
      const Eigen::Vector3d d = p - o;
      const double vert = d.dot(up);
      const double h2 = std::max(1e-6, d.squaredNorm() - vert * vert);  // horizontal^2
      if (k_over_2r == 0.0) {
        // Compare tan(elevation) through the sign-preserving square vert|vert| / h2, without a
        // square root or division: vert|vert| * best_h2 > best_vv * h2.
        const double vv = vert * std::abs(vert);
        if (vv * best_h2 > best_vv * h2) {
          best_vv = vv;
          best_h2 = h2;
          best_dist2 = d.squaredNorm();
        }
      } else {
        const double el = std::atan2(vert, std::sqrt(h2)) + k_over_2r * s;
        if (el > best_el) {
          best_el = el;
          best_dist2 = d.squaredNorm();
        }
      }
      // Early stop (checked every 16th sample): nothing lower than top_m beyond here can rise
      // above the best. Compared as tangents, without arctangents.
      if ((samples & 15) == 0 && s > s_star && s > 5.0 * min_step) {
        const double cur_tan = k_over_2r == 0.0
                                   ? std::copysign(std::sqrt(std::abs(best_vv) / best_h2), best_vv)
                                   : std::tan(best_el);
        if (elevation_bound_tan(top_m, observer.alt_m, s, r_bound) + 1e-3 < cur_tan) break;
      }
    }
    if (k_over_2r == 0.0 && any_known) {
      best_el =
          std::atan2(std::copysign(std::sqrt(std::abs(best_vv)), best_vv), std::sqrt(best_h2));
    }
    const double best_dist = std::sqrt(best_dist2);
    ray.elevation_rad = any_known ? best_el : -core::kPi / 2;
    ray.distance_m = any_known ? best_dist : 0.0;
    ray.boundary_rad = std::max(ray.elevation_rad, ray.ellipsoid_rad);
    ray.coverage = gap ? first_gap : Coverage::kInside;
    ray.covered_m = gap ? covered : std::min(s, opt.max_range_m);
    if (any_known) min_dist = std::min(min_dist, best_dist);
  }
  prof.min_distance_m = min_dist;
  prof.samples = samples;
  return result;
}

double HorizonProfile::boundary_at(double azimuth_rad) const {
  const double f = core::wrap_two_pi(azimuth_rad) / options.azimuth_step_rad;
  const std::size_t n = rays.size();
  const std::size_t i = static_cast<std::size_t>(f) % n;
  const double t = f - std::floor(f);
  return (1.0 - t) * rays[i].boundary_rad + t * rays[(i + 1) % n].boundary_rad;
}

std::optional<double> HorizonProfile::elevation_at(double azimuth_rad) const {
  const double f = core::wrap_two_pi(azimuth_rad) / options.azimuth_step_rad;
  const std::size_t n = rays.size();
  const std::size_t i = static_cast<std::size_t>(f) % n;
  const double t = f - std::floor(f);
  const HorizonRay& a = rays[i];
  const HorizonRay& b = rays[(i + 1) % n];
  if (a.distance_m <= 0.0 || b.distance_m <= 0.0) return std::nullopt;
  return (1.0 - t) * a.elevation_rad + t * b.elevation_rad;
}

HorizonCache::HorizonCache(std::shared_ptr<const Dtm> dtm, const HorizonOptions& options,
                           const Reuse& reuse)
    : dtm_(std::move(dtm)), options_(options), reuse_(reuse) {
  if (dtm_) sampler_.emplace(dtm_);
}

bool HorizonCache::Reuse::covers(const HorizonProfile& profile,
                                 const core::Geodetic& observer) const {
  const double moved =
      (core::ecef_from_geodetic(observer) - core::ecef_from_geodetic(profile.observer)).norm();
  return moved <= std::min(max_move_m, max_error_rad * profile.min_distance_m);
}

core::Result<const HorizonProfile*> HorizonCache::at(const core::Geodetic& observer) {
  recomputed_last_ = false;
  if (profile_ && reuse_.covers(*profile_, observer)) return &*profile_;
  auto p = sampler_ ? compute_horizon(*sampler_, observer, options_)
                    : ellipsoid_horizon(observer, options_);
  if (!p) return p.error();
  profile_ = std::move(*p);
  recomputed_last_ = true;
  ++recomputations_;
  return &*profile_;
}

}  // namespace aotrack::terrain
