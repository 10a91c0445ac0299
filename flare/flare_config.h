#pragma once
// Configuration of the lens flare stage (paper Section II): window, candidate extraction,
// refinement, image-only fallback, temporal verification and mask. Plain values with defaults
// tuned at the paper's reference resolution (3296 px wide, 8 MP); the `*_px` sizes are given at
// that reference width and scaled with the image width by `scaled(...)` at run time, areas with
// its square. validate() names every violated constraint; the YAML loader in config/ will fill
// and validate this struct.

#include <string>
#include <vector>

namespace aotrack::flare {

struct FlareConfig {
  // --- geometry -------------------------------------------------------------------------------
  double reference_width_px = 3296.0;  // image width at which the *_px values below hold
  double window_width_px = 120.0;      // w of eq. (1) at the reference width [px]

  // --- candidates (Section II-B) ----------------------------------------------------------------
  int threshold_block_px = 41;       // adaptive-threshold mean window at reference width [px]
  double threshold_offset = 6.0;     // a pixel is bright when > local mean + offset [grey levels]
  int opening_px = 3;                // square structuring element of the opening [px], odd
  // The threshold tests the image averaged over this box [px at the reference width; odd, at
  // least 3 when scaled; 1: the raw image]: a matched filter for a disc, so that a faint ghost
  // (Table I's M: 5.8 px across at 1648 px, ~8 grey levels) clears the offset as one blob instead
  // of noise-riddled pieces that the opening removes.
  int threshold_smooth_px = 5;
  double min_area_px = 12.0;         // smallest candidate area at reference width [px^2]
  double max_area_px = 12000.0;      // larger components are blooming [px^2]
  double max_elongation = 5.5;       // sqrt of the second-moment eigenvalue ratio; above: streak
  double clutter_radius_px = 80.0;   // a candidate with more than clutter_max_neighbours other
  int clutter_max_neighbours = 3;    //   components this close is texture (glint), not a ghost
  int saturation_level = 250;        // grey level counted as saturated (8-bit)
  double blooming_margin_px = 40.0;  // candidates this close to a blooming area are rejected [px]
  double sun_disk_min_area_px = 10000.0;  // a saturated blob this large may be the sun [px^2]
  double sun_exclusion_factor = 1.1;      // reject candidates within this x the sun-blob radius

  // Large faint ghosts: a ghost tens of px across at a few grey levels holds the full-resolution
  // box mean inside it and is not found; a moving one still leaves differences at its rim. After
  // the refinement, a window coarse_window_factor x w wide about the final line is searched at
  // 1/coarse_factor resolution (coarse_downsample at the reference width, the nearest power of
  // two elsewhere; 1 turns it off) with a box of coarse_block_px and an offset of
  // coarse_threshold_offset (coarse pixels, where the noise is f times lower). Components from
  // coarse_min_area_px to coarse_max_area_px not covered by a full-resolution candidate join
  // the candidates (not the fit).
  int coarse_downsample = 8;
  double coarse_window_factor = 3.0;
  int coarse_block_px = 41;               // [coarse px], odd
  double coarse_threshold_offset = 2.0;   // [grey levels]
  double coarse_min_area_px = 2400.0;     // at the reference width [px^2]
  double coarse_max_area_px = 200000.0;   // at the reference width [px^2]

  // A ghost that straddles a change of background (the bright haze over the horizon raises the
  // threshold's local mean over its upper part) or is wider than the window leaves a component
  // that is only part of it, centred tens of px from the ghost's centre. Accepted candidates at
  // least this large (2 sqrt(lambda_max), at the reference width; at least 6 px) are measured
  // again from their rim, the steepest outward drop along rays from the centroid: centre and
  // radius of the circle fitted to it when one fits (GhostRimFitter). After the line fit, so
  // alpha does not change. 0 turns it off.
  double rim_fit_min_radius_px = 16.0;

  // --- refinement -------------------------------------------------------------------------------
  double alpha_threshold_deg = 0.5;  // iterate while |alpha - alpha_new| exceeds this
  int max_iterations = 6;            // of the window / candidates / fit loop
  // A candidate that one edge of the window cuts has its centroid pulled inward by the cut, and
  // clutter crossing the window (a cloud's edge, a ridge) drags the line toward itself a little
  // more each pass: the window walks along it. Such candidates weigh this much in the fit (1: as
  // any other; 0: not at all, which also loses the far ghosts a large attitude error leaves
  // half outside the window). 0..1.
  double cut_fit_weight = 0.25;
  double huber_delta_px = 12.0;      // Huber scale of the perpendicular residual [px]
  double max_step_deg = 8.0;         // largest change of alpha accepted from one fit
  int min_fit_candidates = 2;        // fewer candidates: keep alpha, report not converged

  // --- image-only fallback (Section II-A.1) -----------------------------------------------------
  double coarse_step_deg = 3.0;      // first sweep over [0, 180)
  double fine_step_deg = 0.25;       // second sweep, +- one coarse step around the best
  // The global candidates are extracted at 1/this resolution at the reference width, 1/(this x
  // width / reference width) at others, rounded to a power of two (fallback_factor): at 1/4 of
  // 3296 px, as at 1/2 of 1648 px, a ghost of the smallest kind is still ~3 px across.
  int fallback_downsample = 4;
  double sun_prior_range_deg = 6.0;  // with a sun blob, sweep only +- this around its line
  // Ghosts need a light source: without meta, a frame is searched only when it shows the sun's
  // disk (light_source_min_area_px; one cut by the frame's edge counts). A saturated region at the
  // edge that is not solid (the sun's halo, bright cloud; their inscribed-radius ratios overlap
  // on the AOT frames) is not taken as evidence. Off: the paper's image-only search on every
  // frame.
  bool image_needs_light_source = true;
  // The disk must be at least this large to count as the light source [px^2 at the reference
  // width]: the sun blooms to hundreds of pixels across, well above the saturated cumulus tops
  // that pass the solidity test (the AOT frames' areas in docs/flare.md).
  double light_source_min_area_px = 14000.0;
  // Sun path: when the sun's predicted image lies in the frame and the window about its line
  // gives no converged line (an attitude error, mostly yaw, turns the line fast when the sun is
  // near the image centre), sweep +- this about the predicted line as the image-only search
  // does and refine from the best; kept when it converges on at least as many candidates.
  // 0 turns it off.
  double sun_search_range_deg = 20.0;
  // Sun path: when the sun's predicted image lies within this angle of the frame, its disk (a
  // large, solid, saturated blob: the image-only path's test) is looked for within this angle of
  // the prediction; when found, the line starts from the observed sun through the principal
  // point, and the observed sun is the reference of the position along the line. An attitude
  // error, yaw above all, moves the predicted sun image by about the error's angle while it
  // turns the line by several times that when the sun is near the image centre. 0 turns it off.
  // 0..45.
  double sun_snap_deg = 6.0;
  // Sun path: a lens makes ghosts only of a sun in or near its field of view. When the frame's
  // sun lies more than this outside the field of view (CameraModel::angle_outside_fov; behind
  // the camera is always beyond), the stage searches nothing, declares no flare and reports
  // `searched = false`: without it, bright cloud blobs on the (meaningless) predicted line of a
  // sun behind the aircraft were declared flares in level flight, and their masks blinded the
  // detectors there. 180 searches always. 0..180.
  double max_sun_outside_fov_deg = 30.0;

  // --- verification over time -------------------------------------------------------------------
  double accept_distance_px = 25.0;  // a flare lies at most this far from the final line [px]
  int verify_min_frames = 3;         // frames a candidate must persist to be declared a flare
  double verify_gate_px = 6.0;       // distance from the line-predicted position accepted [px]
  double verify_gate_motion_fraction = 0.2;  // plus this fraction of the predicted motion
  double verify_max_offset_drift_px = 12.0;  // drift of the offset from the line over a track [px]
  // Both the gate and the drift limit grow by this fraction of the smaller of the track's and the
  // candidate's radius: a large faint ghost's centre is measured from whatever part of it stands
  // above the noise and jumps by a good part of its radius from frame to frame (a 33 px ghost:
  // ~20 px), while an aircraft-sized candidate (a few px) keeps the tight gate. 0..2
  double verify_gate_radius_fraction = 0.75;
  int verify_max_missed = 2;                 // frames a track may be missing before it is dropped
  // A declared flare seen in h frames may be missing for up to
  // min(verify_max_missed + h / 2, verify_hold_frames) frames, declared meanwhile where its line
  // puts it: a long-verified faint ghost drops below the threshold for a few frames at a time
  // (a faint ghost of a few px seen for tens of frames, then not for a few, then again), and a
  // ghost does not vanish while the sun stays where it is. Each frame held can also hold a mask
  // where the ghost has gone (the sun behind a cloud) or on a verified piece of clutter: more
  // hold, more declarations on true ghosts and more off them (the lens flare evaluation's
  // figures per setting: docs/flare.md). 0..100; below verify_max_missed it is that.
  int verify_hold_frames = 5;
  bool declare_unverified = false;           // single-frame use: declare line-consistent candidates

  // --- mask -------------------------------------------------------------------------------------
  double mask_margin_px = 10.0;  // each flare disc grows by this [px]

  // Every violated constraint, each naming its key, the value and the allowed range; empty when
  // valid.
  std::vector<std::string> validate() const;

  // A length given at the reference width, for an image `width_px` wide.
  double scaled(double length_px, int width_px) const {
    return length_px * static_cast<double>(width_px) / reference_width_px;
  }
  double scaled_area(double area_px, int width_px) const {
    const double s = static_cast<double>(width_px) / reference_width_px;
    return area_px * s * s;
  }
  // An odd size of at least 3 (threshold block, structuring element) for the given width.
  int scaled_odd(int size_px, int width_px) const;
  // fallback_downsample for an image `width_px` wide: 1, 2, 4 or 8.
  int fallback_factor(int width_px) const;
  // coarse_downsample for an image `width_px` wide: 1, 2, 4, 8 or 16.
  int coarse_factor(int width_px) const;
};

}  // namespace aotrack::flare
