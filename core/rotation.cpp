#include "core/rotation.h"

#include <cmath>

#include "core/angles.h"

namespace aotrack::core {

EulerZYX EulerZYX::from_deg(double roll_deg, double pitch_deg, double yaw_deg) {
  return EulerZYX{deg2rad(roll_deg), deg2rad(pitch_deg), deg2rad(yaw_deg)};
}

Eigen::Matrix3d frame_rot_x(double a) {
  const double c = std::cos(a);
  const double s = std::sin(a);
  Eigen::Matrix3d r;
  r << 1, 0, 0, 0, c, s, 0, -s, c;
  return r;
}
Eigen::Matrix3d frame_rot_y(double a) {
  const double c = std::cos(a);
  const double s = std::sin(a);
  Eigen::Matrix3d r;
  r << c, 0, -s, 0, 1, 0, s, 0, c;
  return r;
}
Eigen::Matrix3d frame_rot_z(double a) {
  const double c = std::cos(a);
  const double s = std::sin(a);
  Eigen::Matrix3d r;
  r << c, s, 0, -s, c, 0, 0, 0, 1;
  return r;
}

Eigen::Matrix3d R_child_parent(const EulerZYX& e) {
  return frame_rot_x(e.roll) * frame_rot_y(e.pitch) * frame_rot_z(e.yaw);
}

EulerZYX euler_from_R_child_parent(const Eigen::Matrix3d& R) {
  EulerZYX e;
  const double sp = std::clamp(-R(0, 2), -1.0, 1.0);
  e.pitch = std::asin(sp);
  if (std::abs(sp) > 1.0 - 1e-12) {
    // Gimbal lock: roll and yaw are coupled; put everything into yaw.
    e.roll = 0.0;
    e.yaw = wrap_pi(std::atan2(-R(1, 0), R(1, 1)));
  } else {
    e.roll = wrap_pi(std::atan2(R(1, 2), R(2, 2)));
    e.yaw = wrap_pi(std::atan2(R(0, 1), R(0, 0)));
  }
  return e;
}

Eigen::Quaterniond q_BN_from_euler(const EulerZYX& attitude) {
  return Eigen::Quaterniond(R_BN_from_euler(attitude)).normalized();
}

EulerZYX euler_from_q_BN(const Eigen::Quaterniond& q_BN) {
  return euler_from_R_child_parent(q_BN.normalized().toRotationMatrix());
}

Eigen::Quaterniond slerp(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, double t) {
  // Eigen's slerp already takes the shorter arc (it flips b when a.dot(b) < 0).
  return a.slerp(t, b).normalized();
}

Eigen::Matrix3d R_CB_from_mount(const EulerZYX& mount) {
  // Axis permutation from the mount frame (forward, right, down) to the camera frame.
  Eigen::Matrix3d P;
  P << 0, 1, 0, 0, 0, 1, 1, 0, 0;
  return P * R_child_parent(mount);
}

}  // namespace aotrack::core
