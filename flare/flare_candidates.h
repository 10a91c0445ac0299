#pragma once
// Flare candidates in the lens flare window (paper Section II-B): adaptive threshold, opening,
// connected components, then each component's centroid, size and shape. Components too large
// to be a ghost (blooming, the sun's disk) are returned as exclusion discs instead, so that the
// halo pieces next to them can be rejected too.
//
// Not thread-safe: an extractor keeps its buffers between calls (no allocation per frame once
// sized). Use one per stage (camera).

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "flare/flare_config.h"
#include "flare/flare_result.h"
#include "flare/flare_window.h"
#include "flare/run_components.h"
#include "flare/scratch_buffer.h"

namespace aotrack::flare {

// A large bright area (blooming or the sun disk) and the disc it rules out [px].
struct ExclusionDisc {
  Eigen::Vector2d centre_px{0, 0};
  double radius_px = 0.0;  // reaches the component's farthest bounding-box corner
  double area_px = 0.0;    // of the component
  bool saturated = false;  // mostly saturated pixels
};

// Candidate-extraction parameters in pixels of one image size (cfg scaled to that width).
struct CandidateParams {
  int block = 41;                     // adaptive-threshold window, odd
  double offset = 6.0;                // above the local mean [grey levels]
  int opening = 3;                    // square element, odd; 1 disables the opening
  int smooth = 5;                     // box averaged over before the test, odd; 1: none
  double min_area = 12.0;             // [px^2]
  double max_area = 12000.0;          // [px^2]
  double sun_disk_min_area = 1500.0;  // [px^2]
  int saturation = 250;
  static CandidateParams from_config(const FlareConfig& cfg, int image_width);
};

class CandidateExtractor {
 public:
  // Thresholds the strip and measures its components. Candidates (reject kNone, or kElongated)
  // go to `candidates`, large bright areas to `exclusions`; both are cleared first. Components
  // below min_area are dropped. Offsets and m are left to the caller.
  void extract(const WindowStrip& strip, const CandidateParams& p,
               std::vector<FlareCandidate>& candidates, std::vector<ExclusionDisc>& exclusions,
               double max_elongation);
  // The same on a whole image downsampled by `scale` (pixel (r, c) covers the image block
  // starting at (c, r) * scale); p is in image pixels and is converted.
  void extract_image(const cv::Mat& grey, double scale, const CandidateParams& p,
                     std::vector<FlareCandidate>& candidates,
                     std::vector<ExclusionDisc>& exclusions, double max_elongation);

 private:
  // Per-component sums over one pass of the runs, in region coordinates.
  struct Moments {
    std::int64_t n = 0, nsat = 0;
    std::int64_t sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
    double sd = 0, sdx = 0, sdy = 0;     // grey level above the local mean, and its moments
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // bounding box, inclusive
    bool first_row = false, last_row = false;  // reaches the region's first / last row
  };
  void threshold(const cv::Mat& grey, const CandidateParams& p, const WindowStrip* strip);
  void open(int size);
  void label_and_measure(const cv::Mat& grey, const CandidateParams& p, const RegionMap& map,
                         std::vector<FlareCandidate>& candidates,
                         std::vector<ExclusionDisc>& exclusions, double max_elongation);

  ScratchBuffer mean_, bin_, tmp_, smooth_;
  RunComponents components_;
  cv::Mat kernel_;
  int kernel_size_ = 0;
  std::vector<Moments> moments_;
};

// Marks as kClutter every candidate (still kNone) with more than `max_neighbours` other
// components (of any reject reason) within `radius_px` of its centre.
void reject_clutter(std::vector<FlareCandidate>& cands, double radius_px, int max_neighbours);

// The weight of a candidate in the line fit and the sweep: grows with its size and contrast.
double component_weight(const FlareCandidate& c, double threshold_offset);

}  // namespace aotrack::flare
