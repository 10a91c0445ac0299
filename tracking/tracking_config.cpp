#include "tracking/tracking_config.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace aotrack::tracking {
namespace {

class Checker {
 public:
  explicit Checker(std::vector<std::string>& out) : out_(out) {}
  void range(const char* key, double v, double lo, double hi) {
    if (!std::isfinite(v) || v < lo || v > hi) {
      std::ostringstream s;
      s << key << " = " << v << " outside [" << lo << ", " << hi << "]";
      out_.push_back(s.str());
    }
  }
  void positive(const char* key, double v, double hi) {
    if (!std::isfinite(v) || !(v > 0) || v > hi) {
      std::ostringstream s;
      s << key << " = " << v << " outside (0, " << hi << "]";
      out_.push_back(s.str());
    }
  }
  void int_range(const char* key, int v, int lo, int hi) {
    if (v < lo || v > hi) {
      std::ostringstream s;
      s << key << " = " << v << " outside " << lo << ".." << hi;
      out_.push_back(s.str());
    }
  }
  void require(bool ok, const std::string& message) {
    if (!ok) out_.push_back(message);
  }

 private:
  std::vector<std::string>& out_;
};

}  // namespace

std::vector<std::string> TrackingConfig::validate() const {
  std::vector<std::string> e;
  Checker c(e);
  c.positive("fusion.cluster_radius_px", fusion.cluster_radius_px, 100.0);
  c.positive("fusion.cross_camera_radius_mrad", fusion.cross_camera_radius_mrad, 100.0);
  c.positive("noise.pixel_sigma_px", noise.pixel_sigma_px, 50.0);
  c.range("noise.roll_sigma_deg", noise.roll_sigma_deg, 0.0, 10.0);
  c.range("noise.pitch_sigma_deg", noise.pitch_sigma_deg, 0.0, 10.0);
  c.range("noise.yaw_sigma_deg", noise.yaw_sigma_deg, 0.0, 10.0);
  c.positive("noise.accel_sigma_dps2", noise.accel_sigma_dps2, 100.0);
  c.positive("noise.initial_rate_sigma_dps", noise.initial_rate_sigma_dps, 100.0);
  c.range("attitude_aiding.registration_floor_mrad", attitude_aiding.registration_floor_mrad, 0.0,
          100.0);
  c.range("attitude_aiding.bias_initial_sigma_mrad", attitude_aiding.bias_initial_sigma_mrad, 0.0,
          100.0);
  c.range("attitude_aiding.bias_walk_mrad", attitude_aiding.bias_walk_mrad, 0.0, 100.0);
  c.positive("attitude_aiding.gate_chi2", attitude_aiding.gate_chi2, 1000.0);
  c.positive("image_attitude.unmeasured_sigma_mrad", image_attitude.unmeasured_sigma_mrad, 100.0);
  c.range("image_attitude.registration_floor_mrad", image_attitude.registration_floor_mrad, 0.0,
          100.0);
  c.range("image_attitude.confirm_min_score", image_attitude.confirm_min_score, 0.0, 1000.0);
  c.range("image_attitude.confirm_min_contrast_dn", image_attitude.confirm_min_contrast_dn, 0.0,
          255.0);
  c.positive("gating.gate_chi2", gating.gate_chi2, 1000.0);
  c.positive("gating.max_residual_deg", gating.max_residual_deg, 45.0);
  c.positive("gating.artifact_gate_px", gating.artifact_gate_px, 1000.0);
  c.range("gating.polarity_change_cost", gating.polarity_change_cost, 0.0, 1000.0);
  c.int_range("lifecycle.confirm_n", lifecycle.confirm_n, 1, 64);
  c.int_range("lifecycle.confirm_m", lifecycle.confirm_m, 1, 64);
  c.require(lifecycle.confirm_m <= lifecycle.confirm_n,
            "lifecycle.confirm_m = " + std::to_string(lifecycle.confirm_m) +
                " must not exceed lifecycle.confirm_n = " + std::to_string(lifecycle.confirm_n));
  c.range("lifecycle.confirm_max_mean_nis", lifecycle.confirm_max_mean_nis, 0.0, 1000.0);
  c.int_range("lifecycle.tentative_max_misses", lifecycle.tentative_max_misses, 1, 64);
  c.positive("lifecycle.coast_max_s", lifecycle.coast_max_s, 60.0);
  c.positive("lifecycle.max_bearing_sigma_deg", lifecycle.max_bearing_sigma_deg, 45.0);
  c.range("lifecycle.duplicate_radius_mrad", lifecycle.duplicate_radius_mrad, 0.0, 100.0);
  c.int_range("lifecycle.duplicate_frames", lifecycle.duplicate_frames, 1, 1000);

  c.int_range("static_filter.min_hits", static_filter.min_hits, 2, 1000);
  c.positive("static_filter.max_image_spread_px", static_filter.max_image_spread_px, 100.0);
  c.positive("static_filter.min_world_motion_px", static_filter.min_world_motion_px, 10000.0);
  c.range("static_filter.min_motion_ratio", static_filter.min_motion_ratio, 1.0, 1000.0);

  c.int_range("ground_filter.min_hits", ground_filter.min_hits, 2, 1000);
  c.range("ground_filter.min_terrain_fraction", ground_filter.min_terrain_fraction, 0.0, 1.0);
  c.positive("ground_filter.max_residual_mrad", ground_filter.max_residual_mrad, 100.0);
  c.positive("ground_filter.min_parallax_mrad", ground_filter.min_parallax_mrad, 1000.0);
  c.range("ground_filter.min_parallax_ratio", ground_filter.min_parallax_ratio, 1.0, 1000.0);

  c.int_range("flare_filter.mask_min_hits", flare_filter.mask_min_hits, 1, 1000);
  c.range("flare_filter.mask_min_fraction", flare_filter.mask_min_fraction, 0.0, 1.0);
  c.int_range("flare_filter.mask_window", flare_filter.mask_window, 1, 1000);
  c.require(flare_filter.mask_min_hits <= flare_filter.mask_window,
            "flare_filter.mask_min_hits = " + std::to_string(flare_filter.mask_min_hits) +
                " must not exceed flare_filter.mask_window = " +
                std::to_string(flare_filter.mask_window));
  c.int_range("flare_filter.min_hits", flare_filter.min_hits, 3, 1000);
  c.positive("flare_filter.max_line_offset_px", flare_filter.max_line_offset_px, 1000.0);
  c.positive("flare_filter.max_flare_residual_px", flare_filter.max_flare_residual_px, 100.0);
  c.positive("flare_filter.min_discrimination_px", flare_filter.min_discrimination_px, 10000.0);
  c.range("flare_filter.min_residual_ratio", flare_filter.min_residual_ratio, 1.0, 1000.0);

  c.positive("range.span_m", range.span_m, 1000.0);
  c.range("range.span_sigma_rel", range.span_sigma_rel, 0.0, 10.0);
  c.positive("range.size_noise_px", range.size_noise_px, 100.0);
  c.range("range.min_size_px", range.min_size_px, 0.0, 1000.0);
  c.positive("range.window_s", range.window_s, 60.0);
  c.int_range("range.min_samples", range.min_samples, 3, 1000);
  c.positive("range.ttc_min_significance", range.ttc_min_significance, 100.0);
  c.range("range.ttc_min_size_px", range.ttc_min_size_px, 0.0, 1000.0);
  c.positive("range.max_ttc_s", range.max_ttc_s, 3600.0);
  c.range("range.ttc_model_sigma_rel", range.ttc_model_sigma_rel, 0.0, 10.0);

  c.int_range("history_hits", history_hits, 2, 1000);
  const int need = std::max({static_filter.min_hits, ground_filter.min_hits, flare_filter.min_hits,
                             flare_filter.mask_window});
  c.require(history_hits >= need, "history_hits = " + std::to_string(history_hits) +
                                      " must be at least every filter's min_hits (" +
                                      std::to_string(need) + ")");
  return e;
}

}  // namespace aotrack::tracking
