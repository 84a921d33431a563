// Minimum-cost assignment (the Munkres / Hungarian algorithm) for data association (thesis 3.6) and
// for the CLEAR MOT / identity metrics.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace rgbd_people {

/// Solves the rectangular linear assignment problem on `cost` (rows x cols): each row is assigned to
/// at most one column and each column to at most one row. Entries that are +infinity or NaN are
/// forbidden pairs. Among the assignments with the largest number of allowed pairs, returns one of
/// least total cost (the rule of scipy's linear_sum_assignment with forbidden edges, as
/// py-motmetrics uses it). Costs may be negative. O(n^3) with n = max(rows, cols) (Jonker-Volgenant
/// style shortest augmenting paths). Returns row_to_col (size rows; -1 = unassigned).
/// Throws Error("assignment", ...) for -infinity entries.
std::vector<int> solveAssignment(const Eigen::MatrixXd& cost);

/// Total cost of an assignment (forbidden / unassigned pairs skipped).
double assignmentCost(const Eigen::MatrixXd& cost, const std::vector<int>& row_to_col);

}  // namespace rgbd_people
