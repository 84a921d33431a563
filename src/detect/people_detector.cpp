// Ground-based RGB-D people detection (thesis 3.3-3.4; docs/detection.md).
#include "rgbd_people/detect/people_detector.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <numeric>
#include <unordered_map>

#include "rgbd_people/core/error.h"
#include "rgbd_people/detect/person_classifier.h"

namespace rgbd_people {

void DetectorOptions::validate() const {
  auto need = [](bool ok, const char* key, const std::string& what) {
    if (!ok) throw Error("detector", std::string(key) + ": " + what);
  };
  auto finite = [](double v) { return std::isfinite(v); };
  need(finite(voxel_size) && voxel_size >= 0.005 && voxel_size <= 0.5, "voxel_size", "must lie in [0.005, 0.5] m");
  need(finite(min_height) && min_height > 0, "min_height", "must be positive");
  need(finite(max_height) && max_height > min_height, "max_height", "must be larger than min_height");
  need(finite(min_width) && min_width >= 0, "min_width", "must not be negative");
  need(finite(max_width) && max_width > min_width, "max_width", "must be larger than min_width");
  need(finite(cluster_tolerance_voxels) && cluster_tolerance_voxels >= 1 && cluster_tolerance_voxels <= 10,
       "cluster_tolerance_voxels", "must lie in [1, 10]");
  need(min_points >= 1, "min_points", "must be at least 1");
  need(max_points > min_points, "max_points", "must be larger than min_points");
  need(finite(heads_min_distance) && heads_min_distance > 0, "heads_min_distance", "must be positive");
  need(enumName(height_map)[0] != '?', "height_map", "must be x or xz");
  need(finite(height_map_bin) && height_map_bin > 0.005, "height_map_bin", "must be larger than 0.005 m");
  need(finite(structure_band) && structure_band >= 0 && structure_band < max_height, "structure_band",
       "must lie in [0, max_height)");
  need(enumName(classifier)[0] != '?', "classifier", "must be one of " + enumChoices<ImageClassifier>());
  need(classifier != ImageClassifier::Pcl || !svm_file.empty(), "svm_file", "classifier pcl needs an SVM file in PCL's format");
  need(finite(min_confidence_opencv), "min_confidence_opencv", "must be finite");
  need(finite(min_confidence_pcl), "min_confidence_pcl", "must be finite");
  need(finite(min_confidence_depth), "min_confidence_depth", "must be finite");
  need(finite(head_offset) && head_offset >= 0 && head_offset < 0.5, "head_offset", "must lie in [0, 0.5) m");
  need(enumName(use_image)[0] != '?', "use_image", "must be auto, never or always");
  need(finite(min_luminance) && min_luminance >= 0 && min_luminance <= 255, "min_luminance", "must lie in [0, 255]");
}

namespace detect {

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

/// Open-addressing hash map from a 64-bit cell key to a dense index (linear probing, power-of-two
/// capacity). Keys are never 0 (see cellKey).
class CellIndex {
 public:
  void reset(std::size_t expected) {
    std::size_t cap = 1024;
    while (cap < expected * 2) cap <<= 1;
    if (keys_.size() != cap) {
      keys_.assign(cap, 0);
      values_.assign(cap, 0);
    } else {
      std::fill(keys_.begin(), keys_.end(), 0);
    }
    mask_ = cap - 1;
    size_ = 0;
  }
  /// Index of `key`, inserting `next` when absent; `inserted` tells which.
  int findOrInsert(std::uint64_t key, int next, bool& inserted) {
    std::size_t h = hash(key) & mask_;
    while (true) {
      if (keys_[h] == key) {
        inserted = false;
        return values_[h];
      }
      if (keys_[h] == 0) {
        if (size_ * 2 >= keys_.size()) grow();
        return insertFresh(key, next, inserted);
      }
      h = (h + 1) & mask_;
    }
  }
  int find(std::uint64_t key) const {
    std::size_t h = hash(key) & mask_;
    while (true) {
      if (keys_[h] == key) return values_[h];
      if (keys_[h] == 0) return -1;
      h = (h + 1) & mask_;
    }
  }

 private:
  static std::size_t hash(std::uint64_t k) {
    k ^= k >> 33;
    k *= 0xff51afd7ed558ccdull;
    k ^= k >> 33;
    return static_cast<std::size_t>(k);
  }
  int insertFresh(std::uint64_t key, int value, bool& inserted) {
    std::size_t h = hash(key) & mask_;
    while (keys_[h] != 0) h = (h + 1) & mask_;
    keys_[h] = key;
    values_[h] = value;
    ++size_;
    inserted = true;
    return value;
  }
  void grow() {
    std::vector<std::uint64_t> keys;
    std::vector<int> values;
    keys.swap(keys_);
    values.swap(values_);
    keys_.assign(keys.size() * 2, 0);
    values_.assign(keys.size() * 2, 0);
    mask_ = keys_.size() - 1;
    size_ = 0;
    bool dummy = false;
    for (std::size_t i = 0; i < keys.size(); ++i)
      if (keys[i] != 0) insertFresh(keys[i], values[i], dummy);
  }
  std::vector<std::uint64_t> keys_;
  std::vector<int> values_;
  std::size_t mask_ = 0, size_ = 0;
};

/// 21 bits per axis around an offset so that keys are never 0.
std::uint64_t cellKey(int ix, int iy, int iz) {
  constexpr int kOff = 1 << 20;
  return (std::uint64_t(ix + kOff) << 42) | (std::uint64_t(iy + kOff) << 21) | std::uint64_t(iz + kOff);
}

struct Voxel {
  double x = 0, y = 0, z = 0;
  int n = 0;
};

/// A group of voxels (indices into the kept cloud) with its ground-frame geometry.
struct Cluster {
  std::vector<int> members;
  double top = -1e9, bottom = 1e9;       // heights above the ground
  Eigen::Vector2d centroid{0, 0};        // ground-frame x, y
  double min_y = 1e9, max_y = -1e9, min_x = 1e9, max_x = -1e9;
};

/// Depth-only confidence in [0, 1]: a person is 1.3-2.3 m tall, 0.3-1.0 m wide, has a head clearly
/// narrower than its shoulders (seen across the viewing direction) and legs reaching the floor unless
/// occluded. Boxes, wall pieces, plants and stands fail the head test (docs/detection.md).
double shapeConfidence(const Cluster& s, const std::vector<Eigen::Vector3f>& ground_points, const DetectorOptions& opt,
                       bool head_cut) {
  const double width = std::max(s.max_x - s.min_x, s.max_y - s.min_y);
  const double h_ok = std::clamp((s.top - opt.min_height) / 0.15, 0.0, 1.0) *
                      std::clamp((opt.max_height - s.top) / 0.15, 0.0, 1.0);
  const double w_ok = std::clamp((width - 0.2) / 0.1, 0.0, 1.0) * std::clamp((1.2 - width) / 0.3, 0.0, 1.0);
  const double legs = std::clamp((1.0 - s.bottom) / 0.6, 0.0, 1.0);
  // Lateral axis: across the viewing direction on the floor (the camera is at the ground origin).
  Eigen::Vector2d dir = s.centroid.norm() > 1e-6 ? Eigen::Vector2d(s.centroid.normalized()) : Eigen::Vector2d(1, 0);
  const Eigen::Vector2d lateral(-dir.y(), dir.x());
  double head_lo = 1e9, head_hi = -1e9, sh_lo = 1e9, sh_hi = -1e9;
  for (int i : s.members) {
    const Eigen::Vector3f& g = ground_points[std::size_t(i)];
    const double l = lateral.dot(Eigen::Vector2d(g.x(), g.y()));
    if (g.z() >= s.top - 0.22) {
      head_lo = std::min(head_lo, l);
      head_hi = std::max(head_hi, l);
    } else if (g.z() >= s.top - 0.6 && g.z() <= s.top - 0.32) {
      sh_lo = std::min(sh_lo, l);
      sh_hi = std::max(sh_hi, l);
    }
  }
  double head_ok = 0.0;
  if (head_hi >= head_lo && sh_hi > sh_lo) {
    const double ratio = (head_hi - head_lo + opt.voxel_size) / (sh_hi - sh_lo + opt.voxel_size);
    head_ok = std::clamp((0.9 - ratio) / 0.3, 0.0, 1.0);
  }
  if (head_cut) head_ok = 0.75;  // the head is above the image: its shape is unknown
  return std::sqrt(h_ok * w_ok) * head_ok * (0.6 + 0.4 * legs);
}

}  // namespace

struct PeopleDetector::Impl {
  DetectorOptions opt;
  GroundEstimator ground;
  std::unique_ptr<PersonClassifier> classifier;
  // Buffers reused across frames.
  CellIndex voxel_index, grid_index;
  std::vector<Voxel> voxels;
  std::vector<Eigen::Vector3f> cloud;        // voxel centroids, camera frame
  std::vector<Eigen::Vector3f> kept;         // above the ground, camera frame
  std::vector<Eigen::Vector3f> kept_ground;  // the same in ground coordinates (z = height)
  std::vector<int> label;
  cv::Mat points_buffer, gray;

  Impl(const DetectorOptions& d, const GroundOptions& g) : opt(d), ground(g) {
    opt.validate();
    if (opt.classifier != ImageClassifier::None) classifier = makeClassifier(opt);
  }

  void voxelize(const Frame& f, DetectorProfile& prof);
  void clusterKept(std::vector<Cluster>& clusters) ;
  void describe(Cluster& c) const;
  std::vector<Cluster> subcluster(const Cluster& c) const;
};

PeopleDetector::PeopleDetector(const DetectorOptions& detector, const GroundOptions& ground)
    : impl_(std::make_unique<Impl>(detector, ground)) {}
PeopleDetector::~PeopleDetector() = default;
void PeopleDetector::reset() { impl_->ground.reset(); }
const DetectorOptions& PeopleDetector::options() const { return impl_->opt; }
const GroundEstimator& PeopleDetector::ground() const { return impl_->ground; }

void PeopleDetector::Impl::voxelize(const Frame& f, DetectorProfile& prof) {
  auto t0 = Clock::now();
  const cv::Mat* pts = &f.points;
  if (!f.hasPoints()) {
    points_buffer = depthToPoints(f.depth, f.depth_intrinsics);
    pts = &points_buffer;
  }
  prof.points_ms = msSince(t0);
  t0 = Clock::now();
  const double inv = 1.0 / opt.voxel_size;
  voxels.clear();
  voxel_index.reset(std::size_t(pts->total() / 8 + 64));
  for (int v = 0; v < pts->rows; ++v) {
    const cv::Vec3f* row = pts->ptr<cv::Vec3f>(v);
    for (int u = 0; u < pts->cols; ++u) {
      const cv::Vec3f& p = row[u];
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]) || p[2] <= 0.f) continue;
      const double fx = std::floor(p[0] * inv), fy = std::floor(p[1] * inv), fz = std::floor(p[2] * inv);
      if (std::abs(fx) > 1e6 || std::abs(fy) > 1e6 || std::abs(fz) > 1e6) continue;  // absurd values
      bool inserted = false;
      const int idx = voxel_index.findOrInsert(cellKey(int(fx), int(fy), int(fz)), int(voxels.size()), inserted);
      if (inserted) voxels.emplace_back();
      Voxel& vx = voxels[std::size_t(idx)];
      vx.x += p[0];
      vx.y += p[1];
      vx.z += p[2];
      ++vx.n;
    }
  }
  cloud.resize(voxels.size());
  for (std::size_t i = 0; i < voxels.size(); ++i) {
    const Voxel& vx = voxels[i];
    cloud[i] = Eigen::Vector3f(float(vx.x / vx.n), float(vx.y / vx.n), float(vx.z / vx.n));
  }
  prof.voxel_ms = msSince(t0);
}

void PeopleDetector::Impl::describe(Cluster& c) const {
  c.top = -1e9;
  c.bottom = 1e9;
  c.min_x = c.min_y = 1e9;
  c.max_x = c.max_y = -1e9;
  Eigen::Vector2d sum(0, 0);
  for (int i : c.members) {
    const Eigen::Vector3f& g = kept_ground[std::size_t(i)];
    c.top = std::max(c.top, double(g.z()));
    c.bottom = std::min(c.bottom, double(g.z()));
    c.min_x = std::min(c.min_x, double(g.x()));
    c.max_x = std::max(c.max_x, double(g.x()));
    c.min_y = std::min(c.min_y, double(g.y()));
    c.max_y = std::max(c.max_y, double(g.y()));
    sum += Eigen::Vector2d(g.x(), g.y());
  }
  if (!c.members.empty()) c.centroid = sum / double(c.members.size());
}

void PeopleDetector::Impl::clusterKept(std::vector<Cluster>& clusters) {
  // Euclidean clustering with a uniform grid of cell = tolerance: neighbours lie in the 27 cells.
  const double tol = opt.cluster_tolerance_voxels * opt.voxel_size;
  const float tol2 = float(tol * tol);
  const double inv = 1.0 / tol;
  const std::size_t n = kept.size();
  std::vector<int> order(n);
  std::vector<std::uint64_t> keys(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = kept[i];
    keys[i] = cellKey(int(std::floor(p.x() * inv)), int(std::floor(p.y() * inv)), int(std::floor(p.z() * inv)));
  }
  // Cells: sort point indices by key so each cell is a contiguous run.
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return keys[std::size_t(a)] < keys[std::size_t(b)]; });
  std::vector<int> cell_start;
  grid_index.reset(n / 2 + 64);
  for (std::size_t k = 0; k < n; ++k) {
    const int i = order[k];
    if (k == 0 || keys[std::size_t(i)] != keys[std::size_t(order[k - 1])]) {
      bool ins = false;
      grid_index.findOrInsert(keys[std::size_t(i)], int(cell_start.size()), ins);
      cell_start.push_back(int(k));
    }
  }
  cell_start.push_back(int(n));
  label.assign(n, -1);
  std::vector<int> queue;
  int next_label = 0;
  for (std::size_t seed = 0; seed < n; ++seed) {
    if (label[seed] >= 0) continue;
    Cluster c;
    queue.assign(1, int(seed));
    label[seed] = next_label;
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const int i = queue[q];
      c.members.push_back(i);
      const auto& p = kept[std::size_t(i)];
      const int cx = int(std::floor(p.x() * inv)), cy = int(std::floor(p.y() * inv)), cz = int(std::floor(p.z() * inv));
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            const int cell = grid_index.find(cellKey(cx + dx, cy + dy, cz + dz));
            if (cell < 0) continue;
            for (int k = cell_start[std::size_t(cell)]; k < cell_start[std::size_t(cell) + 1]; ++k) {
              const int j = order[std::size_t(k)];
              if (label[std::size_t(j)] >= 0) continue;
              if ((kept[std::size_t(j)] - p).squaredNorm() <= tol2) {
                label[std::size_t(j)] = next_label;
                queue.push_back(j);
              }
            }
          }
    }
    ++next_label;
    clusters.push_back(std::move(c));
  }
}

std::vector<Cluster> PeopleDetector::Impl::subcluster(const Cluster& c) const {
  // Height map (thesis 3.3.2): the maximum height per bin along the image x axis (ground -y), or per
  // ground-plane cell ("xz": the thesis's proposed 2D extension).
  const double bin = opt.height_map_bin;
  const bool two_d = opt.height_map == HeightMap::XZ;
  const int nx = two_d ? std::max(1, int(std::ceil((c.max_x - c.min_x) / bin)) + 1) : 1;
  const int ny = std::max(1, int(std::ceil((c.max_y - c.min_y) / bin)) + 1);
  std::vector<double> height(std::size_t(nx * ny), -1.0);
  std::vector<int> arg(std::size_t(nx * ny), -1);
  auto cellOf = [&](const Eigen::Vector3f& g) {
    const int iy = std::clamp(int((g.y() - c.min_y) / bin), 0, ny - 1);
    const int ix = two_d ? std::clamp(int((g.x() - c.min_x) / bin), 0, nx - 1) : 0;
    return ix * ny + iy;
  };
  for (int i : c.members) {
    const Eigen::Vector3f& g = kept_ground[std::size_t(i)];
    const int cell = cellOf(g);
    if (g.z() > height[std::size_t(cell)]) {
      height[std::size_t(cell)] = g.z();
      arg[std::size_t(cell)] = i;
    }
  }
  // Local maxima: not lower than any neighbour and higher than at least one (plateaus count once).
  struct Max {
    double h;
    int point;
  };
  std::vector<Max> maxima;
  for (int ix = 0; ix < nx; ++ix)
    for (int iy = 0; iy < ny; ++iy) {
      const double h = height[std::size_t(ix * ny + iy)];
      if (h < opt.min_height) continue;
      bool is_max = true;
      for (int dx = -1; dx <= 1 && is_max; ++dx)
        for (int dy = -1; dy <= 1; ++dy) {
          if ((dx == 0 && dy == 0) || (!two_d && dx != 0)) continue;
          const int jx = ix + dx, jy = iy + dy;
          if (jx < 0 || jy < 0 || jx >= nx || jy >= ny) continue;
          const double hn = height[std::size_t(jx * ny + jy)];
          // Strictly higher neighbours, or an equal one earlier in scan order, make this no maximum.
          if (hn > h || (hn == h && (dx < 0 || (dx == 0 && dy < 0)))) {
            is_max = false;
            break;
          }
        }
      if (is_max) maxima.push_back({h, arg[std::size_t(ix * ny + iy)]});
    }
  // Keep maxima farther apart than the intimate distance, highest first.
  std::sort(maxima.begin(), maxima.end(), [](const Max& a, const Max& b) { return a.h > b.h; });
  std::vector<Eigen::Vector2d> heads;
  const double d2 = opt.heads_min_distance * opt.heads_min_distance;
  // A maximum well below a nearby head is a shoulder or a raised arm of that person (the x-z map sees
  // them apart from the head): within twice the intimate distance and 0.25 m lower, it is dropped.
  std::vector<double> head_height;
  for (const Max& m : maxima) {
    const Eigen::Vector2d p(kept_ground[std::size_t(m.point)].x(), kept_ground[std::size_t(m.point)].y());
    bool keep = true;
    for (std::size_t k = 0; k < heads.size() && keep; ++k) {
      const double dd = (heads[k] - p).squaredNorm();
      if (dd < d2 || (dd < 4 * d2 && head_height[k] - m.h > 0.25)) keep = false;
    }
    if (keep) {
      heads.push_back(p);
      head_height.push_back(m.h);
    }
  }
  // One sub-cluster per head: the points within the intimate distance of it (nearest head wins).
  std::vector<Cluster> out(heads.size());
  for (int i : c.members) {
    const Eigen::Vector3f& g = kept_ground[std::size_t(i)];
    const Eigen::Vector2d p(g.x(), g.y());
    int best = -1;
    double best_d = d2;
    for (std::size_t h = 0; h < heads.size(); ++h) {
      const double d = (heads[h] - p).squaredNorm();
      if (d < best_d) {
        best_d = d;
        best = int(h);
      }
    }
    if (best >= 0) out[std::size_t(best)].members.push_back(i);
  }
  return out;
}

DetectionResult PeopleDetector::detect(const Frame& frame) { return detect(frame, nullptr); }

DetectionResult PeopleDetector::detect(const Frame& frame, const GroundPlane* given_ground) {
  Impl& im = *impl_;
  const DetectorOptions& opt = im.opt;
  DetectionResult result;
  result.frame.frame = frame.index;
  result.frame.stamp = frame.stamp;
  const std::string source = frame.source.empty() ? std::string("frame ") + std::to_string(frame.index) : frame.source;
  if (!frame.hasDepth() && !frame.hasPoints()) throw Error(source, "frame has neither depth nor points");
  if (frame.hasDepth() && !frame.hasPoints() && !frame.depth_intrinsics.valid())
    throw Error(source, "depth intrinsics are invalid (zero or non-finite)");
  if (frame.hasColor() && !frame.color_intrinsics.valid()) throw Error(source, "colour intrinsics are invalid (zero or non-finite)");
  const auto t_start = Clock::now();
  DetectorProfile& prof = result.profile;

  im.voxelize(frame, prof);

  auto t0 = Clock::now();
  if (given_ground) {
    result.ground = GroundResult{};
    result.ground.status = GroundStatus::Given;
    result.ground.plane = *given_ground;
  } else {
    const bool gravity = frame.up && im.ground.options().use_gravity;
    result.ground = im.ground.update(im.cloud, gravity ? &*frame.up : nullptr);
  }
  result.frame.ground = toString(result.ground.status);
  if (!result.ground.plane) {
    prof.ground_ms = msSince(t0);
    prof.total_ms = msSince(t_start);
    return result;
  }
  const GroundPlane& plane = *result.ground.plane;
  const Eigen::Isometry3f T_ground_camera = plane.groundFromCamera().cast<float>();
  // Ground removal: keep what lies above the floor band and below the tallest person.
  const float floor_band = float(std::max(im.ground.options().inlier_distance, 0.5 * opt.voxel_size));
  im.kept.clear();
  im.kept_ground.clear();
  for (const Eigen::Vector3f& p : im.cloud) {
    const Eigen::Vector3f g = T_ground_camera * p;
    if (g.z() <= floor_band || g.z() > opt.max_height) continue;
    im.kept.push_back(p);
    im.kept_ground.push_back(g);
  }
  if (opt.remove_tall_structures && !im.kept.empty()) {
    // Columns of the ground grid that reach up to max_height are walls, shelves or frames.
    const double inv = 1.0 / opt.voxel_size;
    const float band_low = float(opt.max_height - opt.structure_band);
    im.grid_index.reset(im.kept.size() / 4 + 64);
    std::vector<char> tall;
    std::vector<int> col(im.kept.size());
    for (std::size_t i = 0; i < im.kept.size(); ++i) {
      const Eigen::Vector3f& g = im.kept_ground[i];
      bool ins = false;
      col[i] = im.grid_index.findOrInsert(
          cellKey(int(std::floor(g.x() * inv)), int(std::floor(g.y() * inv)), 0), int(tall.size()), ins);
      if (ins) tall.push_back(0);
      if (g.z() >= band_low) tall[std::size_t(col[i])] = 1;
    }
    // A cell next to a tall one is part of the structure too (sensor noise spreads a wall over two
    // cells); a person touching a wall shows the camera points at least ~0.1 m in front of it.
    std::vector<char> near_tall(tall.size(), 0);
    for (std::size_t i = 0; i < im.kept.size(); ++i) {
      if (near_tall[std::size_t(col[i])]) continue;
      const Eigen::Vector3f& g = im.kept_ground[i];
      const int ix = int(std::floor(g.x() * inv)), iy = int(std::floor(g.y() * inv));
      for (int dx = -1; dx <= 1 && !near_tall[std::size_t(col[i])]; ++dx)
        for (int dy = -1; dy <= 1; ++dy) {
          const int c2 = im.grid_index.find(cellKey(ix + dx, iy + dy, 0));
          if (c2 >= 0 && tall[std::size_t(c2)]) {
            near_tall[std::size_t(col[i])] = 1;
            break;
          }
        }
    }
    std::size_t w = 0;
    for (std::size_t i = 0; i < im.kept.size(); ++i) {
      if (near_tall[std::size_t(col[i])]) continue;
      im.kept[w] = im.kept[i];
      im.kept_ground[w] = im.kept_ground[i];
      ++w;
    }
    im.kept.resize(w);
    im.kept_ground.resize(w);
  }
  prof.ground_ms = msSince(t0);

  // Euclidean clustering, size filter, merging of clusters close in ground coordinates.
  t0 = Clock::now();
  std::vector<Cluster> clusters;
  im.clusterKept(clusters);
  const double scale = (0.06 / opt.voxel_size) * (0.06 / opt.voxel_size);
  const int min_points = std::max(1, int(std::lround(opt.min_points * scale)));
  const int max_points = std::max(min_points + 1, int(std::lround(opt.max_points * scale)));
  for (Cluster& c : clusters) im.describe(c);
  clusters.erase(std::remove_if(clusters.begin(), clusters.end(),
                                [&](const Cluster& c) { return int(c.members.size()) < min_points; }),
                 clusters.end());
  const double merge2 = opt.heads_min_distance * opt.heads_min_distance;
  for (bool merged = true; merged;) {
    merged = false;
    for (std::size_t i = 0; i < clusters.size() && !merged; ++i)
      for (std::size_t j = i + 1; j < clusters.size(); ++j)
        if ((clusters[i].centroid - clusters[j].centroid).squaredNorm() < merge2) {
          clusters[i].members.insert(clusters[i].members.end(), clusters[j].members.begin(), clusters[j].members.end());
          clusters.erase(clusters.begin() + long(j));
          im.describe(clusters[i]);
          merged = true;
          break;
        }
  }
  prof.cluster_ms = msSince(t0);

  // Head-based sub-clustering (or each cluster as it is).
  t0 = Clock::now();
  std::vector<Cluster> people;
  for (const Cluster& c : clusters) {
    if (c.top < opt.min_height) continue;  // too low to hold a person
    std::vector<Cluster> subs;
    if (opt.subclustering) subs = im.subcluster(c);
    else subs.push_back(c);
    for (Cluster& s : subs) {
      im.describe(s);
      const int np = int(s.members.size());
      const double width = std::max(s.max_x - s.min_x, s.max_y - s.min_y);
      if (np < min_points || np > max_points || s.top < opt.min_height || s.top > opt.max_height ||
          width < opt.min_width || width > opt.max_width)
        continue;
      people.push_back(std::move(s));
    }
  }
  prof.subcluster_ms = msSince(t0);

  // Image classification of each candidate's theoretical box.
  t0 = Clock::now();
  bool use_image = im.classifier && frame.hasColor() && opt.use_image != UseImage::Never;
  if (use_image && opt.use_image == UseImage::Auto) {
    cv::cvtColor(frame.color, im.gray, cv::COLOR_BGR2GRAY);
    use_image = cv::mean(im.gray)[0] >= opt.min_luminance;
  }
  result.image_used = use_image;
  const Intrinsics& K = frame.hasColor() ? frame.color_intrinsics : frame.depth_intrinsics;
  const Eigen::Isometry3f T_camera_ground = T_ground_camera.inverse();
  const double threshold = use_image ? im.classifier->threshold() : opt.min_confidence_depth;
  for (const Cluster& s : people) {
    // Head points: the top 0.3 m of the sub-cluster (thesis 3.4: their centroid, pushed 0.1 m along
    // the viewing ray, is the person's position).
    Eigen::Vector3d head(0, 0, 0);
    int nh = 0;
    for (int i : s.members)
      if (im.kept_ground[std::size_t(i)].z() >= s.top - 0.3) {
        head += im.kept[std::size_t(i)].cast<double>();
        ++nh;
      }
    head /= std::max(1, nh);
    const Eigen::Vector3d position = head + head.normalized() * opt.head_offset;
    // Theoretical box: head top down to the ground below it, width half the height.
    Eigen::Vector3f head_g = T_ground_camera * position.cast<float>();
    const Eigen::Vector3f top_g(head_g.x(), head_g.y(), float(s.top));
    const Eigen::Vector3f bottom_g(head_g.x(), head_g.y(), 0.f);
    const Eigen::Vector3d top_c = (T_camera_ground * top_g).cast<double>();
    const Eigen::Vector3d bottom_c = (T_camera_ground * bottom_g).cast<double>();
    Candidate cand;
    Detection& d = cand.detection;
    d.camera_xyz = position;
    d.world_xyz = frame.sensor_pose ? Eigen::Vector3d(*frame.sensor_pose * position)
                                    : Eigen::Vector3d(T_ground_camera.cast<double>() * position);
    d.height = s.top;
    d.sensor_id = frame.frame_id;
    cand.points = int(s.members.size());
    cv::Rect2d full;
    bool head_cut = false;  // the cluster reaches the top of the image: the head is out of view
    if (top_c.z() > 0.05 && bottom_c.z() > 0.05) {
      const Eigen::Vector2d t = K.project(top_c), b = K.project(bottom_c);
      head_cut = t.y() < 0.08 * K.height;
      const double h = b.y() - t.y();
      if (h > 0) full = cv::Rect2d(t.x() - 0.25 * h, t.y(), 0.5 * h, h);
    }
    const cv::Rect2d image(0, 0, K.width, K.height);
    d.box = full & image;
    d.occluded = head_cut || d.box.area() < full.area() * 0.999 || s.bottom > 0.35;  // cut by the image or legs unseen
    if (use_image && full.area() > 0) {
      d.confidence = im.classifier->score(frame.color, full);
      d.has_image_confidence = true;
    } else {
      d.confidence = shapeConfidence(s, im.kept_ground, opt, head_cut);
      d.has_image_confidence = false;
    }
    cand.accepted = d.confidence >= threshold && d.box.area() > 0;
    // Colour samples of the person's voxels for the tracker's appearance model (thesis 3.5): the
    // voxel centroids projected into the registered colour image (every candidate with a box, so
    // that threshold studies can replay candidates).
    if (frame.hasColor() && d.box.area() > 0) {
      const Intrinsics& Kc = frame.color_intrinsics;
      d.colors.reserve(s.members.size());
      for (int i : s.members) {
        const Eigen::Vector3f& p = im.kept[std::size_t(i)];
        if (!(p.z() > 0.05f)) continue;
        const Eigen::Vector2d uv = Kc.project(p.cast<double>());
        const int u = int(std::lround(uv.x())), v = int(std::lround(uv.y()));
        if (u < 0 || v < 0 || u >= frame.color.cols || v >= frame.color.rows) continue;
        d.colors.push_back(frame.color.at<cv::Vec3b>(v, u));
      }
    }
    if (cand.accepted) result.frame.detections.push_back(d);
    result.candidates.push_back(std::move(cand));
  }
  prof.classify_ms = msSince(t0);
  prof.total_ms = msSince(t_start);
  return result;
}

}  // namespace detect
}  // namespace rgbd_people
