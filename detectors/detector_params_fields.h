#pragma once
// The field names of the detectors' parameters (detectors/detector_params.h), declared once for
// every reader and writer of it: visit_fields(c, v) calls v(key, field) for each field in
// declaration order (a nested struct is one field; the visitor recurses through visit_fields).
// config/ builds the YAML sections, the effective configuration and docs/configuration.md
// on it; this module stays free of any file format. Meanings and ranges:
// detectors/detector_params.h.

#include <array>
#include <concepts>
#include <span>
#include <type_traits>
#include <utility>

#include "detectors/detector_params.h"

namespace aotrack::detectors {

// The names of the enumerations' values in a file, found by the visitors through ADL.
inline constexpr std::array<std::pair<ElementShape, const char*>, 4> kElementShapeNames{{
    {ElementShape::kRect, "rect"},
    {ElementShape::kEllipse, "ellipse"},
    {ElementShape::kCross, "cross"},
    {ElementShape::kLinePair, "line_pair"},
}};
inline constexpr std::array<std::pair<RefineMethod, const char*>, 3> kRefineMethodNames{{
    {RefineMethod::kNone, "none"},
    {RefineMethod::kGaussNewton, "gauss_newton"},
    {RefineMethod::kPhaseThenGaussNewton, "phase_then_gauss_newton"},
}};
inline std::span<const std::pair<ElementShape, const char*>> field_choices(ElementShape) {
  return kElementShapeNames;
}
inline std::span<const std::pair<RefineMethod, const char*>> field_choices(RefineMethod) {
  return kRefineMethodNames;
}

template <class C, class V>
requires std::same_as<std::remove_const_t<C>, StructuringElement>
void visit_fields(C& c, V&& v) {
  v("shape", c.shape);
  v("width_px", c.width_px);
  v("height_px", c.height_px);
}

template <class C, class V>
requires std::same_as<std::remove_const_t<C>, TileNoiseParams>
void visit_fields(C& c, V&& v) {
  v("tile_px", c.tile_px);
  v("subsample", c.subsample);
  v("k_sigma", c.k_sigma);
  v("min_sigma_dn", c.min_sigma_dn);
  v("min_threshold_dn", c.min_threshold_dn);
  v("min_valid_fraction", c.min_valid_fraction);
}

template <class C, class V>
requires std::same_as<std::remove_const_t<C>, TetherParams>
void visit_fields(C& c, V&& v) {
  v("min_step_dn", c.min_step_dn);
  v("min_fraction", c.min_fraction);
  v("max_drop_px", c.max_drop_px);
}

template <class C, class V>
requires std::same_as<std::remove_const_t<C>, BlobParams>
void visit_fields(C& c, V&& v) {
  v("min_area_px", c.min_area_px);
  v("max_area_px", c.max_area_px);
  v("max_elongation", c.max_elongation);
  v("merge_radius_px", c.merge_radius_px);
  v("max_detections", c.max_detections);
  v("max_tile_fraction", c.max_tile_fraction);
  v("max_candidates", c.max_candidates);
}

template <class C, class V>
requires std::same_as<std::remove_const_t<C>, MorphologicalParams>
void visit_fields(C& c, V&& v) {
  v("close_element", c.close_element);
  v("open_element", c.open_element);
  v("detect_dark", c.detect_dark);
  v("detect_bright", c.detect_bright);
  v("sky_margin_px", c.sky_margin_px);
  v("min_clutter_ratio", c.min_clutter_ratio);
  v("clutter_gap_px", c.clutter_gap_px);
  v("clutter_ring_px", c.clutter_ring_px);
  v("max_size_factor", c.max_size_factor);
  v("pyramid_levels", c.pyramid_levels);
  v("pyramid_bright", c.pyramid_bright);
  v("pyramid_min_edge_ratio", c.pyramid_min_edge_ratio);
  v("pyramid_dark_sky_quantile", c.pyramid_dark_sky_quantile);
  v("reject_tethered", c.reject_tethered);
  v("tether", c.tether);
  v("min_peak_fraction", c.min_peak_fraction);
  v("isolation_margin_px", c.isolation_margin_px);
  v("strips", c.strips);
  v("noise", c.noise);
  v("blobs", c.blobs);
}

template <class C, class V>
requires std::same_as<std::remove_const_t<C>, RegistrationParams>
void visit_fields(C& c, V&& v) {
  v("method", c.method);
  v("fine_width_px", c.fine_width_px);
  v("coarse_steps", c.coarse_steps);
  v("max_iterations", c.max_iterations);
  v("convergence_px", c.convergence_px);
  v("robust_k", c.robust_k);
  v("min_correlation", c.min_correlation);
  v("max_uncertainty_px", c.max_uncertainty_px);
  v("min_texture_snr", c.min_texture_snr);
  v("min_phase_response", c.min_phase_response);
  v("far_band_px", c.far_band_px);
  v("max_correction_px", c.max_correction_px);
  v("max_block_error_px", c.max_block_error_px);
}

template <class C, class V>
requires std::same_as<std::remove_const_t<C>, DifferencingParams>
void visit_fields(C& c, V&& v) {
  v("registration", c.registration);
  v("tolerance_px", c.tolerance_px);
  v("detect_dark", c.detect_dark);
  v("detect_bright", c.detect_bright);
  v("flare_margin_px", c.flare_margin_px);
  v("register_outside_flares", c.register_outside_flares);
  v("noise", c.noise);
  v("ground_factor", c.ground_factor);
  v("response_k_sigma", c.response_k_sigma);
  v("min_structure_ratio", c.min_structure_ratio);
  v("blobs", c.blobs);
}

}  // namespace aotrack::detectors
