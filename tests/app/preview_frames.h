#pragma once
// Test helper: a camera frame for the preview tests, 2000x1000 grey with the sky above row 400.

#include "pipeline/frame_chain.h"

namespace aotrack::test {

inline pipeline::CameraFrame frame_with_sky() {
  pipeline::CameraFrame cf;
  cf.present = true;
  cf.image = cv::Mat(1000, 2000, CV_8UC1, cv::Scalar(128));
  cf.sky = cv::Mat::zeros(1000, 2000, CV_8UC1);
  cf.sky.rowRange(0, 400).setTo(255);  // horizon at row 400
  return cf;
}

}  // namespace aotrack::test
