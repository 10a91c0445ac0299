#include "tracking/hungarian.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

namespace aotrack::tracking {
namespace {

// Least total cost over every assignment of min(rows, cols) pairs, by enumeration.
double brute_force(const Eigen::MatrixXd& c) {
  const bool wide = c.rows() <= c.cols();
  const Eigen::MatrixXd a = wide ? c : Eigen::MatrixXd(c.transpose());
  const int n = static_cast<int>(a.rows());
  const int m = static_cast<int>(a.cols());
  std::vector<int> cols(m);
  std::iota(cols.begin(), cols.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  // Permutations of the columns; the first n are the assigned ones (repeats are harmless).
  do {
    double s = 0;
    for (int i = 0; i < n; ++i) s += a(i, cols[i]);
    best = std::min(best, s);
  } while (std::next_permutation(cols.begin(), cols.end()));
  return best;
}

TEST(Hungarian, MatchesBruteForceOnRandomSmallMatrices) {
  std::mt19937_64 rng(42);
  std::uniform_int_distribution<int> dim(1, 6);
  std::uniform_real_distribution<double> val(0.0, 10.0);
  std::uniform_int_distribution<int> small(0, 3);  // many ties
  for (int trial = 0; trial < 2000; ++trial) {
    const int r = dim(rng);
    const int c = dim(rng);
    Eigen::MatrixXd m(r, c);
    for (int i = 0; i < r; ++i) {
      for (int j = 0; j < c; ++j) m(i, j) = trial % 3 == 0 ? small(rng) : val(rng);
    }
    const Assignment a = solve_assignment(m);
    // A valid one-to-one assignment of min(r, c) pairs...
    int pairs = 0;
    std::vector<int> seen(c, 0);
    double total = 0;
    for (int i = 0; i < r; ++i) {
      const int j = a.col_of_row[i];
      if (j < 0) continue;
      ASSERT_LT(j, c);
      ASSERT_EQ(seen[j]++, 0);
      ASSERT_EQ(a.row_of_col[j], i);
      total += m(i, j);
      ++pairs;
    }
    ASSERT_EQ(pairs, std::min(r, c));
    EXPECT_NEAR(total, a.total_cost, 1e-9);
    // ... of least cost.
    EXPECT_NEAR(a.total_cost, brute_force(m), 1e-9) << "trial " << trial << "\n" << m;
  }
}

TEST(Hungarian, BeatsGreedyWhereGreedyIsWrong) {
  // Greedy takes (0,0) = 1 and is then left with (1,1) = 100; the optimum is 2 + 3.
  Eigen::MatrixXd m(2, 2);
  m << 1, 2, 3, 100;
  const Assignment a = solve_assignment(m);
  EXPECT_EQ(a.col_of_row[0], 1);
  EXPECT_EQ(a.col_of_row[1], 0);
  EXPECT_DOUBLE_EQ(a.total_cost, 5.0);
}

TEST(Hungarian, EmptyAndNegativeCosts) {
  EXPECT_TRUE(solve_assignment(Eigen::MatrixXd(0, 3)).col_of_row.empty());
  Eigen::MatrixXd m(2, 3);
  m << -5, 0, 1, 0, -7, 2;
  const Assignment a = solve_assignment(m);
  EXPECT_DOUBLE_EQ(a.total_cost, -12.0);
}

}  // namespace
}  // namespace aotrack::tracking
