// 3D motion flow (thesis 5.2.1; docs/actions.md, "3D motion flow").
#include "rgbd_people/action/motion_flow.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "rgbd_people/core/error.h"

namespace rgbd_people::action {

Eigen::Vector3f hsvCone(const cv::Vec3b& bgr) {
  const float b = bgr[0] / 255.f, g = bgr[1] / 255.f, r = bgr[2] / 255.f;
  const float mx = std::max({r, g, b}), mn = std::min({r, g, b});
  const float v = mx, chroma = mx - mn;
  const float s = mx > 0 ? chroma / mx : 0.f;
  float h = 0.f;  // hue in sextants [0, 6)
  if (chroma > 0) {
    if (mx == r) h = std::fmod((g - b) / chroma + 6.f, 6.f);
    else if (mx == g) h = (b - r) / chroma + 2.f;
    else h = (r - g) / chroma + 4.f;
  }
  const float a = h * (3.14159265358979f / 3.f);
  return {s * v * std::cos(a), s * v * std::sin(a), v};
}

float hsvDistance(const cv::Vec3b& a, const cv::Vec3b& b) { return (hsvCone(a) - hsvCone(b)).norm(); }

// ---- PointGrid ----------------------------------------------------------------------------------

PointGrid::PointGrid(const std::vector<Eigen::Vector3f>& points, float cell) : points_(points), cell_(cell) {
  require(std::isfinite(cell) && cell > 0, "PointGrid", "cell must be > 0");
  if (points.empty()) return;
  Eigen::Vector3f lo = points[0], hi = points[0];
  for (std::size_t i = 0; i < points.size(); ++i) {
    require(points[i].allFinite(), "PointGrid", "point " + std::to_string(i) + " is not finite");
    lo = lo.cwiseMin(points[i]);
    hi = hi.cwiseMax(points[i]);
  }
  origin_ = lo;
  for (;;) {
    const Eigen::Vector3f ext = (hi - lo) / cell_;
    const double cx = std::floor(ext.x()) + 1, cy = std::floor(ext.y()) + 1, cz = std::floor(ext.z()) + 1;
    if (cx * cy * cz <= 4.0e6) {
      nx_ = int(cx);
      ny_ = int(cy);
      nz_ = int(cz);
      break;
    }
    cell_ *= 2;
  }
  const std::size_t cells = std::size_t(nx_) * std::size_t(ny_) * std::size_t(nz_);
  start_.assign(cells + 1, 0);
  std::vector<std::size_t> of(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f c = (points[i] - origin_) / cell_;
    const int x = std::min(nx_ - 1, int(c.x())), y = std::min(ny_ - 1, int(c.y())), z = std::min(nz_ - 1, int(c.z()));
    of[i] = (std::size_t(z) * std::size_t(ny_) + std::size_t(y)) * std::size_t(nx_) + std::size_t(x);
    ++start_[of[i] + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  order_.resize(points.size());
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < points.size(); ++i) order_[std::size_t(fill[of[i]]++)] = int(i);
}

bool PointGrid::cellIndex(int x, int y, int z, std::size_t& idx) const {
  if (x < 0 || y < 0 || z < 0 || x >= nx_ || y >= ny_ || z >= nz_) return false;
  idx = (std::size_t(z) * std::size_t(ny_) + std::size_t(y)) * std::size_t(nx_) + std::size_t(x);
  return true;
}

void PointGrid::knn(const Eigen::Vector3f& q, int k, std::vector<int>& out) const {
  out.clear();
  if (points_.empty() || k <= 0) return;
  heap_.clear();
  const std::size_t want = std::min<std::size_t>(std::size_t(k), points_.size());
  const Eigen::Vector3f c = (q - origin_) / cell_;
  const int cx = int(std::floor(c.x())), cy = int(std::floor(c.y())), cz = int(std::floor(c.z()));
  // Shells beyond this radius hold no cell of the grid.
  const int rmax = std::max({std::abs(cx), std::abs(nx_ - 1 - cx), std::abs(cy), std::abs(ny_ - 1 - cy), std::abs(cz),
                             std::abs(nz_ - 1 - cz)});
  auto visit = [&](std::size_t cellidx) {
    for (int s = start_[cellidx]; s < start_[cellidx + 1]; ++s) {
      const int i = order_[std::size_t(s)];
      const std::pair<float, int> e((points_[std::size_t(i)] - q).squaredNorm(), i);
      if (heap_.size() < want) {
        heap_.push_back(e);
        std::push_heap(heap_.begin(), heap_.end());
      } else if (e < heap_.front()) {
        std::pop_heap(heap_.begin(), heap_.end());
        heap_.back() = e;
        std::push_heap(heap_.begin(), heap_.end());
      }
    }
  };
  for (int r = 0; r <= rmax; ++r) {
    const int z0 = std::max(0, cz - r), z1 = std::min(nz_ - 1, cz + r);
    const int y0 = std::max(0, cy - r), y1 = std::min(ny_ - 1, cy + r);
    for (int z = z0; z <= z1; ++z)
      for (int y = y0; y <= y1; ++y) {
        std::size_t idx;
        if (std::abs(z - cz) == r || std::abs(y - cy) == r) {
          const int x0 = std::max(0, cx - r), x1 = std::min(nx_ - 1, cx + r);
          for (int x = x0; x <= x1; ++x)
            if (cellIndex(x, y, z, idx)) visit(idx);
        } else {
          if (cellIndex(cx - r, y, z, idx)) visit(idx);
          if (r > 0 && cellIndex(cx + r, y, z, idx)) visit(idx);
        }
      }
    if (heap_.size() == want) {
      const float bound = float(r) * cell_;
      if (heap_.front().first <= bound * bound) break;
    }
  }
  std::sort_heap(heap_.begin(), heap_.end());
  out.reserve(heap_.size());
  for (const auto& e : heap_) out.push_back(e.second);
}

// ---- the flow -----------------------------------------------------------------------------------

namespace {

// For every query point, the index of its match among `cands`: the nearest in HSV among its k
// nearest in XYZ (ties: the nearer in XYZ).
std::vector<int> matchAll(const std::vector<Eigen::Vector3f>& qxyz, const std::vector<Eigen::Vector3f>& qhsv,
                          const PointGrid& grid, const std::vector<Eigen::Vector3f>& chsv, int k) {
  std::vector<int> match(qxyz.size(), -1), nn;
  for (std::size_t i = 0; i < qxyz.size(); ++i) {
    grid.knn(qxyz[i], k, nn);
    float best = std::numeric_limits<float>::infinity();
    for (int j : nn) {
      const float d = (chsv[std::size_t(j)] - qhsv[i]).squaredNorm();
      if (d < best) {
        best = d;
        match[i] = j;
      }
    }
  }
  return match;
}

std::vector<Eigen::Vector3f> cones(const ColoredCloud& c) {
  std::vector<Eigen::Vector3f> out(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) out[i] = hsvCone(c.bgr[i]);
  return out;
}

}  // namespace

MotionFlow computeMotionFlow(const ColoredCloud& source, const ColoredCloud& target, const ActionOptions& options,
                             const FlowSteps& steps) {
  options.validate();
  validateCloud(source, "motion flow (source cloud)");
  validateCloud(target, "motion flow (target cloud)");
  const double dt = target.stamp - source.stamp;
  require(std::isfinite(dt) && dt > 0, "motion flow",
          "time between the clouds must be > 0 (source stamp " + std::to_string(source.stamp) + ", target stamp " +
              std::to_string(target.stamp) + ")");
  MotionFlow flow;
  flow.dt = dt;
  if (source.empty() || target.empty()) return flow;

  const float cell = float(2.0 * options.voxel_size);
  const std::vector<Eigen::Vector3f> shsv = cones(source), thsv = cones(target);
  const PointGrid sgrid(source.xyz, cell);
  const std::vector<int> ts = matchAll(target.xyz, thsv, sgrid, shsv, options.flow_knn);
  std::vector<int> st;
  if (steps.reciprocal) {
    const PointGrid tgrid(target.xyz, cell);
    st = matchAll(source.xyz, shsv, tgrid, thsv, options.flow_knn);
  }
  flow.matches = target.size();

  std::vector<int> kept;
  for (std::size_t i = 0; i < ts.size(); ++i) {
    const int j = ts[i];
    if (j < 0) continue;
    if (steps.reciprocal && st[std::size_t(j)] != int(i)) continue;
    kept.push_back(int(i));
  }
  flow.reciprocal = kept.size();
  const float inv_dt = float(1.0 / dt);
  for (int i : kept) {
    const int j = ts[std::size_t(i)];
    flow.position.push_back(target.xyz[std::size_t(i)]);
    flow.velocity.push_back((target.xyz[std::size_t(i)] - source.xyz[std::size_t(j)]) * inv_dt);
    flow.target_index.push_back(i);
    flow.source_index.push_back(j);
  }
  flow.moving = flow.size();
  return rejectOutliers(flow, options, steps);
}

MotionFlow rejectOutliers(const MotionFlow& flow, const ActionOptions& options, const FlowSteps& steps) {
  options.validate();
  const std::size_t n = flow.velocity.size();
  require(flow.position.size() == n && flow.target_index.size() == n && flow.source_index.size() == n,
          "motion flow", "flow arrays differ in length");
  MotionFlow moving;
  moving.dt = flow.dt;
  moving.matches = flow.matches;
  moving.reciprocal = flow.reciprocal;
  auto take = [](MotionFlow& to, const MotionFlow& from, std::size_t i) {
    to.position.push_back(from.position[i]);
    to.velocity.push_back(from.velocity[i]);
    to.target_index.push_back(from.target_index[i]);
    to.source_index.push_back(from.source_index[i]);
  };
  for (std::size_t i = 0; i < n; ++i) {
    require(flow.velocity[i].allFinite() && flow.position[i].allFinite(), "motion flow",
            "flow vector " + std::to_string(i) + " is not finite");
    if (!steps.speed || flow.velocity[i].norm() > options.min_speed) take(moving, flow, i);
  }
  moving.moving = moving.size();
  if (!steps.isolated || moving.size() == 0) return moving;
  MotionFlow out;
  out.dt = moving.dt;
  out.matches = moving.matches;
  out.reciprocal = moving.reciprocal;
  out.moving = moving.moving;
  const PointGrid grid(moving.position, float(options.isolated_radius));
  const float fast2 = float(options.isolated_speed * options.isolated_speed);
  for (std::size_t a = 0; a < moving.size(); ++a) {
    bool supported = false;
    grid.radius(moving.position[a], float(options.isolated_radius), [&](int b) {
      if (std::size_t(b) != a && moving.velocity[std::size_t(b)].squaredNorm() > fast2) {
        supported = true;
        return false;
      }
      return true;
    });
    if (supported) take(out, moving, a);
  }
  return out;
}

}  // namespace rgbd_people::action
