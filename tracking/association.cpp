#include "tracking/association.h"

#include "tracking/hungarian.h"

namespace aotrack::tracking {

AssociationResult global_nearest_neighbour(const std::vector<GateEntry>& gates, int tracks,
                                           int measurements, double gate_chi2) {
  AssociationResult r;
  r.measurement_of_track.assign(static_cast<std::size_t>(tracks), -1);
  r.track_of_measurement.assign(static_cast<std::size_t>(measurements), -1);
  if (tracks == 0 || measurements == 0) return r;
  // Only rows and columns with at least one feasible pair need the solver.
  std::vector<int> rows, cols;
  std::vector<char> col_used(static_cast<std::size_t>(measurements), 0);
  for (int i = 0; i < tracks; ++i) {
    bool any = false;
    for (int j = 0; j < measurements; ++j) {
      if (gates[static_cast<std::size_t>(i * measurements + j)].feasible) {
        any = true;
        col_used[static_cast<std::size_t>(j)] = 1;
      }
    }
    if (any) rows.push_back(i);
  }
  for (int j = 0; j < measurements; ++j) {
    if (col_used[static_cast<std::size_t>(j)]) cols.push_back(j);
  }
  if (rows.empty()) return r;
  const int n = static_cast<int>(rows.size());
  const int m = static_cast<int>(cols.size());
  // [ pair costs      | track misses ]
  // [ new measurements | zeros        ]
  const double miss = 0.5 * gate_chi2;
  const double forbidden = 1e6 * (gate_chi2 + 1.0) * (n + m);
  Eigen::MatrixXd cost = Eigen::MatrixXd::Constant(n + m, m + n, forbidden);
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < m; ++b) {
      const GateEntry& g = gates[static_cast<std::size_t>(rows[a] * measurements + cols[b])];
      if (g.feasible) cost(a, b) = g.mahalanobis2;
    }
    cost(a, m + a) = miss;
  }
  for (int b = 0; b < m; ++b) cost(n + b, b) = miss;
  cost.bottomRightCorner(m, n).setZero();
  const Assignment asg = solve_assignment(cost);
  for (int a = 0; a < n; ++a) {
    const int b = asg.col_of_row[static_cast<std::size_t>(a)];
    if (b >= 0 && b < m) {
      const GateEntry& g = gates[static_cast<std::size_t>(rows[a] * measurements + cols[b])];
      if (!g.feasible) continue;  // cannot happen with the padding; kept as a guard
      r.measurement_of_track[static_cast<std::size_t>(rows[a])] = cols[b];
      r.track_of_measurement[static_cast<std::size_t>(cols[b])] = rows[a];
    }
  }
  return r;
}

}  // namespace aotrack::tracking
