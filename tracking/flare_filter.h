#pragma once
// Lens-flare motion filter: a ghost of the sun sits on the flare line through the principal
// point c and the sun's image s, at a fixed position along it, p = c + m (s - c) (plus a small
// constant offset from the line), so it follows the line as the attitude moves the sun in the
// image. A distant aircraft instead stays at a fixed NED direction.
//
// On the hits of one camera with a flare line (at least min_hits), with l the unit line direction
// toward s, n its normal and L = |s - c|:
//   flare fit: a_k = (p_k - c)·l = m L_k, b_k = (p_k - c)·n = o (least squares for m and o);
//   artifact residual = RMS of the flare fit [px];
//   object residual   = RMS distance of the pixels from where their mean NED ray would have
//                       been imaged with each frame's attitude [px].
// Reject when every |b_k| <= max_line_offset_px, artifact <= max_flare_residual_px, object >=
// min_discrimination_px and object >= min_residual_ratio x artifact. An aircraft crossing the
// line leaves it (|b_k| grows) or moves along it (m changes); under a pure roll about the optical
// axis the two hypotheses coincide and the filter stays undecided. Pure.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "core/camera.h"
#include "core/flare_observation.h"
#include "tracking/filter_verdict.h"
#include "tracking/track.h"
#include "tracking/tracking_config.h"

namespace aotrack::tracking {

// The flare line of one camera and frame: principal point c, the sun's image s (or, when the sun
// is not imaged, the point one focal length from c along the line, as in
// core/flare_observation.h)
// and the line angle alpha.
struct FlareLineGeometry {
  Eigen::Vector2d c{0, 0};
  Eigen::Vector2d s{0, 0};
  double alpha_rad = 0.0;
};
FlareLineGeometry flare_line_geometry(const core::FlareObservation& flare,
                                      const core::CameraModel& camera);
// Unit direction l along the line toward s and its normal n = (-l_y, l_x).
void flare_line_axes(const FlareLineGeometry& g, Eigen::Vector2d& l, Eigen::Vector2d& n);
// The pixel c + m |s - c| l + offset n.
Eigen::Vector2d flare_model_pixel(const FlareLineGeometry& g, double m, double offset_px);

struct FlareFit {
  double m = 0.0;          // position along the line in units of |s - c|
  double offset_px = 0.0;  // mean signed offset from the line [px]
  double max_abs_offset_px = 0.0;
  double residual_px = 0.0;  // RMS residual of the fit [px]
};

// The flare-line fit of pixels observed with each record's flare line; nullopt when a record has
// no flare line or a degenerate one (|s - c| < 1 px).
std::optional<FlareFit> fit_flare_line(const std::vector<const HitRecord*>& hits,
                                       const std::vector<Eigen::Vector2d>& pixels);

FilterVerdict flare_filter(const std::vector<const HitRecord*>& hits,
                           const core::CameraModel& camera, const FlareFilterConfig& config);

}  // namespace aotrack::tracking
