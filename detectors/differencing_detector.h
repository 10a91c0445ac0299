#pragma once
// The ego-motion-compensated image differencing detector (paper Section IV-A): works against
// sky and terrain.
//
//  1. Registration: the previous frame is mapped into the current one by the infinite
//     homography H = K R K^-1 of the IMU rotation between the two frames, refined from the
//     images (detectors/frame_registration.h), and warped block-wise (detectors/block_warp.h).
//     The registration ignores the flare masks unless register_outside_flares: the filter then
//     changes nothing away from its flares.
//  2. Flares: both frames' flare masks (the previous one moved with H), grown by
//     flare_margin_px, are filled with the same content in both frames (the current frame's
//     pixels), so flares that move with the attitude leave no difference and do not raise
//     the noise estimate. Detections inside the current flare mask are removed as well.
//  3. Min-max difference with tolerance r: bright = I - max_r(P), dark = min_r(P) - I, P the
//     registered previous frame and max_r / min_r over a (2r+1)^2 window. A pixel responds only
//     if it is brighter (darker) than everything near it in the previous frame: residual
//     misregistration and terrain parallax up to r px leave no response, and the trailing copy
//     of a moving object leaves none either.
//  4. Noise-adaptive threshold per tile from |I - P| (detectors/tile_noise.h,
//     kAbsoluteDifference): textured or parallax-ridden tiles get a higher threshold; with a sky
//     mask, sky and ground pixels are estimated separately and ground thresholds are raised by
//     ground_factor. A second estimate from the upper tail of the response itself
//     (response_k_sigma) raises the threshold of tiles where parallax beyond the tolerance
//     leaves many responding pixels. Tiles with too many responding pixels are dropped as
//     clutter.
//  5. Connected components and grouping (detectors/blob_extractor.h).
//  6. Structure test (min_structure_ratio): a blob whose peak response is small against the
//     grey-level range the registered previous frame had within the tolerance window at the
//     peak is dropped: thin cloud strips and sharp edges change their sampled grey level under
//     sub-pixel motion without anything having moved.
//
// Not handled: parallax larger than the tolerance (near terrain at low altitude), and objects
// that move less than about their own size plus r between the frames (a collision course
// keeps the bearing constant: that case is the morphological detector's).
//
// Threading: immutable detector, shareable; one DifferencingState per camera (buffers and the
// registration's pyramid cache), not shared between concurrent callers. Parallelism inside a
// call uses TBB tasks in the caller's arena.

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "core/camera.h"
#include "core/detection.h"
#include "core/result.h"
#include "detectors/blob_extractor.h"
#include "detectors/block_warp.h"
#include "detectors/detector_params.h"
#include "detectors/frame_registration.h"
#include "detectors/tile_noise.h"

namespace aotrack::detectors {

// One frame as the differencing detector sees it.
struct DiffFrame {
  cv::Mat image;       // CV_8UC1
  cv::Mat flare_mask;  // CV_8UC1, non-zero = flare; or empty
  cv::Mat sky_mask;    // CV_8UC1, non-zero = sky; or empty (used for the current frame only)
  std::int64_t id = -1;  // frame id for caches (-1: unknown)
};

struct DifferencingReport {
  RegistrationResult registration;
  BlockWarpPlan warp;
  double valid_fraction = 0.0;  // of the frame: inside the previous frame and outside flares
  double flare_filled_fraction = 0.0;
  BlobCounts counts;
  int removed_by_flare_mask = 0;
  int rejected_structure = 0;  // blobs failing the structure test (min_structure_ratio)
  int tiles_raised = 0;  // tile classes whose threshold the response-based estimate raised
  int detections = 0;
};

struct DifferencingState {
  FrameRegistration registration;
  cv::Mat warped;      // previous frame registered to the current one
  cv::Mat valid;       // CV_8U: inside the previous frame and not flare-filled
  cv::Mat fill;        // CV_8U: flare-filled pixels
  cv::Mat fill_prev;   // previous flare mask moved into the current frame
  cv::Mat absdiff;     // |I - P|
  cv::Mat bright;      // I - max_r(P), 0 where not valid
  cv::Mat dark;        // min_r(P) - I, 0 where not valid
  cv::Mat envelope;    // max(bright, dark)
  std::vector<std::vector<std::uint8_t>> rows;  // per band scratch
  TileNoiseMap noise;
  TileNoiseMap noise_response;
  BlobExtractor blobs;
};

// The min-max difference of rows [y0, y1) (step 3 above), fused in one pass: |I - P|,
// bright = I - max_r(P), dark = min_r(P) - I (both 0 where `valid` is 0 or the polarity is
// off) and response = max(bright, dark). Equal to cv::absdiff, cv::dilate / cv::erode with a
// (2r+1)^2 rectangle and cv::subtract. `rows` is scratch. All images CV_8UC1 of one size.
void min_max_difference(const cv::Mat& cur, const cv::Mat& prev, const cv::Mat& valid, int r,
                        int y0, int y1, bool want_bright, bool want_dark, cv::Mat& absdiff,
                        cv::Mat& bright, cv::Mat& dark, cv::Mat& response,
                        std::vector<std::uint8_t>& rows);

class DifferencingDetector {
 public:
  // Precondition: params.validate() is empty.
  explicit DifferencingDetector(const DifferencingParams& params);

  const DifferencingParams& params() const { return params_; }

  // R_current_previous maps previous-camera-frame vectors into the current camera frame
  // (detectors/infinite_homography.h: camera_rotation_between). Both images must match the
  // camera's size. Detections are written to `out` (cleared first), strongest first.
  core::Result<DifferencingReport> detect(const DiffFrame& current, const DiffFrame& previous,
                                          const core::CameraModel& camera,
                                          const Eigen::Matrix3d& R_current_previous,
                                          DifferencingState& state,
                                          std::vector<core::Detection>& out) const;

 private:
  // Both frames' flare regions (the previous one warped by H, grown by flare_margin_px) filled
  // with the current frame's content, so that they difference to nothing.
  void fill_flares(const DiffFrame& current, const DiffFrame& previous, const Eigen::Matrix3d& H,
                   DifferencingReport& report, DifferencingState& st) const;
  DifferencingParams params_;
  cv::Mat margin_kernel_;
};

}  // namespace aotrack::detectors
