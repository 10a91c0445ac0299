// A detection on top of a mast is tethered to the ground; one in free sky, or above a mast that
// stops short of it, is not.
#include "detectors/ground_tether.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

namespace aotrack::detectors {
namespace {

core::Detection detection_at(double x, double y, int size) {
  core::Detection d;
  d.centroid_px = {x, y};
  d.box =
      core::PixelBox{static_cast<int>(x) - size / 2, static_cast<int>(y) - size / 2, size, size};
  return d;
}

struct Scene {
  cv::Mat image{400, 500, CV_8UC1, cv::Scalar(180)};
  cv::Mat sky{400, 500, CV_8UC1, cv::Scalar(255)};
  Scene() {
    image.rowRange(300, 400).setTo(90);  // ground below row 300
    sky.rowRange(300, 400).setTo(0);
  }
};

TEST(GroundTether, AMastTopIsTetheredAFreeTargetIsNot) {
  Scene s;
  cv::circle(s.image, {100, 150}, 4, cv::Scalar(60), -1);         // lamp on a mast
  cv::line(s.image, {100, 150}, {100, 300}, cv::Scalar(120), 2);  // the mast
  cv::circle(s.image, {250, 150}, 4, cv::Scalar(60), -1);         // an aircraft
  cv::circle(s.image, {400, 120}, 4, cv::Scalar(60), -1);         // above a short pole
  cv::line(s.image, {400, 200}, {400, 300}, cv::Scalar(120), 2);
  const TetherParams p;
  EXPECT_TRUE(tethered_to_ground(s.image, s.sky, detection_at(100, 150, 9), p));
  EXPECT_FALSE(tethered_to_ground(s.image, s.sky, detection_at(250, 150, 9), p));
  EXPECT_FALSE(tethered_to_ground(s.image, s.sky, detection_at(400, 120, 9), p));
  // Without a sky mask there is no ground to be tethered to.
  EXPECT_FALSE(tethered_to_ground(s.image, cv::Mat(), detection_at(100, 150, 9), p));
  // Farther above the ground than max_drop_px: not tested, not tethered.
  TetherParams near;
  near.max_drop_px = 50;
  EXPECT_FALSE(tethered_to_ground(s.image, s.sky, detection_at(100, 150, 9), near));
  // At the frame's edge (no sky beside the band to compare with): not tethered.
  EXPECT_FALSE(tethered_to_ground(s.image, s.sky, detection_at(5, 150, 9), p));
}

}  // namespace
}  // namespace aotrack::detectors
