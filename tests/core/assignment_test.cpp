// Munkres assignment against brute force.
#include "rgbd_people/core/assignment.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include "rgbd_people/core/error.h"

namespace rgbd_people {
namespace {

const double kInf = std::numeric_limits<double>::infinity();

// Best (max allowed pairs, then min cost) over every assignment of rows to distinct columns or none.
void bruteForce(const Eigen::MatrixXd& c, int& best_pairs, double& best_cost) {
  best_pairs = -1;
  best_cost = kInf;
  std::vector<char> used(std::size_t(c.cols()), 0);
  std::function<void(int, int, double)> rec = [&](int r, int pairs, double cost) {
    if (r == c.rows()) {
      if (pairs > best_pairs || (pairs == best_pairs && cost < best_cost - 1e-12)) {
        best_pairs = pairs;
        best_cost = cost;
      }
      return;
    }
    rec(r + 1, pairs, cost);  // row unassigned
    for (int k = 0; k < c.cols(); ++k)
      if (!used[std::size_t(k)] && std::isfinite(c(r, k))) {
        used[std::size_t(k)] = 1;
        rec(r + 1, pairs + 1, cost + c(r, k));
        used[std::size_t(k)] = 0;
      }
  };
  rec(0, 0, 0.0);
}

TEST(Assignment, MatchesBruteForceOnRandomMatrices) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-5.0, 10.0);
  std::uniform_int_distribution<int> size(1, 6);
  for (int trial = 0; trial < 400; ++trial) {
    const int rows = size(rng), cols = size(rng);
    const double forbid = (trial % 4) * 0.2;  // 0, 20, 40, 60 % forbidden pairs
    Eigen::MatrixXd c(rows, cols);
    for (int r = 0; r < rows; ++r)
      for (int k = 0; k < cols; ++k) {
        c(r, k) = std::uniform_real_distribution<double>(0, 1)(rng) < forbid ? (trial % 2 ? kInf : std::nan("")) : u(rng);
        if (trial % 5 == 0) c(r, k) = std::isfinite(c(r, k)) ? std::round(c(r, k)) : c(r, k);  // ties
      }
    const std::vector<int> a = solveAssignment(c);
    ASSERT_EQ(a.size(), std::size_t(rows));
    std::vector<char> seen(std::size_t(cols), 0);
    int pairs = 0;
    for (int r = 0; r < rows; ++r) {
      if (a[std::size_t(r)] < 0) continue;
      ASSERT_LT(a[std::size_t(r)], cols);
      ASSERT_FALSE(seen[std::size_t(a[std::size_t(r)])]) << "column used twice";
      seen[std::size_t(a[std::size_t(r)])] = 1;
      ASSERT_TRUE(std::isfinite(c(r, a[std::size_t(r)]))) << "forbidden pair assigned";
      ++pairs;
    }
    int best_pairs = 0;
    double best_cost = 0;
    bruteForce(c, best_pairs, best_cost);
    ASSERT_EQ(pairs, best_pairs) << "trial " << trial;
    ASSERT_NEAR(assignmentCost(c, a), best_cost, 1e-9) << "trial " << trial;
  }
}

TEST(Assignment, PrefersMorePairsOverLowerCost) {
  // Row 0 alone with column 0 costs -100, but then row 1 has nothing: two pairs win.
  Eigen::MatrixXd c(2, 2);
  c << -100, 1, 1, kInf;
  const std::vector<int> a = solveAssignment(c);
  EXPECT_EQ(a[0], 1);
  EXPECT_EQ(a[1], 0);
}

TEST(Assignment, EmptyAndFullyForbidden) {
  EXPECT_TRUE(solveAssignment(Eigen::MatrixXd(0, 3)).empty());
  EXPECT_EQ(solveAssignment(Eigen::MatrixXd(2, 0)), std::vector<int>({-1, -1}));
  EXPECT_EQ(solveAssignment(Eigen::MatrixXd::Constant(2, 3, kInf)), std::vector<int>({-1, -1}));
}

TEST(Assignment, MinusInfinityIsAnError) {
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(2, 2);
  c(1, 0) = -kInf;
  try {
    solveAssignment(c);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("-infinity"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rgbd_people
