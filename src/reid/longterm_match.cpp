// Long-term re-identification, part 2 (thesis 4.2.3, eqs. 4.7-4.8): voxel grid, exact nearest-neighbour
// grid of a model, point-to-point ICP and the fitness score.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/SVD>

#include "rgbd_people/core/error.h"
#include "rgbd_people/reid/longterm.h"

namespace rgbd_people::reid {
namespace {

struct VoxelKey {
  std::int64_t x, y, z;
  bool operator==(const VoxelKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct VoxelHash {
  std::size_t operator()(const VoxelKey& k) const {
    return static_cast<std::size_t>((k.x * 73856093) ^ (k.y * 19349663) ^ (k.z * 83492791));
  }
};

}  // namespace

Cloud voxelGrid(const Cloud& points, double voxel) {
  Cloud out;
  if (!(voxel > 0) || !std::isfinite(voxel)) {
    out.reserve(points.size());
    for (const auto& p : points) {
      if (p.allFinite()) out.push_back(p);
    }
    return out;
  }
  const double inv = 1.0 / voxel;
  std::unordered_map<VoxelKey, std::size_t, VoxelHash> index;
  index.reserve(points.size());
  std::vector<Eigen::Vector3d> sum;
  std::vector<int> count;
  for (const auto& p : points) {
    if (!p.allFinite()) continue;
    const VoxelKey key{static_cast<std::int64_t>(std::floor(p.x() * inv)), static_cast<std::int64_t>(std::floor(p.y() * inv)),
                       static_cast<std::int64_t>(std::floor(p.z() * inv))};
    auto [it, added] = index.emplace(key, sum.size());
    if (added) {
      sum.push_back(p.cast<double>());
      count.push_back(1);
    } else {
      sum[it->second] += p.cast<double>();
      ++count[it->second];
    }
  }
  out.reserve(sum.size());
  for (std::size_t i = 0; i < sum.size(); ++i) out.push_back((sum[i] / count[i]).cast<float>());
  return out;
}

// ---- CloudModel: a uniform grid over the model's bounding box, points sorted by cell ------------

struct CloudModel::Impl {
  Cloud points;                     // as given
  std::vector<Eigen::Vector3f> sorted;  // points ordered by cell
  std::vector<std::uint32_t> original;  // sorted[i] = points[original[i]]
  std::vector<std::uint32_t> start;     // cells + 1 offsets into sorted
  std::vector<std::uint8_t> empty_rings;  // per cell: Chebyshev cell distance to the nearest occupied cell (<= 255)
  Eigen::Vector3f origin{0, 0, 0};
  float cell = 0.03f, inv_cell = 1.0f / 0.03f;
  int nx = 0, ny = 0, nz = 0;

  std::size_t cellIndex(int x, int y, int z) const {
    return (static_cast<std::size_t>(z) * static_cast<std::size_t>(ny) + static_cast<std::size_t>(y)) *
               static_cast<std::size_t>(nx) +
           static_cast<std::size_t>(x);
  }

  void build(double cell_m) {
    Eigen::Vector3f lo = points.front(), hi = points.front();
    for (const auto& p : points) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    double c = cell_m;
    // Keep the grid below 2^22 cells: a wider cloud gets wider cells (still exact).
    for (;;) {
      const Eigen::Vector3d extent = (hi - lo).cast<double>() / c;
      const double cells = (std::floor(extent.x()) + 1) * (std::floor(extent.y()) + 1) * (std::floor(extent.z()) + 1);
      if (cells <= double(1 << 22)) break;
      c *= 1.5;
    }
    cell = static_cast<float>(c);
    inv_cell = static_cast<float>(1.0 / c);
    origin = lo;
    nx = static_cast<int>(std::floor((hi.x() - lo.x()) * inv_cell)) + 1;
    ny = static_cast<int>(std::floor((hi.y() - lo.y()) * inv_cell)) + 1;
    nz = static_cast<int>(std::floor((hi.z() - lo.z()) * inv_cell)) + 1;
    const std::size_t cells = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) * static_cast<std::size_t>(nz);
    std::vector<std::uint32_t> of(points.size());
    start.assign(cells + 1, 0);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector3f g = (points[i] - origin) * inv_cell;
      const int x = std::clamp(static_cast<int>(g.x()), 0, nx - 1);
      const int y = std::clamp(static_cast<int>(g.y()), 0, ny - 1);
      const int z = std::clamp(static_cast<int>(g.z()), 0, nz - 1);
      of[i] = static_cast<std::uint32_t>(cellIndex(x, y, z));
      ++start[of[i] + 1];
    }
    for (std::size_t i = 0; i < cells; ++i) start[i + 1] += start[i];
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    sorted.resize(points.size());
    original.resize(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      const std::uint32_t at = fill[of[i]]++;
      sorted[at] = points[i];
      original[at] = static_cast<std::uint32_t>(i);
    }
    // Breadth-first search over the 26-neighbourhood from the occupied cells: Chebyshev distances.
    empty_rings.assign(cells, 255);
    std::vector<std::uint32_t> frontier, next;
    for (std::size_t c = 0; c < cells; ++c) {
      if (start[c + 1] > start[c]) {
        empty_rings[c] = 0;
        frontier.push_back(static_cast<std::uint32_t>(c));
      }
    }
    for (int level = 1; level < 255 && !frontier.empty(); ++level) {
      next.clear();
      for (std::uint32_t c : frontier) {
        const int x = static_cast<int>(c % static_cast<std::uint32_t>(nx));
        const int y = static_cast<int>((c / static_cast<std::uint32_t>(nx)) % static_cast<std::uint32_t>(ny));
        const int z = static_cast<int>(c / (static_cast<std::uint32_t>(nx) * static_cast<std::uint32_t>(ny)));
        for (int dz = -1; dz <= 1; ++dz) {
          for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
              const int X = x + dx, Y = y + dy, Z = z + dz;
              if (X < 0 || Y < 0 || Z < 0 || X >= nx || Y >= ny || Z >= nz) continue;
              const std::size_t ci = cellIndex(X, Y, Z);
              if (empty_rings[ci] != 255) continue;
              empty_rings[ci] = static_cast<std::uint8_t>(level);
              next.push_back(static_cast<std::uint32_t>(ci));
            }
          }
        }
      }
      frontier.swap(next);
    }
  }

  // Exact nearest neighbour: rings of cells around q's cell (Chebyshev distance r), stopping once the
  // best distance found is within r cells (nothing beyond ring r can be nearer).
  std::pair<std::size_t, float> nearest(const Eigen::Vector3f& q, float max_distance) const {
    const Eigen::Vector3f g = (q - origin) * inv_cell;
    // floor in double: far queries must not overflow int
    const double gx = std::floor(static_cast<double>(g.x())), gy = std::floor(static_cast<double>(g.y())),
                 gz = std::floor(static_cast<double>(g.z()));
    auto outsideD = [](double c, int n) { return c < 0 ? -c : (c >= n ? c - n + 1 : 0.0); };
    const double out = std::max({outsideD(gx, nx), outsideD(gy, ny), outsideD(gz, nz)});
    // Every point is at least (r - 1) cells away when the first occupied ring is r.
    if ((out - 1.0) * cell >= max_distance) return {CloudModel::kNone, std::numeric_limits<float>::infinity()};
    if (out > 1e6) {  // absurdly far: plain search over all points
      float b2 = std::numeric_limits<float>::infinity();
      std::size_t bi = 0;
      for (std::size_t i = 0; i < sorted.size(); ++i) {
        const float d2 = (sorted[i] - q).squaredNorm();
        if (d2 < b2) b2 = d2, bi = i;
      }
      const float d = std::sqrt(b2);
      if (d > max_distance) return {CloudModel::kNone, std::numeric_limits<float>::infinity()};
      return {original[bi], d};
    }
    const int cx = static_cast<int>(gx), cy = static_cast<int>(gy), cz = static_cast<int>(gz);
    int r = static_cast<int>(out);
    if (r == 0) {
      r = empty_rings[cellIndex(cx, cy, cz)];
      if (r == 255) r = 0;  // farther than the map knows: search from the start
      if (static_cast<float>(r - 1) * cell >= max_distance) return {CloudModel::kNone, std::numeric_limits<float>::infinity()};
    }
    const float bound2 = max_distance * max_distance;
    float best2 = std::numeric_limits<float>::infinity();
    std::uint32_t best = 0;
    const int rmax = std::max({nx, ny, nz}) + r + 1;
    for (; r <= rmax; ++r) {
      const int x0 = std::max(cx - r, 0), x1 = std::min(cx + r, nx - 1);
      const int y0 = std::max(cy - r, 0), y1 = std::min(cy + r, ny - 1);
      const int z0 = std::max(cz - r, 0), z1 = std::min(cz + r, nz - 1);
      for (int z = z0; z <= z1; ++z) {
        const bool zs = (z == cz - r || z == cz + r);
        for (int y = y0; y <= y1; ++y) {
          const bool ys = zs || (y == cy - r || y == cy + r);
          if (ys) {
            const std::size_t row = cellIndex(0, y, z);
            const std::uint32_t a = start[row + static_cast<std::size_t>(x0)], b = start[row + static_cast<std::size_t>(x1) + 1];
            for (std::uint32_t i = a; i < b; ++i) {
              const float d2 = (sorted[i] - q).squaredNorm();
              if (d2 < best2) {
                best2 = d2;
                best = i;
              }
            }
          } else {
            // interior rows: only the two shell cells x = cx -+ r
            for (int x : {cx - r, cx + r}) {
              if (x < 0 || x >= nx || (r == 0 && x != cx)) continue;
              const std::size_t ci = cellIndex(x, y, z);
              for (std::uint32_t i = start[ci]; i < start[ci + 1]; ++i) {
                const float d2 = (sorted[i] - q).squaredNorm();
                if (d2 < best2) {
                  best2 = d2;
                  best = i;
                }
              }
              if (r == 0) break;
            }
          }
        }
      }
      const float reach = static_cast<float>(r) * cell;
      if (best2 <= reach * reach) break;
      if (reach >= max_distance) break;  // nothing within max_distance beyond this ring
    }
    if (best2 > bound2 || !std::isfinite(best2)) return {CloudModel::kNone, std::numeric_limits<float>::infinity()};
    return {original[best], std::sqrt(best2)};
  }
};

void CloudModel::withinRadius(const Eigen::Vector3f& q, float radius, std::vector<std::size_t>& out) const {
  out.clear();
  if (empty()) throw Error("reid::CloudModel", "withinRadius() on an empty model");
  if (!q.allFinite() || !(radius >= 0) || !std::isfinite(radius)) {
    throw Error("reid::CloudModel", "withinRadius() needs a finite point and radius");
  }
  const Impl& m = *impl_;
  const Eigen::Vector3f lo = (q - m.origin).array() * m.inv_cell - radius * m.inv_cell;
  const Eigen::Vector3f hi = (q - m.origin).array() * m.inv_cell + radius * m.inv_cell;
  const int x0 = std::max(0, static_cast<int>(std::floor(std::max(lo.x(), -1.0f)))), x1 = std::min(m.nx - 1, static_cast<int>(std::floor(std::min(hi.x(), float(m.nx)))));
  const int y0 = std::max(0, static_cast<int>(std::floor(std::max(lo.y(), -1.0f)))), y1 = std::min(m.ny - 1, static_cast<int>(std::floor(std::min(hi.y(), float(m.ny)))));
  const int z0 = std::max(0, static_cast<int>(std::floor(std::max(lo.z(), -1.0f)))), z1 = std::min(m.nz - 1, static_cast<int>(std::floor(std::min(hi.z(), float(m.nz)))));
  const float r2 = radius * radius;
  for (int z = z0; z <= z1; ++z) {
    for (int y = y0; y <= y1; ++y) {
      if (x0 > x1) continue;
      const std::size_t row = m.cellIndex(0, y, z);
      for (std::uint32_t i = m.start[row + static_cast<std::size_t>(x0)]; i < m.start[row + static_cast<std::size_t>(x1) + 1]; ++i) {
        if ((m.sorted[i] - q).squaredNorm() <= r2) out.push_back(m.original[i]);
      }
    }
  }
}

CloudModel::CloudModel() = default;
CloudModel::~CloudModel() = default;
CloudModel::CloudModel(const CloudModel& o) : impl_(o.impl_ ? std::make_unique<Impl>(*o.impl_) : nullptr) {}
CloudModel& CloudModel::operator=(const CloudModel& o) {
  if (this != &o) impl_ = o.impl_ ? std::make_unique<Impl>(*o.impl_) : nullptr;
  return *this;
}
CloudModel::CloudModel(CloudModel&&) noexcept = default;
CloudModel& CloudModel::operator=(CloudModel&&) noexcept = default;

CloudModel::CloudModel(Cloud points, double cell) {
  if (points.empty()) throw Error("reid::CloudModel", "the model cloud is empty");
  if (!(cell > 0) || !std::isfinite(cell)) throw Error("reid::CloudModel", "the grid cell must be > 0");
  if (points.size() >= (std::size_t(1) << 31)) throw Error("reid::CloudModel", "too many points");
  for (const auto& p : points) {
    if (!p.allFinite()) throw Error("reid::CloudModel", "the model cloud has a non-finite point");
  }
  impl_ = std::make_unique<Impl>();
  impl_->points = std::move(points);
  impl_->build(cell);
}

const Cloud& CloudModel::points() const {
  static const Cloud none;
  return impl_ ? impl_->points : none;
}
bool CloudModel::empty() const { return !impl_ || impl_->points.empty(); }

std::pair<std::size_t, float> CloudModel::nearest(const Eigen::Vector3f& q, float max_distance) const {
  if (empty()) throw Error("reid::CloudModel", "nearest() on an empty model");
  if (!q.allFinite()) throw Error("reid::CloudModel", "nearest() of a non-finite point");
  if (std::isnan(max_distance)) throw Error("reid::CloudModel", "nearest() with a NaN bound");
  return impl_->nearest(q, max_distance);
}

double fitness(const Cloud& test, const CloudModel& model, double max_distance) {
  if (model.empty()) throw Error("reid::fitness", "the model is empty");
  if (!(max_distance >= 0) || !std::isfinite(max_distance)) throw Error("reid::fitness", "max_distance must be >= 0");
  const float cap = max_distance > 0 ? static_cast<float>(max_distance) : std::numeric_limits<float>::infinity();
  double sum = 0;
  std::size_t count = 0;
  for (const auto& p : test) {
    if (!p.allFinite()) continue;
    const float d = model.nearest(p, cap).second;
    sum += std::isfinite(d) ? d : cap;
    ++count;
  }
  if (count == 0) throw Error("reid::fitness", "the test cloud has no finite point");
  return sum / static_cast<double>(count);
}

namespace {

// matchCloud on a test cloud already voxel-gridded (matchAll grids it once for all the models).
MatchResult matchGridded(Cloud src, const CloudModel& model, const LongTermReidOptions& options) {
  if (model.empty()) throw Error("reid::matchCloud", "the model is empty");
  MatchResult result;
  result.points = src.size();
  const Cloud& dst = model.points();
  const float max_corr = static_cast<float>(options.icp_max_correspondence_m);
  Eigen::Matrix3f r_total = Eigen::Matrix3f::Identity();
  Eigen::Vector3f t_total = Eigen::Vector3f::Zero();
  // The ICP's points: an evenly spaced subset of at most icp_max_points.
  Cloud moved;
  const std::size_t step = (src.size() + static_cast<std::size_t>(options.icp_max_points) - 1) /
                           static_cast<std::size_t>(options.icp_max_points);
  for (std::size_t i = 0; i < src.size(); i += step) moved.push_back(src[i]);
  for (int it = 0; it < options.icp_max_iterations; ++it) {
    // Correspondences (nearest model point within max_corr) and their cross-covariance.
    Eigen::Vector3d sum_s = Eigen::Vector3d::Zero(), sum_d = Eigen::Vector3d::Zero();
    Eigen::Matrix3d sum_sd = Eigen::Matrix3d::Zero();
    std::size_t pairs = 0;
    float reach = 0;
    for (const auto& p : moved) {
      const auto [j, d] = model.nearest(p, max_corr);
      reach = std::max(reach, p.norm());
      if (j == CloudModel::kNone) continue;
      const Eigen::Vector3d s = p.cast<double>(), m = dst[j].cast<double>();
      sum_s += s;
      sum_d += m;
      sum_sd += s * m.transpose();
      ++pairs;
    }
    if (pairs < 3) break;
    const double np = static_cast<double>(pairs);
    const Eigen::Vector3d cs = sum_s / np, cd = sum_d / np;
    const Eigen::Matrix3d h = sum_sd / np - cs * cd.transpose();
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
    if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0) d(2, 2) = -1;
    const Eigen::Matrix3d r = svd.matrixV() * d * svd.matrixU().transpose();
    const Eigen::Vector3d t = cd - r * cs;
    ++result.iterations;
    const Eigen::Matrix3f rf = r.cast<float>();
    const Eigen::Vector3f tf = t.cast<float>();
    for (auto& p : moved) p = rf * p + tf;
    r_total = rf * r_total;
    t_total = rf * t_total + tf;
    // Largest displacement of a point of the cloud by this step (bound).
    const double angle = Eigen::AngleAxisd(r).angle();
    const double step = t.norm() + angle * (static_cast<double>(reach) + t.norm());
    if (step < options.icp_epsilon_m) break;
  }
  result.transform.linear() = r_total.cast<double>();
  result.transform.translation() = t_total.cast<double>();
  for (auto& p : src) p = r_total * p + t_total;
  result.fitness = fitness(src, model, options.fitness_max_distance_m);
  return result;
}

Cloud griddedTest(const Cloud& test, const LongTermReidOptions& options) {
  Cloud src = voxelGrid(test, options.test_voxel_m);
  if (src.empty()) throw Error("reid::matchCloud", "the test cloud has no finite point");
  return src;
}

}  // namespace

MatchResult matchCloud(const Cloud& test, const CloudModel& model, const LongTermReidOptions& options) {
  options.validate();
  if (model.empty()) throw Error("reid::matchCloud", "the model is empty");
  return matchGridded(griddedTest(test, options), model, options);
}

std::vector<double> matchAll(const Cloud& test, const std::vector<CloudModel>& models, const LongTermReidOptions& options,
                             std::size_t refine_best) {
  options.validate();
  const Cloud src = griddedTest(test, options);
  std::vector<double> out;
  out.reserve(models.size());
  if (refine_best == 0 || refine_best >= models.size()) {
    for (const auto& m : models) out.push_back(matchGridded(src, m, options).fitness);
    return out;
  }
  // The cascade: rough scores of the ICP's subset, then the best refine_best refined.
  Cloud subset;
  const std::size_t step = (src.size() + static_cast<std::size_t>(options.icp_max_points) - 1) /
                           static_cast<std::size_t>(options.icp_max_points);
  for (std::size_t i = 0; i < src.size(); i += step) subset.push_back(src[i]);
  for (const auto& m : models) out.push_back(fitness(subset, m, options.fitness_max_distance_m));
  std::vector<std::size_t> order(models.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(refine_best), order.end(),
                    [&](std::size_t a, std::size_t b) { return out[a] < out[b] || (out[a] == out[b] && a < b); });
  for (std::size_t k = 0; k < refine_best; ++k) out[order[k]] = matchGridded(src, models[order[k]], options).fitness;
  return out;
}

}  // namespace rgbd_people::reid
