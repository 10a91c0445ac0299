#pragma once
// The true ownship trajectory of a scenario: position, velocity and attitude as functions of the
// scenario time t [s] (0 = scenario start). Built either by integrating the manoeuvre programme
// (coordinated turns with bank-rate-limited transitions, climbs, smooth attitude turbulence) or
// from time-stamped samples of a recorded flight.
//
// Threading: immutable after construction; at() is thread-safe.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "core/geodesy.h"
#include "core/result.h"
#include "core/rotation.h"
#include "sim/scenario.h"

namespace aotrack::sim {

struct OwnshipState {
  double t_s = 0.0;
  core::Geodetic position;                                   // altitude above the ellipsoid
  Eigen::Vector3d vel_ned_mps{0, 0, 0};                      // in the local NED at the position
  Eigen::Quaterniond q_BN = Eigen::Quaterniond::Identity();  // true attitude, q * v_ned = v_body

  core::EulerZYX euler() const { return core::euler_from_q_BN(q_BN); }
};

class OwnshipTrajectory {
 public:
  // Integrates the programme of `s.ownship` from s.start over [0, t_end_s] (100 Hz internally).
  static OwnshipTrajectory from_programme(const Scenario& s, double t_end_s);
  // From samples in increasing time (at least two, strictly increasing t_s).
  static core::Result<OwnshipTrajectory> from_samples(std::vector<OwnshipState> samples);

  // Interpolated state (ECEF-linear position, linear velocity, SLERP attitude); clamped to the
  // first/last sample outside the covered interval.
  OwnshipState at(double t_s) const;

  double t_begin_s() const { return samples_.front().t_s; }
  double t_end_s() const { return samples_.back().t_s; }
  const std::vector<OwnshipState>& samples() const { return samples_; }

 private:
  explicit OwnshipTrajectory(std::vector<OwnshipState> s);
  std::vector<OwnshipState> samples_;
  std::vector<Eigen::Vector3d> ecef_;
};

}  // namespace aotrack::sim
