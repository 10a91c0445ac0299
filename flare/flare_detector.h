#pragma once
// The lens flare stage for one camera (paper Fig. 7): the initial direction (from the sun when
// the frame's meta is usable, else from the image), then repeat { window, candidates, robust
// line fit, update alpha } until |delta alpha| <= alpha_threshold or max_iterations, then the
// final classification against the line, temporal verification and the mask. On the sun path,
// when the sun's image lies in the frame and no line converges in the window about its
// prediction, alpha is swept about the prediction (FlareConfig::sun_search_range_deg) and the
// refinement restarts from the best.
//
// Threading: an algorithm without threads or clocks of its own besides timing itself; it keeps
// scratch buffers, so one detector serves one stage (camera) and calls must not overlap. The
// per-sequence state lives in the FlareVerifier the caller passes in.
//
// Cost: on the sun path only the window's pixels are read at full resolution (a strip of about
// w x image diagonal), and the coarse pass halves those of a window 3 w wide; the image path
// reads the whole image once, downsampled.

#include <array>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "core/camera.h"
#include "core/result.h"
#include "flare/flare_candidates.h"
#include "flare/flare_config.h"
#include "flare/flare_result.h"
#include "flare/flare_verifier.h"
#include "flare/flare_window.h"
#include "flare/ghost_rim.h"
#include "flare/image_direction.h"
#include "flare/line_fit.h"
#include "flare/scratch_buffer.h"
#include "flare/sun_in_camera.h"

namespace aotrack::flare {

class FlareDetector {
 public:
  // Fails with every violated constraint of cfg (see FlareConfig::validate).
  static core::Result<FlareDetector> create(const FlareConfig& cfg);

  // image: CV_8UC1 of the camera's size. sun: the sun in this camera for this frame, or nullopt
  // when the frame's meta (time, position, attitude) is missing or invalid. verifier: this
  // camera's per-sequence state, or nullptr for a single image (then flares are declared only
  // when cfg.declare_unverified). Fails on a wrong image type or size.
  core::Result<FlareResult> detect(const cv::Mat& image, const core::CameraModel& camera,
                                   const std::optional<SunInCamera>& sun, FlareVerifier* verifier);

  // What is known of the sun's image for one frame.
  struct SunHint {
    std::optional<Eigen::Vector2d> px;  // the sun's image (may lie outside the image) [px]
    double radius_px = 0.0;             // its measured blob radius, 0 when not measured
    // Which way along the line the sun lies when px is unknown (sun behind the camera): +1 along
    // (cos alpha, -sin alpha), -1 against, 0 unknown.
    int side = 0;
  };

  // The refinement and what follows from a given initial alpha (the evaluation's entry point for
  // perturbed meta, and the second half of detect()).
  core::Result<FlareResult> refine_from(const cv::Mat& image, const core::CameraModel& camera,
                                        double alpha0_rad, FlareMethod method, const SunHint& sun,
                                        FlareVerifier* verifier);

  const FlareConfig& config() const { return cfg_; }

 private:
  explicit FlareDetector(const FlareConfig& cfg) : cfg_(cfg) {}
  // The window / candidates / fit loop from alpha0: sets r's alpha, converged, iterations and
  // sun radius; cands_ keeps the last pass's candidates. Returns how many the last pass fitted.
  int fit_passes(const cv::Mat& image, const Eigen::Vector2d& c, double alpha0_rad,
                 const SunHint& sun, FlareResult& r);
  // A result with the method, principal point, window width, the initial (and so far final)
  // alpha and the mask's size set; nothing searched yet.
  FlareResult new_result(const cv::Mat& image, const core::CameraModel& camera, double alpha0_rad,
                         FlareMethod method) const;
  // Rejects candidates near exclusions and the sun; returns the sun radius found [px].
  double reject_near_bright(const SunHint& sun, int image_width);
  // Large faint ghosts (FlareConfig coarse_*): candidates of a wider window about the final line
  // at coarse resolution, appended to cands_ unless a full-resolution candidate covers them.
  // They do not steer the line; they are verified and masked like the others.
  void add_coarse_candidates(const cv::Mat& image, const Eigen::Vector2d& c, double alpha_rad,
                             double window_width_px, const SunHint& sun);
  // The accepted candidates at least cfg.rim_fit_min_radius_px large re-measured from their rims
  // (GhostRimFitter): centre, radius and mask radius of the circle when one fits.
  void measure_rims(const cv::Mat& image);

  FlareConfig cfg_;
  WindowStrip strip_;
  WindowStrip coarse_strip_;
  std::array<ScratchBuffer, 4> coarse_levels_;  // the wide window's box at 1/2 .. 1/16
  CandidateExtractor extractor_;
  std::vector<FlareCandidate> coarse_cands_;
  std::vector<ExclusionDisc> coarse_exclusions_;
  ImageDirectionSearch search_;
  GhostRimFitter rim_;
  std::vector<FlareCandidate> cands_;
  std::vector<ExclusionDisc> exclusions_;
  std::vector<WeightedPoint> points_;
};

// Draws the result on a copy of `image` scaled to `out_width` px wide (BGR, grey levels
// quantised to 64 to keep PNGs small): the initial line (red), the window edges and final line
// (green), the sun (orange), candidates by reject reason (yellow accepted, magenta blooming,
// orange sun disk, light blue elongated, dark blue clutter, grey off the line) and the declared
// flares (thick red).
cv::Mat draw_flare_overlay(const cv::Mat& image, const FlareResult& r, int out_width);

}  // namespace aotrack::flare
