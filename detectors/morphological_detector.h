#pragma once
// The morphological sky detector (paper Section IV-A, after Nussberger et al. 2014):
// close-minus-open split into its two top-hats, so that each detection keeps its polarity:
//   black top-hat B = close(I) - I   (objects darker than the sky around them)
//   white top-hat W = I - open(I)    (brighter objects; lens flares too)
// at full resolution, only inside the sky region (sky mask eroded by sky_margin_px) and
// outside the flare mask. Each response is thresholded against a per-tile robust noise
// estimate (detectors/tile_noise.h), its above-threshold pixels are grouped into connected
// components, and components are merged by non-maximum suppression (detectors/blob_extractor.h).
// The default element is a line pair (detector_params.h): each top-hat is the smaller of those
// with a horizontal and a vertical line, so that cloud strips and the gaps between them, long in
// one direction, give no response. A group is kept only if its peak is most of the grey-level
// range around it (min_peak_fraction: the isolation test, which pieces of larger clouds fail),
// if its contrast stands out against the grey-level spread in a ring around it
// (min_clutter_ratio): cloud protrusions and edge fragments fail that; and only if
// its box is at most max_size_factor times the element's size: a top-hat passes anything thin
// in one direction, so a thin cloud strip (or the sky gap between two) responds along its
// whole length, which a compact object the element was chosen for does not. A band of half
// the element's size along the frame's edge is not searched (the element is cut off there).
//
// Larger targets come from the same steps on a downsampled pyramid, each level adding its own
// size band (MorphologicalParams::pyramid_levels).
//
// Only the rows and columns that hold sky are filtered; the morphology runs in row strips in
// parallel (detectors/strip_morphology.h), bit-identical to cv::morphologyEx.
//
// Threading: the detector is immutable after construction and may be shared; every concurrent
// caller (one per camera) passes its own MorphologicalState, which holds every buffer, reused
// from frame to frame (no allocation in the steady state for a fixed frame size). Parallelism
// inside a call uses TBB tasks in the caller's arena.

#include <array>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "core/camera.h"
#include "core/detection.h"
#include "core/result.h"
#include "detectors/blob_extractor.h"
#include "detectors/detection_util.h"
#include "detectors/detector_params.h"
#include "detectors/strip_morphology.h"
#include "detectors/tile_noise.h"

namespace aotrack::detectors {

// What happened in one call, for logs and evaluation.
struct MorphologicalReport {
  double sky_fraction = 0.0;  // of the frame's pixels that were searched (after margin, flare)
  cv::Rect searched;          // bounding box of the searched pixels
  BlobCounts dark;            // counts of the dark and bright responses, and of the grouping
  BlobCounts bright;
  int removed_by_flare_mask = 0;  // groups whose peak or centroid lies in the flare mask
  int rejected_clutter = 0;       // groups failing the local clutter test
  int rejected_size = 0;          // groups much larger than the element (max_size_factor)
  int rejected_isolation = 0;     // groups failing the isolation test (min_peak_fraction)
  int rejected_tethered = 0;      // tops of masts, poles, trees (reject_tethered)
  // Coarse-level groups without a sharp outline, or dark ones no darker than the sky.
  int rejected_diffuse = 0;
  // Coarse levels (MorphologicalParams::pyramid_levels): levels run, the detections they added,
  // and the finer detections inside a coarse one's box that it replaced (its pieces).
  int levels_run = 0;
  int coarse_detections = 0;
  int coarse_replaced = 0;
  int detections = 0;
};

struct MorphologicalState;

// One coarse level of the pyramid (MorphologicalParams::pyramid_levels): its inputs and the
// detector's buffers at its size.
struct MorphologicalLevel {
  cv::Mat image, sky, flare;
  std::unique_ptr<MorphologicalState> state;
};

// Per-camera state: buffers only.
struct MorphologicalState {
  cv::Mat valid;   // CV_8U: searched pixels
  cv::Mat black;   // CV_8U black top-hat
  cv::Mat white;   // CV_8U white top-hat
  cv::Mat scratch;
  StripMorphology morph;
  TileNoiseMap noise_black;
  TileNoiseMap noise_white;
  BlobExtractor blobs;
  std::array<std::uint32_t, 256> ring_hist{};
  std::vector<MorphologicalLevel> levels;  // coarse levels 1, 2, ...
};

class MorphologicalDetector {
 public:
  // Precondition: params.validate() is empty (checked when the config is loaded).
  explicit MorphologicalDetector(const MorphologicalParams& params);

  const MorphologicalParams& params() const { return params_; }

  // image: CV_8UC1 frame. sky_mask: CV_8UC1 of the same size, 255 (non-zero) = sky, or empty
  // (the whole frame is sky). flare_mask: CV_8UC1, non-zero = flare, or empty. The camera's
  // image size must match. Detections are appended to `out` (cleared first), strongest first.
  // Errors: wrong types or sizes (named).
  core::Result<MorphologicalReport> detect(const cv::Mat& image, const cv::Mat& sky_mask,
                                           const cv::Mat& flare_mask,
                                           const core::CameraModel& camera,
                                           MorphologicalState& state,
                                           std::vector<core::Detection>& out) const;

 private:
  // One level: detections of `image` (that level's; `scale` full-resolution px per pixel)
  // appended to out in full-resolution pixels, rays through `camera`. min_box: the smallest box
  // side kept at this level [its px] (0: all).
  void detect_level(const cv::Mat& image, const cv::Mat& sky_mask, const cv::Mat& flare_mask,
                    const core::CameraModel& camera, int scale, int min_box,
                    MorphologicalState& st, std::vector<core::Detection>& out,
                    MorphologicalReport& report) const;
  MorphologicalParams params_;
  cv::Mat close_kernel_;  // the element (for a line pair: its extent, for the size tests)
  cv::Mat open_kernel_;
  // A line pair's two lines (horizontal, vertical); empty for the other shapes.
  std::array<cv::Mat, 2> close_lines_;
  std::array<cv::Mat, 2> open_lines_;
  cv::Mat margin_kernel_;
};

}  // namespace aotrack::detectors
