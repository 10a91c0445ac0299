#pragma once
// The field names of the tracking configuration (tracking/tracking_config.h), declared once for
// every reader and writer of it: visit_fields(c, v) calls v(key, field) for each field in
// declaration order (a nested struct is one field; the visitor recurses through visit_fields).
// config/ builds the YAML sections, the effective configuration and docs/configuration.md
// on it; this module stays free of any file format. Meanings and ranges:
// tracking/tracking_config.h.

#include <concepts>
#include <type_traits>

#include "tracking/tracking_config.h"

namespace aotrack::tracking {

template <class C, class V>
requires std::same_as<std::remove_const_t<C>, FusionConfig>
void visit_fields(C& c, V&& v) {
  v("cluster_radius_px", c.cluster_radius_px);
  v("cross_camera_radius_mrad", c.cross_camera_radius_mrad);
}

template <class C, class V>
requires std::same_as<std::remove_const_t<C>, NoiseConfig>
void visit_fields(C& c, V&& v) {
  v("pixel_sigma_px", c.pixel_sigma_px);
  v("roll_sigma_deg", c.roll_sigma_deg);
  v("pitch_sigma_deg", c.pitch_sigma_deg);
  v("yaw_sigma_deg", c.yaw_sigma_deg);
  v("accel_sigma_dps2", c.accel_sigma_dps2);
  v("initial_rate_sigma_dps", c.initial_rate_sigma_dps);
}

template <class C, class V>
requires std::same_as<std::remove_const_t<C>, AttitudeAidingConfig>
void visit_fields(C& c, V&& v) {
  v("enabled", c.enabled);
  v("registration_floor_mrad", c.registration_floor_mrad);
  v("bias_initial_sigma_mrad", c.bias_initial_sigma_mrad);
  v("bias_walk_mrad", c.bias_walk_mrad);
  v("gate_chi2", c.gate_chi2);
}

template <class C, class V>
requires std::same_as<std::remove_const_t<C>, ImageAttitudeConfig>
void visit_fields(C& c, V&& v) {
  v("enabled", c.enabled);
  v("unmeasured_sigma_mrad", c.unmeasured_sigma_mrad);
  v("registration_floor_mrad", c.registration_floor_mrad);
  v("confirm_min_score", c.confirm_min_score);
  v("confirm_min_contrast_dn", c.confirm_min_contrast_dn);
}

template <class C, class V>
requires std::same_as<std::remove_const_t<C>, GatingConfig>
void visit_fields(C& c, V&& v) {
  v("gate_chi2", c.gate_chi2);
  v("max_residual_deg", c.max_residual_deg);
  v("polarity_change_cost", c.polarity_change_cost);
  v("artifact_gate_px", c.artifact_gate_px);
}

template <class C, class V>
requires std::same_as<std::remove_const_t<C>, LifecycleConfig>
void visit_fields(C& c, V&& v) {
  v("confirm_m", c.confirm_m);
  v("confirm_n", c.confirm_n);
  v("confirm_max_mean_nis", c.confirm_max_mean_nis);
  v("tentative_max_misses", c.tentative_max_misses);
  v("coast_max_s", c.coast_max_s);
  v("max_bearing_sigma_deg", c.max_bearing_sigma_deg);
  v("duplicate_radius_mrad", c.duplicate_radius_mrad);
  v("duplicate_frames", c.duplicate_frames);
}

template <class C, class V>
requires std::same_as<std::remove_const_t<C>, StaticFilterConfig>
void visit_fields(C& c, V&& v) {
  v("enabled", c.enabled);
  v("min_hits", c.min_hits);
  v("max_image_spread_px", c.max_image_spread_px);
  v("min_world_motion_px", c.min_world_motion_px);
  v("min_motion_ratio", c.min_motion_ratio);
}

template <class C, class V>
requires std::same_as<std::remove_const_t<C>, GroundFilterConfig>
void visit_fields(C& c, V&& v) {
  v("enabled", c.enabled);
  v("min_hits", c.min_hits);
  v("min_terrain_fraction", c.min_terrain_fraction);
  v("max_residual_mrad", c.max_residual_mrad);
  v("min_parallax_mrad", c.min_parallax_mrad);
  v("min_parallax_ratio", c.min_parallax_ratio);
}

template <class C, class V>
requires std::same_as<std::remove_const_t<C>, FlareFilterConfig>
void visit_fields(C& c, V&& v) {
  v("enabled", c.enabled);
  v("mask_min_hits", c.mask_min_hits);
  v("mask_min_fraction", c.mask_min_fraction);
  v("mask_window", c.mask_window);
  v("min_hits", c.min_hits);
  v("max_line_offset_px", c.max_line_offset_px);
  v("max_flare_residual_px", c.max_flare_residual_px);
  v("min_discrimination_px", c.min_discrimination_px);
  v("min_residual_ratio", c.min_residual_ratio);
}

template <class C, class V>
requires std::same_as<std::remove_const_t<C>, RangeConfig>
void visit_fields(C& c, V&& v) {
  v("span_m", c.span_m);
  v("span_sigma_rel", c.span_sigma_rel);
  v("size_noise_px", c.size_noise_px);
  v("min_size_px", c.min_size_px);
  v("window_s", c.window_s);
  v("min_samples", c.min_samples);
  v("ttc_min_significance", c.ttc_min_significance);
  v("ttc_min_size_px", c.ttc_min_size_px);
  v("max_ttc_s", c.max_ttc_s);
  v("ttc_model_sigma_rel", c.ttc_model_sigma_rel);
}

// Without `fusion`: it configures the fusion stage, a section of its own in a file.
template <class C, class V>
requires std::same_as<std::remove_const_t<C>, TrackingConfig>
void visit_fields(C& c, V&& v) {
  v("noise", c.noise);
  v("attitude_aiding", c.attitude_aiding);
  v("image_attitude", c.image_attitude);
  v("gating", c.gating);
  v("lifecycle", c.lifecycle);
  v("static_filter", c.static_filter);
  v("ground_filter", c.ground_filter);
  v("flare_filter", c.flare_filter);
  v("range", c.range);
  v("history_hits", c.history_hits);
}

}  // namespace aotrack::tracking
