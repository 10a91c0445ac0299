#pragma once
// The paper's evaluation of the lens flare detection (Section III, Fig. 8-11) over simulated
// sequences with truth (`aotrack eval flare`). For each selected frame with ghosts (truth/
// flare.csv), the flare stage runs from the frame's measured meta, and again with one input
// perturbed at a time; the angular error |alpha - alpha_true| is summarised as median, q25, q75
// and q95 for:
//   - the window width w (Fig. 8), in pixels at the paper's 3296 px width (scaled to the frames);
//   - the sun-based against the image-based direction, with the cost per frame (Fig. 9);
//   - offsets of the time, the date, the latitude, longitude and altitude (Fig. 10), and of roll,
//     pitch and yaw (Fig. 11): the error of the prediction alone ("initial") and after the
//     refinement ("final") show how far the refinement compensates.
// Separately it runs every frame of the sequences in order through the stage with temporal
// verification (one verifier per camera) and counts intruders inside the window that were
// declared a flare (truth/visibility.csv).
//
// Single-threaded (OpenCV may use its own threads inside filters unless set to one).

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/result.h"

namespace aotrack::eval {

struct FlareEvalOptions {
  std::vector<std::filesystem::path> sequences;
  std::filesystem::path out_dir;
  int max_frames = 300;        // frames with ghosts to evaluate, spread evenly over all; 0 = all
  int min_ghosts = 2;          // a frame counts as a flare frame with at least this many ghosts
  // ... and with the sun at least this visible through cloud (truth/flare.csv sun_visible; the
  // ghosts are scaled by it, a sun behind a cloud makes none). Files without the column: all.
  double min_sun_visible = 0.5;
  bool intruder_check = true;  // the sequential pass with verification
  std::vector<double> widths_px = {40, 60, 80, 100, 120, 150, 200, 250, 300};
  std::vector<double> time_offsets_min = {-30, -20, -10, -5, -2, 0, 2, 5, 10, 20, 30};
  std::vector<double> date_offsets_days = {-60, -30, -14, -7, 0, 7, 14, 30, 60};
  std::vector<double> position_offsets_km = {-200, -100, -50, 0, 50, 100, 200};
  std::vector<double> altitude_offsets_m = {-2000, -1000, -500, 0, 500, 1000, 2000, 5000};
  std::vector<double> attitude_offsets_deg = {-6, -5, -4, -3, -2, -1, 0, 1, 2, 3, 4, 5, 6};
  std::function<void(const std::string&)> progress;  // a line per step; empty: silent

  std::vector<std::string> validate() const;
};

// Quantiles of a set of angular errors [deg].
struct ErrorStats {
  int n = 0;
  double median = 0, q25 = 0, q75 = 0, q95 = 0, max = 0;
  double converged_fraction = 0;  // of the runs behind these errors
};

struct SweepPoint {
  double x = 0;        // the offset or width, in the sweep's unit
  ErrorStats initial;  // prediction only (no refinement)
  ErrorStats final;    // after the refinement
};

struct Sweep {
  std::string name;  // "width", "time", "date", "latitude", ...
  std::string unit;  // "px @3296", "min", "days", "km", "m", "deg"
  std::vector<SweepPoint> points;
};

struct FlareEvalResult {
  int frames = 0;                      // flare frames evaluated
  int candidates_frames = 0;           // flare frames available
  int sun_hidden_frames = 0;           // frames with enough ghosts but the sun behind cloud
  std::vector<std::string> sequences;  // names with their frame counts
  std::vector<Sweep> sweeps;           // width, time, date, latitude, longitude, altitude,
                                       // roll, pitch, yaw
  ErrorStats sun;                      // sun-based at w = 120 (reference)
  ErrorStats image;                    // image-based at w = 120
  int image_used_sun_blob = 0;         // image-based runs that found the sun blob
  int sun_observed = 0;                // sun-based runs that found the sun disk near its prediction
  int image_sweep_only = 0;            // image-based runs without it (the sweep)
  double sun_ms_median = 0, image_ms_median = 0;  // stage CPU time per frame [ms]
  double sun_ms_q95 = 0, image_ms_q95 = 0;
  // Sequential pass.
  long intruder_in_window_frames =
      0;                             // (frame, intruder) pairs with the intruder inside the window
  long intruder_declared_flare = 0;  // of those, declared a flare (or under the mask)
  long intruder_declared_off_ghost = 0;  // of those, by a flare on no true ghost
  std::vector<std::string> intruder_hits;  // "sequence frame N intruder X: why", one per pair
  long sequential_frames = 0;
  long declared_flares = 0;     // flares declared over the sequential pass
  long declared_on_ghosts = 0;  // of those, within a ghost's radius (+ 3 px) of a true ghost
  std::string markdown;
  nlohmann::json json;
};

// Writes flare_eval.md, flare_eval.json and the figures (fig8_width.png, fig9_methods.png,
// fig10_*.png, fig11_*.png) into out_dir. Errors name the sequence and file.
core::Result<FlareEvalResult> run_flare_evaluation(const FlareEvalOptions& options);

// Quantiles by linear interpolation between order statistics; n = 0 gives zeros.
ErrorStats error_stats(std::vector<double> errors_deg);

}  // namespace aotrack::eval
