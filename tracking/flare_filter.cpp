#include "tracking/flare_filter.h"

#include <cmath>
#include <cstdio>

#include "tracking/filter_geometry.h"

namespace aotrack::tracking {

FlareLineGeometry flare_line_geometry(const core::FlareObservation& flare,
                                      const core::CameraModel& camera) {
  FlareLineGeometry g;
  g.c = flare.principal_point_px;
  g.alpha_rad = flare.alpha_rad;
  if (flare.sun_px) {
    g.s = *flare.sun_px;
  } else {
    const double f = camera.intrinsics().fx;
    g.s = g.c + f * Eigen::Vector2d(std::cos(g.alpha_rad), -std::sin(g.alpha_rad));
  }
  return g;
}

void flare_line_axes(const FlareLineGeometry& g, Eigen::Vector2d& l, Eigen::Vector2d& n) {
  l = Eigen::Vector2d(std::cos(g.alpha_rad), -std::sin(g.alpha_rad));
  if (l.dot(g.s - g.c) < 0) l = -l;
  n = Eigen::Vector2d(-l.y(), l.x());
}

Eigen::Vector2d flare_model_pixel(const FlareLineGeometry& g, double m, double offset_px) {
  Eigen::Vector2d l, n;
  flare_line_axes(g, l, n);
  return g.c + m * (g.s - g.c).norm() * l + offset_px * n;
}

std::optional<FlareFit> fit_flare_line(const std::vector<const HitRecord*>& hits,
                                       const std::vector<Eigen::Vector2d>& pixels) {
  if (hits.empty() || hits.size() != pixels.size()) return std::nullopt;
  const std::size_t n = hits.size();
  std::vector<double> a(n), b(n), L(n);
  for (std::size_t k = 0; k < n; ++k) {
    const HitRecord& h = *hits[k];
    if (!h.has_flare) return std::nullopt;
    const FlareLineGeometry g{h.flare_c, h.flare_s, h.flare_alpha_rad};
    L[k] = (g.s - g.c).norm();
    if (!(L[k] >= 1.0)) return std::nullopt;
    Eigen::Vector2d l, nrm;
    flare_line_axes(g, l, nrm);
    const Eigen::Vector2d d = pixels[k] - h.flare_c;
    a[k] = d.dot(l);
    b[k] = d.dot(nrm);
  }
  double sal = 0.0, sll = 0.0, sb = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    sal += a[k] * L[k];
    sll += L[k] * L[k];
    sb += b[k];
  }
  FlareFit f;
  f.m = sal / sll;
  f.offset_px = sb / static_cast<double>(n);
  double ss = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double ea = a[k] - f.m * L[k];
    const double eb = b[k] - f.offset_px;
    ss += ea * ea + eb * eb;
    f.max_abs_offset_px = std::max(f.max_abs_offset_px, std::abs(b[k]));
  }
  f.residual_px = std::sqrt(ss / static_cast<double>(n));
  return f;
}

FilterVerdict flare_filter(const std::vector<const HitRecord*>& hits,
                           const core::CameraModel& camera, const FlareFilterConfig& config) {
  FilterVerdict v;
  if (static_cast<int>(hits.size()) < config.min_hits) return v;
  std::vector<Eigen::Vector2d> pixels;
  for (const HitRecord* h : hits) pixels.push_back(h->pixel);
  const auto fit = fit_flare_line(hits, pixels);
  const auto world = world_fixed_pixels(hits, camera);
  if (!fit || !world) return v;
  v.artifact_residual = fit->residual_px;
  v.object_residual = rms_distance(pixels, *world);
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "flare-line residual %.2f px (m %.3f, offset %.1f px, max %.1f px), "
                "fixed-direction residual %.2f px over %zu hits",
                fit->residual_px, fit->m, fit->offset_px, fit->max_abs_offset_px, v.object_residual,
                hits.size());
  v.detail = buf;
  if (fit->max_abs_offset_px > config.max_line_offset_px ||
      fit->residual_px > config.max_flare_residual_px) {
    v.decision = Decision::kPass;
  } else if (v.object_residual >= config.min_discrimination_px &&
             v.object_residual >= config.min_residual_ratio * v.artifact_residual) {
    v.decision = Decision::kReject;
  }
  return v;
}

}  // namespace aotrack::tracking
