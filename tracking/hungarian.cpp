#include "tracking/hungarian.h"

#include <limits>

namespace aotrack::tracking {
namespace {

// Rows n <= columns m. Shortest augmenting paths with potentials u (rows) and v (columns);
// index 0 is a virtual column/row, as in the classic formulation.
std::vector<int> solve_wide(const Eigen::MatrixXd& a) {
  const int n = static_cast<int>(a.rows());
  const int m = static_cast<int>(a.cols());
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0.0), v(m + 1, 0.0), minv(m + 1);
  std::vector<int> p(m + 1, 0), way(m + 1, 0);  // p[j]: row (1-based) matched to column j
  std::vector<char> used(m + 1);
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::fill(minv.begin(), minv.end(), inf);
    std::fill(used.begin(), used.end(), 0);
    do {
      used[j0] = 1;
      const int i0 = p[j0];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const double cur = a(i0 - 1, j - 1) - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const int j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> col_of_row(n, -1);
  for (int j = 1; j <= m; ++j) {
    if (p[j] != 0) col_of_row[p[j] - 1] = j - 1;
  }
  return col_of_row;
}

}  // namespace

Assignment solve_assignment(const Eigen::MatrixXd& cost) {
  Assignment out;
  const int rows = static_cast<int>(cost.rows());
  const int cols = static_cast<int>(cost.cols());
  out.col_of_row.assign(rows, -1);
  out.row_of_col.assign(cols, -1);
  if (rows == 0 || cols == 0) return out;
  if (rows <= cols) {
    out.col_of_row = solve_wide(cost);
    for (int r = 0; r < rows; ++r) out.row_of_col[out.col_of_row[r]] = r;
  } else {
    out.row_of_col = solve_wide(cost.transpose());
    for (int c = 0; c < cols; ++c) out.col_of_row[out.row_of_col[c]] = c;
  }
  for (int r = 0; r < rows; ++r) {
    if (out.col_of_row[r] >= 0) out.total_cost += cost(r, out.col_of_row[r]);
  }
  return out;
}

}  // namespace aotrack::tracking
