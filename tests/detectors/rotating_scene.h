#pragma once
// Test helper: pairs of frames of one scene seen by a rotating camera, for the differencing
// detector. The scene lives on a canvas in the first camera's pixel coordinates (larger than the
// frame); the second frame is that canvas mapped by the infinite homography of the rotation,
// with optional terrain parallax (ground pixels shifted down by up to `parallax_px` toward the
// bottom of the frame, as nearer ground moves more). Noise is independent per frame.

#include <Eigen/Core>
#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

#include "core/camera.h"
#include "detectors/infinite_homography.h"
#include "tests/detectors/synthetic_scene.h"

namespace aotrack::test {

inline core::CameraModel aot_like_camera(int w, int h) {
  core::Intrinsics k;
  k.width = w;
  k.height = h;
  k.fx = k.fy = 1.0 / 0.48e-3;  // 0.48 mrad per pixel
  k.cx = 0.5 * (w - 1);
  k.cy = 0.5 * (h - 1);
  return core::CameraModel(k, Eigen::Matrix3d::Identity());
}

// Camera rotation (previous camera frame -> current) for small angles about the camera axes.
inline Eigen::Matrix3d small_rotation(double rx, double ry, double rz) {
  return (Eigen::AngleAxisd(rz, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(ry, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rx, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

struct RotatingScene {
  SceneSpec spec;          // size = the frame's; the canvas is `margin` larger on each side
  int margin = 80;
  cv::Mat canvas;          // CV_32F noiseless scene
  cv::Mat canvas_sky;      // CV_8U
  core::CameraModel camera;

  explicit RotatingScene(SceneSpec s, int margin_px = 80) : spec(s), margin(margin_px) {
    SceneSpec c = s;
    c.width = s.width + 2 * margin;
    c.height = s.height + 2 * margin;
    c.horizon_row = (s.horizon_row * s.height + margin) / c.height;
    draw_background(c, canvas, canvas_sky);
    // The lens: a 0.7 px Gaussian point spread (a real camera does not pass pixel-level
    // white texture to the sensor).
    cv::GaussianBlur(canvas, canvas, cv::Size(0, 0), 0.7);
    camera = aot_like_camera(s.width, s.height);
  }

  // Frame seen after rotating by R from the first camera (R = identity: the first frame).
  // parallax_px: ground shift at the bottom row. Returns CV_32F (noiseless) and the sky mask.
  void view(const Eigen::Matrix3d& R, double parallax_px, cv::Mat& img, cv::Mat& sky) const {
    const Eigen::Matrix3d H = detectors::infinite_homography(camera, R);
    const Eigen::Matrix3d Hi = H.inverse();
    cv::Mat mx(spec.height, spec.width, CV_32F);
    cv::Mat my(spec.height, spec.width, CV_32F);
    for (int y = 0; y < spec.height; ++y) {
      for (int x = 0; x < spec.width; ++x) {
        const Eigen::Vector3d q = Hi * Eigen::Vector3d(x, y, 1.0);
        double sx = q.x() / q.z() + margin;
        double sy = q.y() / q.z() + margin;
        const double canvas_horizon = horizon_at(spec, sx - margin) + margin;
        if (parallax_px != 0 && spec.terrain && sy > canvas_horizon) {
          sy -= parallax_px * (sy - canvas_horizon) / (canvas.rows - canvas_horizon);
        }
        mx.at<float>(y, x) = static_cast<float>(sx);
        my.at<float>(y, x) = static_cast<float>(sy);
      }
    }
    cv::remap(canvas, img, mx, my, cv::INTER_CUBIC, cv::BORDER_REFLECT);
    cv::remap(canvas_sky, sky, mx, my, cv::INTER_NEAREST, cv::BORDER_REFLECT);
  }
};

}  // namespace aotrack::test
