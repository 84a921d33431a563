// 3D motion flow between two coloured clouds of a person (thesis 5.2.1): K nearest neighbours in
// XYZ, then the nearest of those in HSV; reciprocal correspondences; velocity = displacement / dt;
// outlier rejection by speed and by isolation. docs/actions.md, "3D motion flow".
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include "rgbd_people/action/cloud.h"
#include "rgbd_people/action/options.h"

namespace rgbd_people::action {

/// Which steps of the pipeline run (thesis 5.2.1, steps 2 and 4).
struct FlowSteps {
  bool reciprocal = true;  ///< step 2: keep only pairs found in both directions
  bool speed = true;       ///< step 4a: keep only points faster than ActionOptions::min_speed
  bool isolated = true;    ///< step 4b: drop moving points without a neighbour faster than isolated_speed
                           ///< within isolated_radius (MEANFLOW runs without it, thesis 5.2.2)
};

/// The flow vectors that survived the pipeline: one per kept target point.
struct MotionFlow {
  std::vector<Eigen::Vector3f> position;  ///< the target point (time t), camera frame, m
  std::vector<Eigen::Vector3f> velocity;  ///< (target - source) / dt, m/s
  std::vector<int> target_index;          ///< index into the target cloud
  std::vector<int> source_index;          ///< index of its match in the source cloud
  double dt = 0.0;                        ///< target.stamp - source.stamp, s
  // Counts after each step (diagnostics).
  std::size_t matches = 0;     ///< target points with a match (source non-empty: all of them)
  std::size_t reciprocal = 0;  ///< after step 2 (== matches when the step is off)
  std::size_t moving = 0;      ///< after step 4a
  std::size_t size() const { return velocity.size(); }
};

/// Distance between two colours in the HSV cone: each colour is mapped to
/// (S V cos H, S V sin H, V) with H the hue angle and S, V in [0, 1], and the Euclidean distance is
/// taken there. Hue is thereby an angle (0 and 359 degrees are close) and counts less as the colour
/// gets grey or dark, where it is unreliable. The value lies in [0, sqrt(5)] (0 for equal colours).
float hsvDistance(const cv::Vec3b& bgr_a, const cv::Vec3b& bgr_b);
/// The cone coordinates used by hsvDistance.
Eigen::Vector3f hsvCone(const cv::Vec3b& bgr);

/// Exact K-nearest-neighbour search in XYZ on a uniform grid of cells (a dense array over the
/// cloud's bounding box; cell edge `cell`, enlarged when the box would need more than 4 M cells).
class PointGrid {
 public:
  /// Throws Error("PointGrid", ...) for a non-positive cell or non-finite points.
  PointGrid(const std::vector<Eigen::Vector3f>& points, float cell);
  /// Indices of the k nearest points to q, nearest first (ties: lower index first); fewer when the
  /// cloud has fewer points. `out` is overwritten.
  void knn(const Eigen::Vector3f& q, int k, std::vector<int>& out) const;
  /// Calls f(index) for every point within `radius` of q (any order); f returns false to stop.
  template <class F>
  void radius(const Eigen::Vector3f& q, float radius, F&& f) const;
  std::size_t size() const { return points_.size(); }
  float cell() const { return cell_; }

 private:
  bool cellIndex(int x, int y, int z, std::size_t& idx) const;
  const std::vector<Eigen::Vector3f>& points_;
  Eigen::Vector3f origin_{0, 0, 0};
  float cell_ = 0;
  int nx_ = 0, ny_ = 0, nz_ = 0;
  std::vector<int> start_;  ///< cell -> first slot in order_ (size cells + 1)
  std::vector<int> order_;  ///< point indices sorted by cell
  mutable std::vector<std::pair<float, int>> heap_;
};

/// The motion flow from `source` (time t-1) to `target` (time t), options.flow_knn, min_speed,
/// isolated_speed, isolated_radius; the search grid cell is 2 * options.voxel_size.
/// Throws Error("motion flow", ...) for dt = target.stamp - source.stamp <= 0 or non-finite, invalid
/// clouds (NaN points, size mismatch) or invalid options. An empty cloud gives an empty flow.
MotionFlow computeMotionFlow(const ColoredCloud& source, const ColoredCloud& target, const ActionOptions& options,
                             const FlowSteps& steps = {});

/// Step 4 alone on a flow (e.g. one computed with FlowSteps{true, false, false}): steps.speed keeps the
/// vectors faster than options.min_speed, then steps.isolated drops those without another kept vector
/// faster than isolated_speed within isolated_radius (steps.reciprocal is ignored). `moving` is set.
/// Throws Error("motion flow", ...) for arrays of different lengths or non-finite vectors.
MotionFlow rejectOutliers(const MotionFlow& flow, const ActionOptions& options, const FlowSteps& steps);

// ---- template definition ----
template <class F>
void PointGrid::radius(const Eigen::Vector3f& q, float r, F&& f) const {
  if (points_.empty() || !(r >= 0)) return;
  const Eigen::Vector3f lo = (q.array() - r - origin_.array()) / cell_;
  const Eigen::Vector3f hi = (q.array() + r - origin_.array()) / cell_;
  const int x0 = std::max(0, int(std::floor(lo.x()))), x1 = std::min(nx_ - 1, int(std::floor(hi.x())));
  const int y0 = std::max(0, int(std::floor(lo.y()))), y1 = std::min(ny_ - 1, int(std::floor(hi.y())));
  const int z0 = std::max(0, int(std::floor(lo.z()))), z1 = std::min(nz_ - 1, int(std::floor(hi.z())));
  const float r2 = r * r;
  for (int z = z0; z <= z1; ++z)
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const std::size_t c = (std::size_t(z) * std::size_t(ny_) + std::size_t(y)) * std::size_t(nx_) + std::size_t(x);
        for (int s = start_[c]; s < start_[c + 1]; ++s) {
          const int i = order_[std::size_t(s)];
          if ((points_[std::size_t(i)] - q).squaredNorm() <= r2 && !f(i)) return;
        }
      }
}

}  // namespace rgbd_people::action
