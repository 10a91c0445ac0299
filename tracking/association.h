#pragma once
// Gating and global-nearest-neighbour association of measurements to tracks.
//
// Gate: a pair (track i, measurement j) is feasible when its Mahalanobis distance d2 (2 dof) is
// at most gate_chi2 and its residual angle at most max_residual. Cost: d2. The assignment
// minimises the total cost over all tracks at once (Hungarian, tracking/hungarian.h) on the
// matrix padded so that leaving a track or a measurement unassigned costs gate_chi2 / 2 each:
// a feasible pair is therefore always preferred to leaving both free, and an infeasible pair is
// never chosen. Pure function; thread-safe.

#include <Eigen/Core>
#include <vector>

namespace aotrack::tracking {

struct GateEntry {
  bool feasible = false;
  double mahalanobis2 = 0.0;
};

struct AssociationResult {
  std::vector<int> measurement_of_track;  // -1 when the track got none
  std::vector<int> track_of_measurement;  // -1 when the measurement is free
};

// gates: tracks x measurements, row-major (gates[i * measurements + j]).
AssociationResult global_nearest_neighbour(const std::vector<GateEntry>& gates, int tracks,
                                           int measurements, double gate_chi2);

}  // namespace aotrack::tracking
