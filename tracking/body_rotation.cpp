#include "tracking/body_rotation.h"

#include <Eigen/Dense>

#include "tracking/bearing.h"

namespace aotrack::tracking {

BodyRotationMean mean_body_rotation(const std::vector<CameraDetections>& cameras,
                                    std::int64_t previous_index, double floor_mrad) {
  BodyRotationMean m;
  const double floor_rad = 1e-3 * floor_mrad;
  for (const CameraDetections& c : cameras) {
    if (!c.image_rotation || c.image_rotation->previous_frame_index != previous_index) continue;
    const ImageRotation& ir = *c.image_rotation;
    const Eigen::Matrix3d R_CB = c.camera.R_CB();
    const Eigen::Matrix3d S = R_CB.transpose() * ir.cov * R_CB;
    const Eigen::Matrix3d Q =
        0.5 * (S + S.transpose()) + floor_rad * floor_rad * Eigen::Matrix3d::Identity();
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(Q);
    if (ldlt.info() != Eigen::Success || !ldlt.isPositive() || !(Q.diagonal().minCoeff() > 0) ||
        !Q.allFinite() || !ir.R_current_previous.allFinite()) {
      continue;
    }
    m.rotations.push_back(BodyRotation{R_CB.transpose() * ir.R_current_previous * R_CB,
                                       ldlt.solve(Eigen::Matrix3d::Identity()),
                                       Eigen::Vector3d::Zero()});
  }
  if (m.rotations.empty()) return m;
  m.D0 = m.rotations.front().D;
  Eigen::Matrix3d info = Eigen::Matrix3d::Zero();
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
  for (BodyRotation& r : m.rotations) {
    r.about_first = vector_from_rotation(r.D * m.D0.transpose());
    info += r.info;
    weighted += r.info * r.about_first;
  }
  const Eigen::Matrix3d inv = info.inverse();
  m.cov = 0.5 * (inv + inv.transpose());
  m.mean = m.cov * weighted;
  return m;
}

}  // namespace aotrack::tracking
