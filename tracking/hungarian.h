#pragma once
// Minimum-cost assignment (the Hungarian method, Kuhn-Munkres with dual potentials, O(n^2 m)).
//
// Given a rows x cols cost matrix with finite entries, finds a one-to-one assignment of
// min(rows, cols) pairs (every row assigned when rows <= cols, every column otherwise) with the
// least total cost. Forbidden pairs are the caller's business: give them a cost larger than any
// feasible alternative (global_nearest_neighbour() in association.h does this by padding).
// Ties are broken deterministically. Pure function; thread-safe.

#include <Eigen/Core>
#include <vector>

namespace aotrack::tracking {

struct Assignment {
  std::vector<int> col_of_row;  // assigned column of each row, -1 when unassigned
  std::vector<int> row_of_col;  // assigned row of each column, -1 when unassigned
  double total_cost = 0.0;      // sum of the costs of the assigned pairs
};

// Precondition: every entry is finite. An empty matrix gives an empty assignment.
Assignment solve_assignment(const Eigen::MatrixXd& cost);

}  // namespace aotrack::tracking
