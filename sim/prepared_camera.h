#pragma once
// A camera ready for rendering: its model and, for a distorted lens, a table of the undistorted
// normalised coordinates of every 8th pixel, interpolated in between.

#include <Eigen/Core>
#include <vector>

#include "core/camera_spec.h"

namespace aotrack::sim {

// A camera ready for rendering: its model and a table of pixel rays.
class PreparedCamera {
 public:
  explicit PreparedCamera(core::CameraSpec spec);
  const core::CameraSpec& spec() const { return spec_; }
  const core::CameraModel& model() const { return model_; }
  // Undistorted normalised coordinates (x/z, y/z) of pixel (u, v).
  Eigen::Vector2f normalised(int u, int v) const;

 private:
  core::CameraSpec spec_;
  core::CameraModel model_;
  bool pinhole_ = true;
  int step_ = 8;
  int gw_ = 0;
  int gh_ = 0;
  std::vector<Eigen::Vector2f> grid_;
};

}  // namespace aotrack::sim
