// Joint proposals by weighted mean shift (include/rgbd_people/pose/joint_proposals.h).
//
// Per class: the voting pixels (p >= prob_threshold, weight p z^2) are first pooled into a 3D grid of
// cells half a bandwidth wide (weighted mean point per cell); the cells pooled again one bandwidth wide
// seed a Gaussian mean shift over the cells. Seeds run heaviest first; a converged point within one bandwidth of an
// existing mode joins it (its cell's weight adds to the mode). Pooling bounds the work by the number
// of occupied cells (tens per joint), not by the pixels.
#include "rgbd_people/pose/joint_proposals.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>

#include "rgbd_people/core/error.h"

namespace rgbd_people::pose {

namespace {

struct Cell {
  std::int64_t key = 0;
  Eigen::Vector3d sum{0, 0, 0};  // weighted sum of points
  double weight = 0.0;
};

std::int64_t cellKey(const Eigen::Vector3d& p, double cell) {
  // 21 bits per axis: +-1e6 cells of >= 1 mm cover any sensor range.
  auto q = [cell](double v) { return static_cast<std::int64_t>(std::floor(v / cell)) + (1 << 20); };
  const std::int64_t mask = (1 << 21) - 1;
  return ((q(p.x()) & mask) << 42) | ((q(p.y()) & mask) << 21) | (q(p.z()) & mask);
}

}  // namespace

std::vector<std::vector<JointProposal>> jointProposals(const PixelProbabilities& probs, const PersonCrop& crop,
                                                       const std::vector<float>& push_back,
                                                       const SkeletonOptions& options) {
  const std::string src = "joint proposals";
  const std::size_t n = probs.pixels.size();
  std::vector<std::vector<JointProposal>> out(kBodyClasses);
  if (n == 0) return out;
  if (probs.probs.type() != CV_32FC1 || probs.probs.cols != kBodyClasses ||
      probs.probs.rows != static_cast<int>(n))
    throw Error(src, "probabilities must be CV_32F, one row of " + std::to_string(kBodyClasses) +
                         " classes per pixel (" + std::to_string(n) + " pixels)");
  if (!push_back.empty() && push_back.size() != static_cast<std::size_t>(kBodyClasses))
    throw Error(src, "push_back must hold " + std::to_string(kBodyClasses) + " values (got " +
                         std::to_string(push_back.size()) + ")");
  const double bw = options.meanshift_bandwidth;
  if (!(bw > 0) || !std::isfinite(bw)) throw Error("skeleton", "meanshift_bandwidth: must be > 0");
  if (crop.depth.empty()) throw Error(src, "empty person crop");
  const double threshold = options.prob_threshold;
  const std::size_t max_modes = static_cast<std::size_t>(std::max(1, options.max_proposals));

  // 3D points of the pixels (NaN when off the crop's person).
  std::vector<Eigen::Vector3d> points(n);
  std::vector<double> area(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f p = crop.pointAt(probs.pixels[i].x, probs.pixels[i].y);
    points[i] = p.cast<double>();
    area[i] = std::isfinite(p.z()) ? double(p.z()) * double(p.z()) : -1.0;
  }

  const double cell = 0.5 * bw;
  const double inv2s2 = 1.0 / (2.0 * bw * bw);
  const double cutoff2 = 9.0 * bw * bw;  // kernel truncated at 3 bandwidths
  std::vector<Cell> cells, seeds;
  std::vector<std::pair<std::int64_t, std::size_t>> keyed;
  for (int c = 0; c < kBodyClasses; ++c) {
    keyed.clear();
    for (std::size_t i = 0; i < n; ++i) {
      const float p = probs.probs.at<float>(static_cast<int>(i), c);
      if (!(p >= threshold) || area[i] < 0) continue;
      keyed.emplace_back(cellKey(points[i], cell), i);
    }
    if (keyed.empty()) continue;
    std::sort(keyed.begin(), keyed.end());
    cells.clear();
    for (const auto& [key, i] : keyed) {
      if (cells.empty() || cells.back().key != key) cells.push_back(Cell{key, {0, 0, 0}, 0.0});
      const double w = double(probs.probs.at<float>(static_cast<int>(i), c)) * area[i];
      cells.back().sum += w * points[i];
      cells.back().weight += w;
    }
    std::vector<Eigen::Vector3d> mean(cells.size());
    for (std::size_t k = 0; k < cells.size(); ++k) mean[k] = cells[k].sum / cells[k].weight;
    // Seeds: the cells pooled again at one bandwidth (a few per joint region), heaviest first (ties by
    // key: deterministic).
    seeds.clear();
    for (std::size_t k = 0; k < cells.size(); ++k) {
      const std::int64_t key = cellKey(mean[k], bw);
      auto it = std::find_if(seeds.begin(), seeds.end(), [key](const Cell& c) { return c.key == key; });
      if (it == seeds.end()) {
        seeds.push_back(Cell{key, {0, 0, 0}, 0.0});
        it = seeds.end() - 1;
      }
      it->sum += cells[k].sum;
      it->weight += cells[k].weight;
    }
    std::vector<std::size_t> order(seeds.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return seeds[a].weight > seeds[b].weight || (seeds[a].weight == seeds[b].weight && seeds[a].key < seeds[b].key);
    });

    std::vector<JointProposal> modes;
    for (const std::size_t s : order) {
      Eigen::Vector3d x = seeds[s].sum / seeds[s].weight;
      int joined = -1;  // a mode this seed's path reached (its climb ends there)
      for (int it = 0; it < 12 && joined < 0; ++it) {
        for (std::size_t m = 0; m < modes.size(); ++m)
          if ((modes[m].position - x).squaredNorm() < 0.25 * bw * bw) joined = static_cast<int>(m);
        if (joined >= 0) break;
        Eigen::Vector3d num(0, 0, 0);
        double den = 0.0;
        for (std::size_t k = 0; k < cells.size(); ++k) {
          const double d2 = (mean[k] - x).squaredNorm();
          if (d2 > cutoff2) continue;
          const double w = cells[k].weight * std::exp(-d2 * inv2s2);
          num += w * mean[k];
          den += w;
        }
        if (!(den > 0)) break;
        const Eigen::Vector3d next = num / den;
        const double step2 = (next - x).squaredNorm();
        x = next;
        if (step2 < 4e-4 * bw * bw) break;  // steps below 2 % of the bandwidth
      }
      if (joined >= 0) {
        modes[static_cast<std::size_t>(joined)].weight += seeds[s].weight;
        continue;
      }
      bool merged = false;
      for (auto& m : modes) {
        if ((m.position - x).norm() < bw) {
          m.weight += seeds[s].weight;
          merged = true;
          break;
        }
      }
      if (!merged) modes.push_back(JointProposal{x, seeds[s].weight});
    }
    std::stable_sort(modes.begin(), modes.end(),
                     [](const JointProposal& a, const JointProposal& b) { return a.weight > b.weight; });
    if (modes.size() > max_modes) modes.resize(max_modes);
    const double z_c = push_back.empty() ? 0.0 : double(push_back[static_cast<std::size_t>(c)]);
    if (z_c != 0.0 && std::isfinite(z_c)) {
      for (auto& m : modes) {
        const double r = m.position.norm();
        if (r > 1e-9) m.position += z_c * m.position / r;  // along the viewing ray, away from the camera
      }
    }
    out[static_cast<std::size_t>(c)] = std::move(modes);
  }
  return out;
}

}  // namespace rgbd_people::pose
