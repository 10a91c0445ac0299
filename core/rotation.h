#pragma once
// Rotations named by their frames. R_BN maps NED vectors into the body frame (x forward,
// y right, z down); R_CB maps body vectors into the camera frame (x right, y down, z optical
// axis). Euler angles are ZYX (yaw, then pitch, then roll): R_BN = R_x(roll) R_y(pitch) R_z(yaw).

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace aotrack::core {

// ZYX Euler angles [rad]. yaw is the true heading (from north, eastward).
struct EulerZYX {
  double roll = 0.0;
  double pitch = 0.0;
  double yaw = 0.0;
  static EulerZYX from_deg(double roll_deg, double pitch_deg, double yaw_deg);
};

// Frame (passive) rotations about one axis: they map vectors into a frame rotated by `a`.
Eigen::Matrix3d frame_rot_x(double a);
Eigen::Matrix3d frame_rot_y(double a);
Eigen::Matrix3d frame_rot_z(double a);

// Rotation from a parent frame into a child frame rotated by ZYX Euler angles relative to it.
Eigen::Matrix3d R_child_parent(const EulerZYX& e);
// Inverse: the Euler angles of such a rotation. pitch in [-pi/2, pi/2], roll and yaw in
// [-pi, pi). At pitch = +-90 deg (gimbal lock) yaw absorbs the rotation and roll is 0.
EulerZYX euler_from_R_child_parent(const Eigen::Matrix3d& R);

inline Eigen::Matrix3d R_BN_from_euler(const EulerZYX& attitude) {
  return R_child_parent(attitude);
}
// Quaternion q with q * v_ned = v_body.
Eigen::Quaterniond q_BN_from_euler(const EulerZYX& attitude);
EulerZYX euler_from_q_BN(const Eigen::Quaterniond& q_BN);

// Attitude interpolation: shortest-arc SLERP, t in [0, 1].
Eigen::Quaterniond slerp(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, double t);

// Camera mount: the camera frame of a camera whose mount angles (roll, pitch, yaw about the body
// axes, ZYX) are zero looks along body +x with image x along body +y and image y along body +z.
// A mount yaw of +30 deg turns the camera to the right, pitch +10 deg raises it.
Eigen::Matrix3d R_CB_from_mount(const EulerZYX& mount);

}  // namespace aotrack::core
