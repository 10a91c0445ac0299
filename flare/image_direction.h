#pragma once
// The image-only estimate of the flare direction (paper Section II-A.1), used when a frame has
// no usable meta. Cheaper than the paper's one extraction per sampled angle: the image is
// thresholded once (downsampled), its candidates are measured once, and the sweep over alpha
// only counts weighted candidates inside each window, first in coarse steps over [0, 180 deg),
// then in fine steps around the best. When the sun is in the frame (a large, compact, saturated
// blob), the line from it through the principal point is a strong prior: the sweep is limited to
// a range about that line.
//
// Not thread-safe (keeps its buffers); one per stage.

#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "flare/flare_candidates.h"
#include "flare/flare_config.h"

namespace aotrack::flare {

struct SunBlob {
  Eigen::Vector2d centre_px{0, 0};  // [px]
  double radius_px = 0.0;           // radius of a disc of the blob's area [px]
  double area_px = 0.0;             // [px^2]
};

struct DirectionEstimate {
  double alpha_rad = 0.0;       // [0, pi)
  double score = 0.0;           // weighted candidate count in the best window
  bool found = false;           // some candidate supported the chosen line (or a sun blob)
  std::optional<SunBlob> sun;   // the sun, when found in the image
  bool used_sun_prior = false;  // the sweep was limited to the sun blob's line
  int candidates = 0;           // global candidates the sweep used
};

// Soft count of candidates in the window of half width `half_width_px` about the line at alpha
// through c: sum of weight * (1 - (offset / half_width)^2) over those inside.
double window_score(const std::vector<FlareCandidate>& cands, const Eigen::Vector2d& c,
                    double alpha_rad, double half_width_px);

// The best alpha over [from, to] (radians, to > from, may pass pi) in steps of `step`.
double sweep_best(const std::vector<FlareCandidate>& cands, const Eigen::Vector2d& c,
                  double from_rad, double to_rad, double step_rad, double half_width_px,
                  double* best_score);

// Finds the saturated blob with the largest inscribed disc among the solid ones (inscribed radius
// >= 0.65 x the radius of a disc of its area) at least `min_area_px` [px^2] large, in a CV_8UC1
// image downsampled by `scale`; nullopt when there is none.
// The buffers keep their memory between calls of the same image size.
struct SunBlobBuffers {
  cv::Mat sat, mask, labels, stats, centroids, dist;
};
std::optional<SunBlob> find_sun_blob(const cv::Mat& small, double scale, int saturation,
                                     double min_area_px, SunBlobBuffers& buf);

class ImageDirectionSearch {
 public:
  // image: CV_8UC1; c: principal point [px]; window_width_px: w at this image size.
  DirectionEstimate search(const cv::Mat& image, const Eigen::Vector2d& c, const FlareConfig& cfg,
                           double window_width_px);
  // The same candidates, swept only over alpha_center +- range (coarse, then fine steps): the
  // sun path's search when the window about the predicted line finds nothing.
  DirectionEstimate search_near(const cv::Mat& image, const Eigen::Vector2d& c,
                                const FlareConfig& cfg, double window_width_px,
                                double alpha_center_rad, double range_rad);
  // The sun's disk (find_sun_blob's test, downsampled as in search) within radius_px of near_px
  // (the sun's predicted image), searched in that region of the image only; nullopt when none.
  std::optional<SunBlob> find_sun_near(const cv::Mat& image, const Eigen::Vector2d& near_px,
                                       double radius_px, const FlareConfig& cfg);
  // The global candidates of the last search (after sun and blooming rejection).
  const std::vector<FlareCandidate>& candidates() const { return cands_; }

 private:
  // Downsampling, the sun blob and the global candidates with their rejections, into est/cands_.
  void extract_global(const cv::Mat& image, const FlareConfig& cfg, DirectionEstimate& est);
  // The sun's disk is tested at 1/8 resolution: averaging 64 pixels keeps the solid saturated disk
  // saturated, but not sun glint on water or bright cloud texture, whose saturated pixels are
  // scattered. Three halvings.
  static constexpr int kSunFactor = 8;
  CandidateExtractor extractor_;
  std::array<cv::Mat, 3> halves_;  // the image at 1/2, 1/4, 1/8
  cv::Mat small_;                  // the global candidates' image (a header of one of the above)
  SunBlobBuffers sun_buf_;
  std::array<cv::Mat, 3> near_halves_;  // find_sun_near's region at 1/2, 1/4, 1/8
  SunBlobBuffers near_buf_;
  std::vector<FlareCandidate> cands_;
  std::vector<ExclusionDisc> exclusions_;
};

}  // namespace aotrack::flare
