#pragma once
// The field names of the lens flare stage's configuration (flare/flare_config.h), declared once for
// every reader and writer of it: visit_fields(c, v) calls v(key, field) for each field in
// declaration order (a nested struct is one field; the visitor recurses through visit_fields).
// config/ builds the YAML sections, the effective configuration and docs/configuration.md
// on it; this module stays free of any file format. Meanings and ranges: flare/flare_config.h.

#include <concepts>
#include <type_traits>

#include "flare/flare_config.h"

namespace aotrack::flare {

template <class C, class V>
requires std::same_as<std::remove_const_t<C>, FlareConfig>
void visit_fields(C& c, V&& v) {
  v("reference_width_px", c.reference_width_px);
  v("window_width_px", c.window_width_px);
  v("threshold_block_px", c.threshold_block_px);
  v("threshold_offset", c.threshold_offset);
  v("opening_px", c.opening_px);
  v("threshold_smooth_px", c.threshold_smooth_px);
  v("min_area_px", c.min_area_px);
  v("max_area_px", c.max_area_px);
  v("max_elongation", c.max_elongation);
  v("clutter_radius_px", c.clutter_radius_px);
  v("clutter_max_neighbours", c.clutter_max_neighbours);
  v("saturation_level", c.saturation_level);
  v("blooming_margin_px", c.blooming_margin_px);
  v("sun_disk_min_area_px", c.sun_disk_min_area_px);
  v("sun_exclusion_factor", c.sun_exclusion_factor);
  v("coarse_downsample", c.coarse_downsample);
  v("coarse_window_factor", c.coarse_window_factor);
  v("coarse_block_px", c.coarse_block_px);
  v("coarse_threshold_offset", c.coarse_threshold_offset);
  v("coarse_min_area_px", c.coarse_min_area_px);
  v("coarse_max_area_px", c.coarse_max_area_px);
  v("rim_fit_min_radius_px", c.rim_fit_min_radius_px);
  v("alpha_threshold_deg", c.alpha_threshold_deg);
  v("max_iterations", c.max_iterations);
  v("cut_fit_weight", c.cut_fit_weight);
  v("huber_delta_px", c.huber_delta_px);
  v("max_step_deg", c.max_step_deg);
  v("min_fit_candidates", c.min_fit_candidates);
  v("coarse_step_deg", c.coarse_step_deg);
  v("fine_step_deg", c.fine_step_deg);
  v("fallback_downsample", c.fallback_downsample);
  v("sun_prior_range_deg", c.sun_prior_range_deg);
  v("image_needs_light_source", c.image_needs_light_source);
  v("light_source_min_area_px", c.light_source_min_area_px);
  v("sun_search_range_deg", c.sun_search_range_deg);
  v("sun_snap_deg", c.sun_snap_deg);
  v("max_sun_outside_fov_deg", c.max_sun_outside_fov_deg);
  v("accept_distance_px", c.accept_distance_px);
  v("verify_min_frames", c.verify_min_frames);
  v("verify_gate_px", c.verify_gate_px);
  v("verify_gate_motion_fraction", c.verify_gate_motion_fraction);
  v("verify_max_offset_drift_px", c.verify_max_offset_drift_px);
  v("verify_gate_radius_fraction", c.verify_gate_radius_fraction);
  v("verify_max_missed", c.verify_max_missed);
  v("verify_hold_frames", c.verify_hold_frames);
  v("declare_unverified", c.declare_unverified);
  v("mask_margin_px", c.mask_margin_px);
}

}  // namespace aotrack::flare
