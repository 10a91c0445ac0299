#include "sim/prepared_camera.h"

namespace aotrack::sim {

PreparedCamera::PreparedCamera(core::CameraSpec spec)
    : spec_(std::move(spec)), model_(spec_.model()) {
  const core::Intrinsics& k = spec_.intrinsics;
  pinhole_ = k.distortion.is_zero();
  if (pinhole_) return;
  step_ = 8;
  gw_ = k.width / step_ + 2;
  gh_ = k.height / step_ + 2;
  grid_.resize(static_cast<std::size_t>(gw_) * gh_);
  for (int j = 0; j < gh_; ++j) {
    for (int i = 0; i < gw_; ++i) {
      const Eigen::Vector2d uv{static_cast<double>(i * step_), static_cast<double>(j * step_)};
      const Eigen::Vector2d xd{(uv.x() - k.cx) / k.fx, (uv.y() - k.cy) / k.fy};
      const auto xu = model_.undistort(xd);
      grid_[static_cast<std::size_t>(j) * gw_ + i] = (xu ? *xu : xd).cast<float>();
    }
  }
}

Eigen::Vector2f PreparedCamera::normalised(int u, int v) const {
  const core::Intrinsics& k = spec_.intrinsics;
  if (pinhole_) {
    return {static_cast<float>((u - k.cx) / k.fx), static_cast<float>((v - k.cy) / k.fy)};
  }
  const int i = u / step_;
  const int j = v / step_;
  const float fu = static_cast<float>(u - i * step_) / static_cast<float>(step_);
  const float fv = static_cast<float>(v - j * step_) / static_cast<float>(step_);
  const std::size_t b = static_cast<std::size_t>(j) * gw_ + i;
  const Eigen::Vector2f a = grid_[b] + fu * (grid_[b + 1] - grid_[b]);
  const Eigen::Vector2f c = grid_[b + gw_] + fu * (grid_[b + gw_ + 1] - grid_[b + gw_]);
  return a + fv * (c - a);
}

}  // namespace aotrack::sim
