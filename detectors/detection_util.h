#pragma once
// Helpers both detectors share: input checks, masks, and blob -> detection.

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

#include "core/camera.h"
#include "core/detection.h"
#include "detectors/blob_extractor.h"

namespace aotrack::detectors {

// Empty when `image` is a non-empty CV_8UC1 frame of the camera's size; else what is wrong.
std::string check_frame(const cv::Mat& image, const core::CameraModel& camera, const char* name);
// Empty when `mask` is empty or CV_8UC1 of the image's size; else what is wrong.
std::string check_mask(const cv::Mat& mask, const cv::Mat& image, const char* name);

// A detection from a blob: centroid, unit ray through the camera model (the pinhole ray when
// undistortion fails), box, contrast (the peak response), noise and score.
core::Detection detection_from_blob(const Blob& b, const core::CameraModel& camera,
                                    core::DetectorId id);

// Whether a detection falls in a mask (non-zero at its peak pixel or its rounded centroid).
// An empty mask contains nothing.
bool in_mask(const cv::Mat& mask, const core::Detection& d);

// Robust spread (Q75 - Q25) / 1.349 [DN] (a Gaussian's sigma; a quarter of the ring may be
// something else, such as the edge of a cloud strip next to an aircraft) of `image` over the
// ring between `gap` and gap + width px outside a box, counting only pixels where `valid` is
// non-zero (all when empty); negative when fewer than 16 pixels qualify. `hist` is a
// caller-owned scratch.
double ring_spread(const cv::Mat& image, const cv::Mat& valid, const core::PixelBox& box, int gap,
                   int width, std::array<std::uint32_t, 256>& hist);

// The q-quantile [DN] of `image`'s valid pixels in the window, clipped to the frame; negative
// when none qualifies. `hist` is a caller-owned scratch.
double quantile_in(const cv::Mat& image, const cv::Mat& valid, const cv::Rect& window, double q,
                   std::array<std::uint32_t, 256>& hist);
// The darkest (or brightest) valid pixel of `image` in the window, clipped to the frame; -1 when
// none qualifies.
int extreme_in(const cv::Mat& image, const cv::Mat& valid, const cv::Rect& window, bool darkest);
// max - min [DN] of `image` over the (2r+1)^2 window centred on (x, y), clipped to the frame,
// counting only pixels where `valid` is non-zero (all when empty); 0 when none qualifies.
int local_range(const cv::Mat& image, const cv::Mat& valid, int x, int y, int r);
// The same over a window, clipped to the frame.
int range_in(const cv::Mat& image, const cv::Mat& valid, const cv::Rect& window);

// The full-width band of rows of a CV_8U mask that hold a non-zero pixel; empty when none.
cv::Rect nonzero_rows(const cv::Mat& mask);

}  // namespace aotrack::detectors
