#pragma once
// Per-tile robust noise estimate of an 8-bit statistic image, and the threshold it implies.
//
// The region is cut into square tiles; in each tile, every `subsample`-th pixel in both
// directions enters a 256-bin histogram, one per pixel class (class 1 where the class mask is
// non-zero, class 0 elsewhere or without a mask), skipping pixels where the valid mask is zero.
// Quantiles are read from the histogram with linear interpolation inside a bin (each integer
// value spread over [v - 0.5, v + 0.5)), so the estimate is not stuck at whole grey levels.
//
// Models:
//  - kUpperTail (a non-negative response such as a top-hat): median m, sigma = Q(0.8413) - m,
//    threshold = max(min_threshold_dn, m + k_sigma * max(sigma, min_sigma_dn)).
//  - kAbsoluteDifference (|a - b| of two registered frames): sigma = median / 0.6745 (a
//    Gaussian's median absolute value), median reported as 0, threshold =
//    max(min_threshold_dn, k_sigma * max(sigma, min_sigma_dn)).
// Each class's threshold is multiplied by its factor. A tile class with fewer valid samples
// than min_valid_fraction of the tile's samples borrows the median threshold (and sigma) of
// the same class in the 3 x 3 neighbouring tiles, else of the whole frame, else of the other
// class, else the floor.
//
// Threading: estimate() runs tiles as TBB tasks; one TileNoiseMap per concurrent caller.
// Buffers are reused between calls.

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "detectors/detector_params.h"

namespace aotrack::detectors {

enum class NoiseModel { kUpperTail, kAbsoluteDifference };

struct TileStats {
  float median = 0.0f;     // [DN]
  float sigma = 0.0f;      // [DN], >= min_sigma_dn
  float threshold = 0.0f;  // [DN]; a response must exceed it
  int samples = 0;         // valid histogram samples
  bool borrowed = false;   // too few samples: taken from neighbours
};

class TileNoiseMap {
 public:
  // stat: CV_8UC1. valid, class_mask: CV_8UC1 of the same size, or empty (all valid / all
  // class 0). region: clipped to the image; tiles start at its top-left corner.
  void estimate(const cv::Mat& stat, const cv::Mat& valid, const cv::Mat& class_mask,
                const cv::Rect& region, const TileNoiseParams& params, NoiseModel model,
                std::array<double, 2> class_factor = {1.0, 1.0});

  const cv::Rect& region() const { return region_; }
  int tile_px() const { return tile_; }
  int tiles_x() const { return tiles_x_; }
  int tiles_y() const { return tiles_y_; }
  int tile_index(int x, int y) const {
    return ((y - region_.y) / tile_) * tiles_x_ + (x - region_.x) / tile_;
  }
  cv::Rect tile_rect(int index) const;
  const TileStats& stats(int index, int cls) const {
    return stats_[static_cast<std::size_t>(2 * index + cls)];
  }
  // The smallest threshold of either class in a tile (a fast reject for a row of the tile).
  float min_threshold(int index) const;
  // Raises every tile class's threshold to at least `other`'s (same region and tile size);
  // medians and sigmas stay. Returns the number of tile classes raised.
  int raise_thresholds(const TileNoiseMap& other);

 private:
  // estimate()'s steps: one tile's histograms and statistics; the borrowing for tile classes
  // without enough samples (neighbours, frame, other class, floor).
  void estimate_tile(int t, const cv::Mat& stat, const cv::Mat& valid, const cv::Mat& class_mask,
                     const TileNoiseParams& p, NoiseModel model,
                     std::array<double, 2> class_factor);
  void borrow_thresholds(const TileNoiseParams& p, std::array<double, 2> class_factor);
  cv::Rect region_;
  int tile_ = 128;
  int tiles_x_ = 0;
  int tiles_y_ = 0;
  std::vector<std::array<std::uint32_t, 256>> hist_;  // 2 per tile
  std::vector<TileStats> stats_;                      // 2 per tile
  std::vector<float> scratch_;
};

// Interpolated quantile q in [0, 1] of a 256-bin histogram with `total` samples (> 0).
double histogram_quantile(const std::array<std::uint32_t, 256>& hist, std::uint64_t total,
                          double q);

}  // namespace aotrack::detectors
