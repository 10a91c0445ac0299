#pragma once
// Fast warp of the previous frame into the current one for a near-identity homography.
//
// cv::warpPerspective is slow on an 8 MP frame and barely scales with threads. Between
// two frames 0.1 s apart the homography is a translation of a few pixels plus a tiny rotation
// and perspective change, so the frame is cut into square blocks and each block is shifted by
// the exact displacement of its centre, with bilinear interpolation at 1/16 px (16-bit integer
// arithmetic, vectorised). Blocks form a quadtree: a 128 px block whose displacement at a
// corner differs from its centre's by more than `tolerance_px` is split in four, down to 8 px
// (the deviation is affine to first order, so the corners bound it). Near the principal point
// blocks stay large; toward the corners, where yaw and pitch change the local scale, they
// shrink. Where even 8 px blocks exceed the tolerance it is reported in max_error_px.
//
// Pixels whose source lies outside the previous frame take the current frame's value (so they
// difference to zero) and are cleared in `valid`.
// Threading: block rows run as TBB tasks; output buffers are the caller's (reused when sized).

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace aotrack::detectors {

struct BlockWarpPlan {
  double tolerance_px = 0.1;  // the subdivision criterion
  int min_block_px = 128;     // smallest block used
  int blocks = 0;             // blocks used
  double max_error_px = 0.0;  // largest deviation from the exact homography [px]
};

// H maps previous pixels to current pixels. Statistics of the subdivision the warps will use.
BlockWarpPlan plan_block_warp(const Eigen::Matrix3d& H, cv::Size size, double tolerance_px);

// previous, current: CV_8UC1, same size. warped and valid (CV_8UC1, 255 = source inside the
// previous frame) are (re)allocated when not of that size.
void block_warp(const cv::Mat& previous, const cv::Mat& current, const Eigen::Matrix3d& H,
                const BlockWarpPlan& plan, cv::Mat& warped, cv::Mat& valid);

// A mask (CV_8UC1) moved the same way, nearest pixel; outside the source: 0.
void block_warp_mask(const cv::Mat& mask, const Eigen::Matrix3d& H, const BlockWarpPlan& plan,
                     cv::Mat& warped);

}  // namespace aotrack::detectors
