#include "sim/intruder_track.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/angles.h"
#include "core/rotation.h"

namespace aotrack::sim {

core::Result<IntruderTrack> IntruderTrack::solve(const Intruder& spec,
                                                 const OwnshipTrajectory& own) {
  const OwnshipState o = own.at(spec.t_cpa_s);
  const Eigen::Vector3d vo = o.vel_ned_mps;
  const double track = std::atan2(vo.y(), vo.x());
  const double az = track + spec.bearing_rad;
  const Eigen::Vector3d u{std::cos(spec.elevation_rad) * std::cos(az),
                          std::cos(spec.elevation_rad) * std::sin(az),
                          -std::sin(spec.elevation_rad)};
  // v_i = v_o - k u with |v_i| = speed and k > 0 (the intruder closes along -u).
  const double b = vo.dot(u);
  const double disc = b * b - vo.squaredNorm() + spec.speed_mps * spec.speed_mps;
  auto fail = [&](const std::string& why) {
    std::ostringstream m;
    m << "intruder '" << spec.id << "': no encounter with this geometry: " << why;
    return core::Error{m.str()};
  };
  if (disc < 0) return fail("intruder too slow to close along the given bearing");
  const double root = std::sqrt(disc);
  double k = b + root;
  if (spec.geometry == Intruder::Geometry::kOvertaking) {
    k = b - root;
    if (!(k > 0.1)) return fail("overtaking needs an intruder slower than the ownship, ahead");
  }
  if (!(k > 0.1)) return fail("no closing speed");

  IntruderTrack t;
  t.spec_ = spec;
  t.approach_ = u;
  t.vel_ned_ = vo - k * u;
  // Miss vector in the plane normal to the line of sight u (relative motion is along -u).
  const Eigen::Vector3d up{0, 0, -1};
  Eigen::Vector3d e_up = up - up.dot(u) * u;
  if (e_up.norm() < 1e-6) e_up = Eigen::Vector3d(1, 0, 0) - u.x() * u;  // looking straight up
  e_up.normalize();
  const Eigen::Vector3d e_right = u.cross(e_up);
  const Eigen::Vector3d r_cpa =
      spec.miss_distance_m *
      (std::cos(spec.miss_direction_rad) * e_up + std::sin(spec.miss_direction_rad) * e_right);
  t.R_EN_ = core::R_NE(o.position.lat_rad, o.position.lon_rad).transpose();
  t.cpa_ecef_ = core::ecef_from_geodetic(o.position) + t.R_EN_ * r_cpa;
  const double sp = t.vel_ned_.norm();
  core::EulerZYX e;
  e.yaw = std::atan2(t.vel_ned_.y(), t.vel_ned_.x());
  e.pitch = sp > 0 ? std::asin(std::clamp(-t.vel_ned_.z() / sp, -1.0, 1.0)) : 0.0;
  e.roll = 0.0;
  t.R_EB_ = t.R_EN_ * core::R_BN_from_euler(e).transpose();
  return t;
}

}  // namespace aotrack::sim
