#pragma once
// From a thresholded 8-bit response to blobs: candidate pixels per tile, clutter rejection,
// connected components (8-connectivity) and grouping of nearby components.
//
// 1. Candidates: in every tile of the noise map (TBB tasks), the pixels whose response exceeds
//    the tile's threshold for their class. A row of a tile is skipped at once when its maximum
//    is below both class thresholds. A tile with more candidates than
//    max_tile_fraction x its area is clutter: its candidates are dropped and counted.
// 2. Connected components, sparse: union-find over the candidate list through a label image of
//    the frame size that is zero between calls (only candidate pixels are written, and reset
//    afterwards), so the cost grows with the candidates, not with the frame.
// 3. Blob statistics: area, box, peak pixel and value, centroid weighted by
//    (response - tile median).
// Components of several responses (dark and bright) are pooled with add(); finish() groups
// them (non-maximum suppression with merging: in order of decreasing score, every component
// whose box lies within merge_radius_px of a stronger kept one is merged into it), applies the
// area and elongation limits and keeps the max_detections strongest.
//
// Threading: one BlobExtractor per concurrent caller; its buffers are reused between calls.

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "core/detection.h"
#include "detectors/detector_params.h"
#include "detectors/tile_noise.h"

namespace aotrack::detectors {

struct Blob {
  core::PixelBox box;
  int area_px = 0;
  int peak_x = 0;
  int peak_y = 0;
  float peak = 0.0f;    // response at the peak [DN]
  float median = 0.0f;  // noise median at the peak's tile [DN]
  float sigma = 1.0f;   // noise sigma there [DN]
  double sum_w = 0.0;   // centroid weights
  double sum_wx = 0.0;
  double sum_wy = 0.0;
  core::Polarity polarity = core::Polarity::kDark;
  double score() const { return (peak - median) / sigma; }
};

struct BlobCounts {
  long candidates = 0;      // above-threshold pixels kept
  long clutter_pixels = 0;  // above-threshold pixels dropped in clutter tiles
  int clutter_tiles = 0;
  int components = 0;       // connected components before grouping
  int rejected_shape = 0;   // groups outside the area / elongation limits
  int dropped_over_max = 0; // groups beyond max_detections
};

class BlobExtractor {
 public:
  // Starts a frame of the given size (allocates the label image on the first call or when the
  // size changes).
  void begin(cv::Size frame_size);
  // Components of one response. class_mask: CV_8UC1 or empty, as given to the noise map.
  void add(const cv::Mat& response, const cv::Mat& class_mask, const TileNoiseMap& noise,
           const BlobParams& params, core::Polarity polarity);
  // Groups, filters and returns the blobs, strongest first (valid until the next begin()).
  const std::vector<Blob>& finish(const BlobParams& params);
  const BlobCounts& counts() const { return counts_; }

 private:
  struct Candidate {
    int x;
    int y;
    float value;
    float weight;
    int tile;
    int cls;
  };
  void components(const TileNoiseMap& noise, core::Polarity polarity);
  int find(int i);

  cv::Mat labels_;  // CV_32S, candidate index + 1 at candidate pixels, 0 elsewhere
  std::vector<std::vector<Candidate>> per_tile_;
  std::vector<long> tile_count_;  // above-threshold pixels per tile (clutter when > kept)
  std::vector<Candidate> cand_;
  std::vector<int> parent_;
  std::vector<int> root_blob_;
  std::vector<Blob> blobs_;
  std::vector<Blob> kept_;
  std::vector<int> order_;
  std::vector<char> absorbed_;
  std::vector<std::vector<int>> grid_;
  BlobCounts counts_;
};

}  // namespace aotrack::detectors
