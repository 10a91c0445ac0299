#include "detectors/detector_params.h"

#include <cmath>
#include <sstream>

namespace aotrack::detectors {
namespace {

class Checker {
 public:
  explicit Checker(std::vector<std::string>& out) : out_(out) {}

  void range(const std::string& key, double v, double lo, double hi) {
    if (!std::isfinite(v) || v < lo || v > hi) {
      std::ostringstream s;
      s << key << " = " << v << " outside [" << lo << ", " << hi << "]";
      out_.push_back(s.str());
    }
  }
  void odd(const std::string& key, int v, int lo, int hi) {
    if (v < lo || v > hi || v % 2 == 0) {
      std::ostringstream s;
      s << key << " = " << v << " must be odd in [" << lo << ", " << hi << "]";
      out_.push_back(s.str());
    }
  }
  void fail(const std::string& message) { out_.push_back(message); }

  void element(const std::string& key, const StructuringElement& e) {
    odd(key + ".width_px", e.width_px, 3, 63);
    odd(key + ".height_px", e.height_px, 3, 63);
  }
  void noise(const std::string& key, const TileNoiseParams& n) {
    range(key + ".tile_px", n.tile_px, 16, 1024);
    range(key + ".subsample", n.subsample, 1, 8);
    range(key + ".k_sigma", n.k_sigma, 1, 50);
    range(key + ".min_sigma_dn", n.min_sigma_dn, 0.1, 50);
    range(key + ".min_threshold_dn", n.min_threshold_dn, 1, 255);
    range(key + ".min_valid_fraction", n.min_valid_fraction, 0.01, 1);
  }
  void blobs(const std::string& key, const BlobParams& b) {
    range(key + ".min_area_px", b.min_area_px, 1, 10000);
    if (b.max_area_px < b.min_area_px) {
      std::ostringstream s;
      s << key << ".max_area_px = " << b.max_area_px << " below min_area_px = " << b.min_area_px;
      out_.push_back(s.str());
    }
    range(key + ".max_elongation", b.max_elongation, 1, 1000);
    range(key + ".merge_radius_px", b.merge_radius_px, 0, 500);
    range(key + ".max_detections", b.max_detections, 1, 100000);
    range(key + ".max_tile_fraction", b.max_tile_fraction, 0, 1);
    range(key + ".max_candidates", b.max_candidates, 1, 1e8);
  }

 private:
  std::vector<std::string>& out_;
};

}  // namespace

std::vector<std::string> MorphologicalParams::validate() const {
  std::vector<std::string> e;
  Checker c(e);
  c.element("close_element", close_element);
  c.element("open_element", open_element);
  if (!detect_dark && !detect_bright) c.fail("detect_dark and detect_bright are both false");
  c.range("sky_margin_px", sky_margin_px, 0, 200);
  c.range("min_clutter_ratio", min_clutter_ratio, 0, 100);
  c.range("clutter_gap_px", clutter_gap_px, 0, 50);
  c.range("clutter_ring_px", clutter_ring_px, 1, 100);
  if (max_size_factor != 0) c.range("max_size_factor", max_size_factor, 1, 100);
  c.range("min_peak_fraction", min_peak_fraction, 0, 1);
  c.range("pyramid_levels", pyramid_levels, 0, 6);
  c.range("pyramid_min_edge_ratio", pyramid_min_edge_ratio, 0, 1);
  c.range("pyramid_dark_sky_quantile", pyramid_dark_sky_quantile, 0, 0.5);
  c.range("tether.min_step_dn", tether.min_step_dn, 1, 255);
  c.range("tether.min_fraction", tether.min_fraction, 0.1, 1);
  c.range("tether.max_drop_px", tether.max_drop_px, 1, 100000);
  if (pyramid_levels > 0 && max_size_factor == 0) {
    c.fail("pyramid_levels > 0 needs the size test (max_size_factor > 0): each level adds the "
           "sizes the finer one drops");
  }
  c.range("isolation_margin_px", isolation_margin_px, 1, 50);
  if (strips != 0) c.range("strips", strips, 1, 256);
  c.noise("noise", noise);
  c.blobs("blobs", blobs);
  return e;
}

std::vector<std::string> DifferencingParams::validate() const {
  std::vector<std::string> e;
  Checker c(e);
  const RegistrationParams& r = registration;
  c.range("registration.fine_width_px", r.fine_width_px, 32, 8192);
  c.range("registration.coarse_steps", r.coarse_steps, 0, 4);
  c.range("registration.max_iterations", r.max_iterations, 1, 200);
  c.range("registration.convergence_px", r.convergence_px, 1e-5, 1);
  c.range("registration.robust_k", r.robust_k, 1, 20);
  c.range("registration.min_correlation", r.min_correlation, -1, 1);
  c.range("registration.max_uncertainty_px", r.max_uncertainty_px, 0.01, 100);
  c.range("registration.min_texture_snr", r.min_texture_snr, 0, 1000);
  c.range("registration.min_phase_response", r.min_phase_response, 0, 1);
  c.range("registration.far_band_px", r.far_band_px, 0, 10000);
  c.range("registration.max_correction_px", r.max_correction_px, 0, 10000);
  c.range("registration.max_block_error_px", r.max_block_error_px, 0.01, 1);
  c.range("tolerance_px", tolerance_px, 0, 4);
  if (!detect_dark && !detect_bright) c.fail("detect_dark and detect_bright are both false");
  c.range("flare_margin_px", flare_margin_px, 0, 100);
  c.noise("noise", noise);
  c.range("ground_factor", ground_factor, 1, 20);
  if (response_k_sigma != 0) c.range("response_k_sigma", response_k_sigma, 1, 100);
  c.range("min_structure_ratio", min_structure_ratio, 0, 100);
  c.blobs("blobs", blobs);
  return e;
}

}  // namespace aotrack::detectors
