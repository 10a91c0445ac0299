#pragma once
// Pinhole camera with OpenCV's radial-tangential distortion (k1, k2, p1, p2, k3), its mount
// rotation R_CB, pixel <-> ray, projection, and the flare angle alpha of a direction.
//
// Pixels: (u, v) with u to the right and v down, (0, 0) at the centre of the top-left pixel
// (OpenCV's convention). Camera frame: x right, y down, z along the optical axis.

#include <Eigen/Core>
#include <optional>
#include <string>

#include "core/result.h"
#include "core/rotation.h"

namespace aotrack::core {

struct Distortion {
  double k1 = 0.0;
  double k2 = 0.0;
  double p1 = 0.0;
  double p2 = 0.0;
  double k3 = 0.0;
  bool is_zero() const { return k1 == 0 && k2 == 0 && p1 == 0 && p2 == 0 && k3 == 0; }
};

// The smallest image side the algorithms accept [px]: below it the flare filter's and the
// detectors' coarse levels (halvings, structuring elements) have no pixels left.
constexpr int kMinImageSide = 16;
constexpr int kMaxImageSide = 65536;

struct Intrinsics {
  int width = 0;    // [px]
  int height = 0;   // [px]
  double fx = 0.0;  // [px]
  double fy = 0.0;  // [px]
  double cx = 0.0;  // principal point [px]
  double cy = 0.0;  // [px]
  Distortion distortion;

  // An ideal pinhole of the given horizontal field of view with the principal point at the
  // image centre ((w - 1) / 2, (h - 1) / 2) and square pixels.
  static Intrinsics from_hfov(int width, int height, double hfov_rad);
  // Every violated constraint, named; empty when valid. Sides in kMinImageSide..kMaxImageSide.
  std::string validate() const;
};

// Empty when a w x h image has both sides in kMinImageSide..kMaxImageSide; else what is wrong,
// e.g. "image is 3x3: each side must be 16..65536 px".
std::string check_image_size(int width, int height);

// Result of projecting a direction.
struct Projection {
  Eigen::Vector2d pixel{0.0, 0.0};  // [px]; meaningless when behind
  bool behind = false;              // direction has z <= 0 in the camera frame
  bool in_image = false;            // in front and inside [-0.5, w - 0.5) x [-0.5, h - 0.5)
};

// Which way along the flare line (cos alpha, -sin alpha) in pixels a direction lies.
enum class LineSide { kPositive, kNegative, kCentre };

struct FlareLine {
  double alpha_rad = 0.0;             // [0, pi), counter-clockwise from image +x as displayed
  LineSide side = LineSide::kCentre;  // side of the principal point where the source lies
  bool behind = false;                // source behind the image plane
};

class CameraModel {
 public:
  CameraModel() = default;
  CameraModel(const Intrinsics& k, const Eigen::Matrix3d& R_CB);

  const Intrinsics& intrinsics() const { return k_; }
  const Eigen::Matrix3d& R_CB() const { return R_CB_; }
  Eigen::Matrix3d K() const;

  // Normalised image coordinates (x/z, y/z) -> distorted normalised coordinates.
  Eigen::Vector2d distort(const Eigen::Vector2d& xy) const;
  // Inverse of distort by Gauss-Newton; nullopt when it does not converge (far outside the
  // calibrated field).
  std::optional<Eigen::Vector2d> undistort(const Eigen::Vector2d& xy_distorted) const;

  // Unit ray in the camera frame through a pixel. nullopt if undistortion fails.
  std::optional<Eigen::Vector3d> pixel_to_ray(const Eigen::Vector2d& uv) const;
  // Projects a camera-frame direction (need not be unit).
  Projection project(const Eigen::Vector3d& d_cam) const;
  // Projects without distortion: the ideal pinhole pixel.
  Eigen::Vector2d project_pinhole(const Eigen::Vector3d& d_cam) const;

  // The flare line alpha through the principal point toward a camera-frame direction:
  // alpha = atan2(-(v - cy), u - cx) mod 180 deg for its image (u, v). Where the direction is
  // behind the camera or outside the range where the distortion model is valid, the pinhole
  // components (fx x, fy y) of the direction are used instead.
  FlareLine flare_line(const Eigen::Vector3d& d_cam) const;

  // How far [rad] a camera-frame direction lies outside the (pinhole) field of view: its angle
  // from the optical axis minus the angle from the axis to the image border along the same
  // azimuth about the axis; <= 0 inside the frame, > pi/2 - (that border angle) behind it.
  double angle_outside_fov(const Eigen::Vector3d& d_cam) const;

  // The largest normalised radius inside the image (corner), used to bound the distortion model.
  double max_normalised_radius() const { return max_r_; }

 private:
  Intrinsics k_;
  Eigen::Matrix3d R_CB_ = Eigen::Matrix3d::Identity();
  double max_r_ = 0.0;
};

// alpha of an image point relative to the principal point: atan2(-(v - cy), u - cx) mod pi.
double alpha_of_pixel(const Eigen::Vector2d& uv, double cx, double cy);

}  // namespace aotrack::core
