#pragma once
// Test and benchmark helper: synthetic frames with a known flare line. A sky gradient with
// noise, lens flare ghosts at c + m (s - c) on the line from the sun's image s through the
// principal point c, and optionally the sun's saturated disk, a blooming area and an aircraft.
// Header-only so that tests/ and bench/ share it.

#include <Eigen/Core>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

#include "core/angles.h"
#include "core/camera.h"
#include "flare/sun_in_camera.h"

namespace aotrack::test {

struct SyntheticGhost {
  double m = 0.5;           // position along the line: c + m (s - c)
  double radius_px = 12.0;  // [px]
  double intensity = 40.0;  // peak grey levels above the background
};

struct SyntheticBlob {
  Eigen::Vector2d centre_px{0, 0};
  double radius_px = 5.0;
  double intensity = 60.0;  // added grey levels (negative: dark)
};

struct SyntheticScene {
  int width = 3296;
  int height = 2472;
  double hfov_deg = 60.0;
  double alpha_rad = core::deg2rad(35.0);  // true flare line
  double sun_distance_px = 2000.0;         // |s - c| along (cos alpha, -sin alpha)
  double sun_disk_radius_px = 0.0;         // > 0: a saturated disk at s (when in the image)
  std::vector<SyntheticGhost> ghosts;
  std::vector<SyntheticBlob> blobs;  // aircraft, blooming, clutter: drawn as given
  double noise_sigma = 2.0;
  unsigned seed = 1;

  core::CameraModel camera() const {
    return core::CameraModel(core::Intrinsics::from_hfov(width, height, core::deg2rad(hfov_deg)),
                             Eigen::Matrix3d::Identity());
  }
  Eigen::Vector2d c() const { return {0.5 * (width - 1), 0.5 * (height - 1)}; }
  Eigen::Vector2d sun_px() const {
    return c() + sun_distance_px * Eigen::Vector2d(std::cos(alpha_rad), -std::sin(alpha_rad));
  }
  Eigen::Vector2d ghost_px(const SyntheticGhost& g) const { return c() + g.m * (sun_px() - c()); }
};

// A soft-edged disc: full intensity inside r - 1.5, linear ramp to 0 at r + 1.5.
inline void add_disc(cv::Mat& f, const Eigen::Vector2d& p, double r, double intensity) {
  const int x0 = std::max(0, static_cast<int>(std::floor(p.x() - r - 2)));
  const int x1 = std::min(f.cols - 1, static_cast<int>(std::ceil(p.x() + r + 2)));
  const int y0 = std::max(0, static_cast<int>(std::floor(p.y() - r - 2)));
  const int y1 = std::min(f.rows - 1, static_cast<int>(std::ceil(p.y() + r + 2)));
  for (int y = y0; y <= y1; ++y) {
    float* row = f.ptr<float>(y);
    for (int x = x0; x <= x1; ++x) {
      const double d = std::hypot(x - p.x(), y - p.y());
      const double a = std::clamp((r + 1.5 - d) / 3.0, 0.0, 1.0);
      row[x] += static_cast<float>(a * intensity);
    }
  }
}

// Renders the scene as CV_8UC1.
inline cv::Mat render_scene(const SyntheticScene& s) {
  cv::Mat f(s.height, s.width, CV_32F);
  for (int y = 0; y < s.height; ++y) {
    float* row = f.ptr<float>(y);
    const float base = static_cast<float>(70.0 + 50.0 * y / s.height);  // sky darker on top
    for (int x = 0; x < s.width; ++x) row[x] = base;
  }
  cv::Mat noise(s.height, s.width, CV_32F);
  cv::RNG rng(s.seed);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, s.noise_sigma);
  f += noise;
  for (const auto& g : s.ghosts) add_disc(f, s.ghost_px(g), g.radius_px, g.intensity);
  for (const auto& b : s.blobs) add_disc(f, b.centre_px, b.radius_px, b.intensity);
  if (s.sun_disk_radius_px > 0) {
    add_disc(f, s.sun_px(), s.sun_disk_radius_px * 1.6, 60.0);  // halo
    add_disc(f, s.sun_px(), s.sun_disk_radius_px, 400.0);       // saturated disk
  }
  cv::Mat out;
  f.convertTo(out, CV_8U);  // saturates to [0, 255]
  return out;
}

// The sun as the flare stage receives it from the meta, predicted at the pixel `px`.
inline flare::SunInCamera sun_at_pixel(const SyntheticScene& s, const Eigen::Vector2d& px) {
  const core::CameraModel cam = s.camera();
  const auto& k = cam.intrinsics();
  flare::SunInCamera sun;
  sun.dir_cam = Eigen::Vector3d((px.x() - k.cx) / k.fx, (px.y() - k.cy) / k.fy, 1.0).normalized();
  sun.image = cam.project(sun.dir_cam);
  sun.line = cam.flare_line(sun.dir_cam);
  sun.off_axis_rad = std::acos(sun.dir_cam.z());
  return sun;
}

// The sun as the flare stage receives it from the meta, with the line rotated by `alpha_error`
// about the optical axis (a roll error).
inline flare::SunInCamera sun_with_error(const SyntheticScene& s, double alpha_error_rad) {
  const double a = s.alpha_rad + alpha_error_rad;
  return sun_at_pixel(s, s.c() + s.sun_distance_px * Eigen::Vector2d(std::cos(a), -std::sin(a)));
}

// A typical ghost chain: on both sides of c, from near it to beyond the sun's distance.
inline std::vector<SyntheticGhost> ghost_chain(double scale = 1.0) {
  return {{0.25, 10 * scale, 45},  {0.45, 16 * scale, 30}, {-0.2, 8 * scale, 50},
          {-0.45, 20 * scale, 28}, {-0.7, 12 * scale, 40}, {0.7, 9 * scale, 45}};
}

}  // namespace aotrack::test
