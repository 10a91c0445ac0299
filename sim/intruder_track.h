#pragma once
// An intruder's true straight-line trajectory, solved from its encounter geometry: it passes the
// point r_cpa (miss distance, miss direction) relative to the ownship's true position at t_cpa,
// moving at its own speed on the constant-bearing course that makes the relative velocity point
// along the approach line (bearing, elevation relative to the ownship's track at t_cpa).
//
// Frames: positions in ECEF; velocity and attitude in the NED frame at the ownship's CPA point
// (for encounters of a few km the difference to the local NED is below 0.05 deg).
// Threading: immutable; thread-safe.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

#include "core/geodesy.h"
#include "core/result.h"
#include "sim/ownship_trajectory.h"
#include "sim/scenario.h"

namespace aotrack::sim {

class IntruderTrack {
 public:
  // Fails (with the intruder id) when the geometry has no solution, e.g. overtaking a faster
  // intruder or a crossing intruder too slow to reach the approach line.
  static core::Result<IntruderTrack> solve(const Intruder& spec, const OwnshipTrajectory& own);

  const Intruder& spec() const { return spec_; }
  Eigen::Vector3d position_ecef(double t_s) const {
    return cpa_ecef_ + R_EN_ * (vel_ned_ * (t_s - spec_.t_cpa_s));
  }
  core::Geodetic position(double t_s) const { return core::geodetic_from_ecef(position_ecef(t_s)); }
  const Eigen::Vector3d& vel_ned_mps() const { return vel_ned_; }
  Eigen::Vector3d vel_ecef_mps() const { return R_EN_ * vel_ned_; }
  // Body -> ECEF rotation (wings level, nose along the velocity).
  const Eigen::Matrix3d& R_EB() const { return R_EB_; }
  // The relative approach direction (unit, NED at CPA) from the ownship toward the intruder.
  const Eigen::Vector3d& approach_dir_ned() const { return approach_; }

 private:
  Intruder spec_;
  Eigen::Vector3d cpa_ecef_{0, 0, 0};
  Eigen::Matrix3d R_EN_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d vel_ned_{0, 0, 0};
  Eigen::Matrix3d R_EB_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d approach_{1, 0, 0};
};

}  // namespace aotrack::sim
