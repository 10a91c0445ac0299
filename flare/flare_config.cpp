#include "flare/flare_config.h"

#include <cmath>
#include <sstream>

namespace aotrack::flare {

namespace {

// Appends "key: value v outside [lo, hi]" when v is not finite or outside the closed range.
void check_range(std::vector<std::string>& errors, const char* key, double v, double lo,
                 double hi) {
  if (std::isfinite(v) && v >= lo && v <= hi) return;
  std::ostringstream s;
  s << key << ": " << v << " outside [" << lo << ", " << hi << "]";
  errors.push_back(s.str());
}

// check_range on an odd size, and "key: must be odd" when it is even.
void check_odd_range(std::vector<std::string>& errors, const char* key, int v, int lo, int hi) {
  check_range(errors, key, v, lo, hi);
  if (v % 2 == 0) errors.push_back(std::string(key) + ": must be odd");
}

// "key: must exceed below_key" when v <= below.
void check_exceeds(std::vector<std::string>& errors, const char* key, double v,
                   const char* below_key, double below) {
  if (v <= below) errors.push_back(std::string(key) + ": must exceed " + below_key);
}

}  // namespace

std::vector<std::string> FlareConfig::validate() const {
  std::vector<std::string> e;
  check_range(e, "reference_width_px", reference_width_px, 16.0, 65536.0);
  check_range(e, "window_width_px", window_width_px, 4.0, 2000.0);
  check_odd_range(e, "threshold_block_px", threshold_block_px, 3, 1001);
  check_range(e, "threshold_offset", threshold_offset, 0.0, 255.0);
  check_odd_range(e, "opening_px", opening_px, 1, 31);
  check_range(e, "min_area_px", min_area_px, 1.0, 1e6);
  check_range(e, "max_area_px", max_area_px, 1.0, 1e8);
  check_exceeds(e, "max_area_px", max_area_px, "min_area_px", min_area_px);
  check_range(e, "max_elongation", max_elongation, 1.0, 100.0);
  check_range(e, "clutter_radius_px", clutter_radius_px, 0.0, 10000.0);
  check_range(e, "clutter_max_neighbours", clutter_max_neighbours, 0, 10000);
  check_range(e, "saturation_level", saturation_level, 1, 255);
  check_range(e, "blooming_margin_px", blooming_margin_px, 0.0, 1000.0);
  check_range(e, "sun_disk_min_area_px", sun_disk_min_area_px, 1.0, 1e8);
  check_range(e, "sun_exclusion_factor", sun_exclusion_factor, 1.0, 10.0);
  check_range(e, "coarse_downsample", coarse_downsample, 1, 16);
  check_range(e, "coarse_window_factor", coarse_window_factor, 1.0, 20.0);
  check_odd_range(e, "coarse_block_px", coarse_block_px, 3, 1001);
  check_range(e, "coarse_threshold_offset", coarse_threshold_offset, 0.0, 255.0);
  check_range(e, "coarse_min_area_px", coarse_min_area_px, 1.0, 1e8);
  check_range(e, "coarse_max_area_px", coarse_max_area_px, 1.0, 1e9);
  check_exceeds(e, "coarse_max_area_px", coarse_max_area_px, "coarse_min_area_px",
                coarse_min_area_px);
  check_range(e, "alpha_threshold_deg", alpha_threshold_deg, 1e-3, 10.0);
  check_range(e, "max_iterations", max_iterations, 1, 50);
  check_range(e, "huber_delta_px", huber_delta_px, 0.1, 1000.0);
  check_range(e, "max_step_deg", max_step_deg, 0.1, 90.0);
  check_range(e, "min_fit_candidates", min_fit_candidates, 1, 100);
  check_range(e, "coarse_step_deg", coarse_step_deg, 0.1, 30.0);
  check_range(e, "fine_step_deg", fine_step_deg, 0.01, 10.0);
  if (fine_step_deg > coarse_step_deg)
    e.push_back("fine_step_deg: must not exceed coarse_step_deg");
  check_range(e, "fallback_downsample", fallback_downsample, 1, 8);
  check_range(e, "sun_prior_range_deg", sun_prior_range_deg, 0.0, 90.0);
  check_range(e, "light_source_min_area_px", light_source_min_area_px, 1.0, 1e9);
  check_range(e, "sun_search_range_deg", sun_search_range_deg, 0.0, 90.0);
  check_range(e, "sun_snap_deg", sun_snap_deg, 0.0, 45.0);
  check_range(e, "cut_fit_weight", cut_fit_weight, 0.0, 1.0);
  check_range(e, "max_sun_outside_fov_deg", max_sun_outside_fov_deg, 0.0, 180.0);
  check_range(e, "accept_distance_px", accept_distance_px, 0.5, 1000.0);
  check_range(e, "verify_min_frames", verify_min_frames, 1, 100);
  check_range(e, "verify_gate_px", verify_gate_px, 0.1, 1000.0);
  check_range(e, "verify_gate_motion_fraction", verify_gate_motion_fraction, 0.0, 2.0);
  check_range(e, "verify_max_offset_drift_px", verify_max_offset_drift_px, 0.0, 1000.0);
  check_range(e, "verify_gate_radius_fraction", verify_gate_radius_fraction, 0.0, 2.0);
  check_range(e, "verify_max_missed", verify_max_missed, 0, 100);
  check_range(e, "verify_hold_frames", verify_hold_frames, 0, 100);
  check_range(e, "threshold_smooth_px", threshold_smooth_px, 1, 99);
  check_range(e, "mask_margin_px", mask_margin_px, 0.0, 1000.0);
  check_range(e, "rim_fit_min_radius_px", rim_fit_min_radius_px, 0.0, 10000.0);
  return e;
}

namespace {
// The power of two nearest k (geometrically), from 1 to max.
int nearest_power_of_two(double k, int max) {
  int f = 1;
  while (f < max && 2.0 * f <= k * std::sqrt(2.0)) f *= 2;
  return f;
}
}  // namespace

int FlareConfig::fallback_factor(int width_px) const {
  return nearest_power_of_two(scaled(fallback_downsample, width_px), 8);
}

int FlareConfig::coarse_factor(int width_px) const {
  return coarse_downsample <= 1 ? 1
                                : nearest_power_of_two(scaled(coarse_downsample, width_px), 16);
}

int FlareConfig::scaled_odd(int size_px, int width_px) const {
  int s = static_cast<int>(std::lround(scaled(size_px, width_px)));
  if (s < 3) s = 3;
  if (s % 2 == 0) ++s;
  return s;
}

}  // namespace aotrack::flare
