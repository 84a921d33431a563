// Long-term re-identification, part 4 (thesis 4.2.3, "Creation of Human Body Models"): body models
// of freely moving people (transformed clouds merged, voxel grid, per-part local ICP, MLS smoothing);
// their files and pictures are in longterm_model_io.cpp.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Eigenvalues>

#include "rgbd_people/core/error.h"
#include "rgbd_people/reid/longterm.h"

namespace rgbd_people::reid {
namespace {

struct Key {
  std::int64_t x, y, z;
  bool operator==(const Key& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct KeyHash {
  std::size_t operator()(const Key& k) const {
    return static_cast<std::size_t>((k.x * 73856093) ^ (k.y * 19349663) ^ (k.z * 83492791));
  }
};

/// Voxel grid keeping a label per voxel (the label of most of its points; ties: the first seen).
void voxelGridLabelled(const Cloud& points, const std::vector<int>& labels, double voxel, Cloud& out_points,
                       std::vector<int>& out_labels) {
  out_points.clear();
  out_labels.clear();
  if (!(voxel > 0)) {
    out_points = points;
    out_labels = labels;
    return;
  }
  const double inv = 1.0 / voxel;
  std::unordered_map<Key, std::size_t, KeyHash> index;
  std::vector<Eigen::Vector3d> sum;
  std::vector<int> count;
  std::vector<std::map<int, int>> votes;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    if (!p.allFinite()) continue;
    const Key k{static_cast<std::int64_t>(std::floor(p.x() * inv)), static_cast<std::int64_t>(std::floor(p.y() * inv)),
                static_cast<std::int64_t>(std::floor(p.z() * inv))};
    auto [it, added] = index.emplace(k, sum.size());
    if (added) {
      sum.push_back(p.cast<double>());
      count.push_back(1);
      votes.emplace_back();
    } else {
      sum[it->second] += p.cast<double>();
      ++count[it->second];
    }
    ++votes[it->second][labels[i]];
  }
  for (std::size_t v = 0; v < sum.size(); ++v) {
    out_points.push_back((sum[v] / count[v]).cast<float>());
    int best = -1, n = -1;
    for (const auto& [l, c] : votes[v]) {
      if (c > n) best = l, n = c;
    }
    out_labels.push_back(best);
  }
}

/// The part a link belongs to for the local ICP: the torso links form one rigid part.
int partOf(JointSet set, int link) {
  if (link < 0) return -1;
  const auto& links = bodyLinks(set);
  return links[static_cast<std::size_t>(link)].torso ? 1000 : link;
}

}  // namespace

BodyModelBuilder::BodyModelBuilder(JointSet set, const LongTermReidOptions& options) : set_(set), options_(options) {
  options_.validate();
}

void BodyModelBuilder::add(const Cloud& standard_points, const std::vector<int>& labels) {
  const char* source = "reid::BodyModelBuilder";
  if (standard_points.size() != labels.size()) {
    throw Error(source, std::to_string(standard_points.size()) + " points but " + std::to_string(labels.size()) + " labels");
  }
  const int link_count = static_cast<int>(bodyLinks(set_).size());
  for (int l : labels) {
    if (l < -1 || l >= link_count) throw Error(source, "label out of range: " + std::to_string(l));
  }
  Cloud moved = standard_points;
  if (!points_.empty() && options_.model_part_icp_iterations > 0) {
    // Local ICP: each part of the new frame against the same part of the model built so far.
    std::map<int, std::vector<std::size_t>> frame_parts, model_parts;
    for (std::size_t i = 0; i < labels.size(); ++i) frame_parts[partOf(set_, labels[i])].push_back(i);
    for (std::size_t i = 0; i < labels_.size(); ++i) model_parts[partOf(set_, labels_[i])].push_back(i);
    LongTermReidOptions icp = options_;
    icp.test_voxel_m = 0;
    icp.icp_max_iterations = options_.model_part_icp_iterations;
    const auto min_points = static_cast<std::size_t>(options_.model_part_min_points);
    for (const auto& [part, idx] : frame_parts) {
      if (part < 0 || idx.size() < min_points) continue;
      const auto m = model_parts.find(part);
      if (m == model_parts.end() || m->second.size() < min_points) continue;
      Cloud model_pts, part_pts;
      for (std::size_t i : m->second) model_pts.push_back(points_[i]);
      for (std::size_t i : idx) part_pts.push_back(moved[i]);
      const MatchResult r = matchCloud(part_pts, CloudModel(std::move(model_pts), options_.grid_cell_m), icp);
      // A local correction only: a large motion means the ICP slid off, keep the warp's placement.
      const double angle = Eigen::AngleAxisd(r.transform.linear()).angle();
      if (r.transform.translation().norm() > options_.icp_max_correspondence_m || angle > 0.35) continue;
      const Eigen::Isometry3f t = r.transform.cast<float>();
      for (std::size_t i : idx) moved[i] = t * moved[i];
    }
  }
  Cloud all = points_;
  std::vector<int> all_labels = labels_;
  for (std::size_t i = 0; i < moved.size(); ++i) {
    if (labels[i] < 0 || !moved[i].allFinite()) continue;
    all.push_back(moved[i]);
    all_labels.push_back(labels[i]);
  }
  voxelGridLabelled(all, all_labels, options_.model_voxel_m, points_, labels_);
  ++frames_;
}

Cloud BodyModelBuilder::finish() const {
  if (points_.empty()) throw Error("reid::BodyModelBuilder", "no frame was added");
  return smoothMls(points_, options_.mls_radius_m);
}

BodyModel BodyModelBuilder::model() const { return {set_, finish(), labels_}; }

Cloud smoothMls(const Cloud& points, double radius) {
  if (!(radius >= 0) || !std::isfinite(radius)) throw Error("reid::smoothMls", "the radius must be >= 0");
  if (radius == 0 || points.empty()) return points;
  const CloudModel index(points, std::max(radius, 0.005));
  Cloud out(points.size());
  std::vector<std::size_t> near;
  const float r = static_cast<float>(radius);
  for (std::size_t i = 0; i < points.size(); ++i) {
    index.withinRadius(points[i], r, near);
    if (near.size() < 5) {
      out[i] = points[i];
      continue;
    }
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (std::size_t j : near) c += points[j].cast<double>();
    c /= static_cast<double>(near.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (std::size_t j : near) {
      const Eigen::Vector3d d = points[j].cast<double>() - c;
      cov += d * d.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    const Eigen::Vector3d n = eig.eigenvectors().col(0);  // smallest eigenvalue: the normal
    const Eigen::Vector3d p = points[i].cast<double>();
    out[i] = (p - n.dot(p - c) * n).cast<float>();
  }
  return out;
}

}  // namespace rgbd_people::reid
