// The block-translation warp against cv::warpPerspective, the block-size plan, the mask warp and
// the infinite homography.
#include "detectors/block_warp.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "detectors/infinite_homography.h"
#include "tests/detectors/rotating_scene.h"

namespace aotrack::detectors {
namespace {

TEST(InfiniteHomography, MapsTheImageOfADirectionThroughTheRotation) {
  const core::CameraModel cam = test::aot_like_camera(640, 480);
  const Eigen::Matrix3d R = test::small_rotation(0.01, -0.02, 0.05);
  const Eigen::Matrix3d H = infinite_homography(cam, R);
  const Eigen::Vector3d d0 = Eigen::Vector3d(0.1, -0.05, 1.0).normalized();
  const Eigen::Vector2d p0 = cam.project_pinhole(d0);
  const Eigen::Vector2d p1 = cam.project_pinhole(R * d0);
  EXPECT_NEAR((apply_homography(H, p0) - p1).norm(), 0.0, 1e-9);
  // From attitudes: a yaw of the body to the right moves the scene to the left in a forward
  // camera.
  const Eigen::Matrix3d R_CB = core::R_CB_from_mount({});
  const Eigen::Matrix3d R0 = core::R_BN_from_euler(core::EulerZYX::from_deg(0, 0, 10));
  const Eigen::Matrix3d R1 = core::R_BN_from_euler(core::EulerZYX::from_deg(0, 0, 10.1));
  const Eigen::Matrix3d H2 = infinite_homography(cam, camera_rotation_between(R_CB, R0, R1));
  const Eigen::Vector2d c = apply_homography(H2, {319.5, 239.5});
  EXPECT_NEAR(c.x() - 319.5, -0.1 * 3.14159265 / 180 / 0.48e-3, 0.05);
  EXPECT_NEAR(c.y() - 239.5, 0.0, 1e-6);
}

TEST(BlockWarp, MatchesWarpPerspectiveWithinInterpolationError) {
  test::SceneSpec s;
  s.clouds = true;
  s.terrain = true;
  s.width = 800;
  s.height = 600;
  cv::Mat img32;
  cv::Mat sky;
  test::draw_background(s, img32, sky);
  cv::Mat prev;
  img32.convertTo(prev, CV_8U);
  const core::CameraModel cam = test::aot_like_camera(s.width, s.height);
  for (const Eigen::Matrix3d& R : {test::small_rotation(0.003, -0.004, 0.0),
                                   test::small_rotation(0.002, 0.005, 0.004),
                                   test::small_rotation(0.0, 0.0, 0.02)}) {
    const Eigen::Matrix3d H = infinite_homography(cam, R);
    const BlockWarpPlan plan = plan_block_warp(H, prev.size(), 0.1);
    EXPECT_LE(plan.max_error_px, 0.1 + 1e-9);
    cv::Mat ref;
    cv::Matx33d Hc;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) Hc(r, c) = H(r, c);
    }
    cv::warpPerspective(prev, ref, Hc, prev.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, 0);
    cv::Mat warped;
    cv::Mat valid;
    cv::Mat current(prev.size(), CV_8UC1, cv::Scalar(7));
    block_warp(prev, current, H, plan, warped, valid);
    // Compare where both are inside (away from the edge by 2 px).
    cv::Mat inside;
    cv::erode(valid, inside, cv::Mat::ones(5, 5, CV_8U));
    cv::Mat diff;
    cv::absdiff(warped, ref, diff);
    double mx = 0;
    cv::minMaxLoc(diff, nullptr, &mx, nullptr, nullptr, inside);
    const double mean = cv::mean(diff, inside)[0];
    std::printf("smallest block %d px, model error %.3f px: |block - warpPerspective| mean %.3f max %.0f DN\n",
                plan.min_block_px, plan.max_error_px, mean, mx);
    EXPECT_LT(mean, 0.5);
    EXPECT_LE(mx, 20.0);  // at the sharpest edges 0.1 px and the 1/16 px weights are a few DN
    // Outside the previous frame: the current frame's value, marked invalid.
    cv::Mat outside = valid == 0;
    if (cv::countNonZero(outside) > 0) {
      cv::Mat v;
      cv::compare(warped, 7, v, cv::CMP_NE);
      v.setTo(0, valid);
      EXPECT_EQ(cv::countNonZero(v), 0);
    }
  }
}

TEST(BlockWarp, PlanShrinksBlocksForLargerRotationsAndMaskMovesWithTheImage) {
  const core::CameraModel cam = test::aot_like_camera(2448, 2048);
  const BlockWarpPlan small = plan_block_warp(infinite_homography(cam, test::small_rotation(0.002, 0.002, 0.0)), {2448, 2048}, 0.1);
  const BlockWarpPlan roll = plan_block_warp(infinite_homography(cam, test::small_rotation(0, 0, 0.01)), {2448, 2048}, 0.1);
  EXPECT_GE(small.min_block_px, roll.min_block_px);
  EXPECT_LT(small.blocks, roll.blocks);
  EXPECT_LE(roll.max_error_px, 0.1);

  cv::Mat mask = cv::Mat::zeros(2048, 2448, CV_8UC1);
  cv::circle(mask, {1000, 700}, 20, cv::Scalar(255), -1);
  const Eigen::Matrix3d H = infinite_homography(cam, test::small_rotation(0.0, 0.01, 0.0));
  cv::Mat moved;
  block_warp_mask(mask, H, plan_block_warp(H, mask.size(), 0.1), moved);
  const cv::Moments m = cv::moments(moved, true);
  const Eigen::Vector2d expect = apply_homography(H, {1000, 700});
  EXPECT_NEAR(m.m10 / m.m00, expect.x(), 1.0);
  EXPECT_NEAR(m.m01 / m.m00, expect.y(), 1.0);
}

}  // namespace
}  // namespace aotrack::detectors
