// Munkres / Hungarian assignment by shortest augmenting paths with potentials (O(n^3)).
#include "rgbd_people/core/assignment.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "rgbd_people/core/error.h"

namespace rgbd_people {

namespace {

// Square dense minimum-cost perfect matching (all finite costs). a is n x n, row-major.
// Returns row_to_col. Classic potentials formulation (1-based internal arrays).
std::vector<int> hungarianSquare(const std::vector<double>& a, int n) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(std::size_t(n) + 1, 0.0), v(std::size_t(n) + 1, 0.0), minv(std::size_t(n) + 1);
  std::vector<int> p(std::size_t(n) + 1, 0), way(std::size_t(n) + 1, 0);
  std::vector<char> used(std::size_t(n) + 1);
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::fill(minv.begin(), minv.end(), inf);
    std::fill(used.begin(), used.end(), 0);
    do {
      used[std::size_t(j0)] = 1;
      const int i0 = p[std::size_t(j0)];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= n; ++j) {
        if (used[std::size_t(j)]) continue;
        const double cur = a[std::size_t(i0 - 1) * std::size_t(n) + std::size_t(j - 1)] - u[std::size_t(i0)] - v[std::size_t(j)];
        if (cur < minv[std::size_t(j)]) {
          minv[std::size_t(j)] = cur;
          way[std::size_t(j)] = j0;
        }
        if (minv[std::size_t(j)] < delta) {
          delta = minv[std::size_t(j)];
          j1 = j;
        }
      }
      for (int j = 0; j <= n; ++j) {
        if (used[std::size_t(j)]) {
          u[std::size_t(p[std::size_t(j)])] += delta;
          v[std::size_t(j)] -= delta;
        } else {
          minv[std::size_t(j)] -= delta;
        }
      }
      j0 = j1;
    } while (p[std::size_t(j0)] != 0);
    do {
      const int j1 = way[std::size_t(j0)];
      p[std::size_t(j0)] = p[std::size_t(j1)];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> row_to_col(std::size_t(n), -1);
  for (int j = 1; j <= n; ++j)
    if (p[std::size_t(j)] > 0) row_to_col[std::size_t(p[std::size_t(j)] - 1)] = j - 1;
  return row_to_col;
}

}  // namespace

std::vector<int> solveAssignment(const Eigen::MatrixXd& cost) {
  const int rows = int(cost.rows()), cols = int(cost.cols());
  std::vector<int> result(std::size_t(rows), -1);
  if (rows == 0 || cols == 0) return result;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  bool any = false;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const double x = cost(r, c);
      if (std::isnan(x) || x == std::numeric_limits<double>::infinity()) continue;
      if (x == -std::numeric_limits<double>::infinity())
        throw Error("assignment", "cost (" + std::to_string(r) + ", " + std::to_string(c) + ") is -infinity");
      lo = std::min(lo, x);
      hi = std::max(hi, x);
      any = true;
    }
  if (!any) return result;
  // Forbidden (and padding) entries get a cost larger than any assignment made only of allowed
  // pairs can reach, so the optimum first maximises the number of allowed pairs, then minimises their
  // cost. Shifting by -lo keeps all entries >= 0.
  const int n = std::max(rows, cols);
  const double span = hi - lo;
  const double big = (span + 1.0) * double(n + 1);
  std::vector<double> a(std::size_t(n) * std::size_t(n), big);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const double x = cost(r, c);
      if (std::isfinite(x)) a[std::size_t(r) * std::size_t(n) + std::size_t(c)] = x - lo;
    }
  const std::vector<int> sq = hungarianSquare(a, n);
  for (int r = 0; r < rows; ++r) {
    const int c = sq[std::size_t(r)];
    if (c >= 0 && c < cols && std::isfinite(cost(r, c))) result[std::size_t(r)] = c;
  }
  return result;
}

double assignmentCost(const Eigen::MatrixXd& cost, const std::vector<int>& row_to_col) {
  double total = 0.0;
  for (std::size_t r = 0; r < row_to_col.size() && r < std::size_t(cost.rows()); ++r) {
    const int c = row_to_col[r];
    if (c >= 0 && c < cost.cols() && std::isfinite(cost(Eigen::Index(r), c))) total += cost(Eigen::Index(r), c);
  }
  return total;
}

}  // namespace rgbd_people
