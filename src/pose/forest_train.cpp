// Training of the body-part forest (include/rgbd_people/pose/forest.h; Shotton et al. 2011, sec. 3.3;
// docs/skeleton-model-format.md, "Training").
//
// Breadth-first per tree: every level's open nodes are searched together; the work is cut into
// fixed (node, block of features) tasks that threads take in any order, each writing only its own
// result slot, and the results are reduced in task order, so the trees do not depend on the thread
// count. Every random number comes from a counter-based generator keyed by (seed, tree, node,
// feature) or (seed, tree, crop).
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "pose/forest_impl.h"
#include "rgbd_people/core/error.h"

namespace rgbd_people::pose {
namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// ---- deterministic random numbers --------------------------------------------------------------------

std::uint64_t mix(std::uint64_t x) {  // splitmix64 finalizer
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}
std::uint64_t key(std::uint64_t a, std::uint64_t b) { return mix(a ^ mix(b + 0x632BE59BD9B4E019ull)); }

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : s_(seed) {}
  std::uint64_t next() { return mix(s_++ * 0xD1B54A32D192ED03ull + 0x8CB92BA72F3D8DD7ull); }
  double uniform() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }  // [0, 1)
  std::uint64_t below(std::uint64_t n) { return n ? next() % n : 0; }

 private:
  std::uint64_t s_;
};

// ---- training samples ---------------------------------------------------------------------------------

struct CropView {
  const float* data;
  std::size_t step;
  int cols, rows;
};

struct Sample {
  std::uint32_t crop;
  std::int16_t x, y;
  float depth;
  std::uint8_t label;
};

struct Feature {
  std::int16_t ux, uy, vx, vy;
};

// Fraction of candidate features that are unary (v = 0: f = d(x + u / d(x)) - d(x)), project choice.
constexpr double kUnaryFraction = 0.25;
// Thresholds are picked on at most this many of the node's pixels (evenly spaced), project choice.
constexpr std::size_t kThresholdSubsample = 1000;
constexpr int kFeatureBlock = 16;

Feature drawFeature(std::uint64_t node_key, int index, double max_offset) {
  Rng rng(key(node_key, static_cast<std::uint64_t>(index)));
  auto off = [&] {
    const double o = (2.0 * rng.uniform() - 1.0) * max_offset;
    return static_cast<std::int16_t>(std::lround(o * kOffsetScale));
  };
  Feature f{};
  f.ux = off();
  f.uy = off();
  if (rng.uniform() >= kUnaryFraction) {
    f.vx = off();
    f.vy = off();
  }
  return f;
}

inline float response(const Feature& f, const Sample& s, const CropView* crops, float background) {
  constexpr float k = 1.0f / kOffsetScale;
  const CropView& c = crops[s.crop];
  return featureResponse(f.ux * k, f.uy * k, f.vx * k, f.vy * k, c.data, c.step, c.cols, c.rows, s.x, s.y, s.depth,
                         background);
}

// n log2 n, tabulated for small counts.
class NLogN {
 public:
  NLogN() : t_(kSize) {
    t_[0] = 0;
    for (int i = 1; i < kSize; ++i) t_[static_cast<std::size_t>(i)] = i * std::log2(static_cast<double>(i));
  }
  double operator()(std::uint32_t n) const {
    return n < static_cast<std::uint32_t>(kSize) ? t_[n] : n * std::log2(static_cast<double>(n));
  }

 private:
  static constexpr int kSize = 1 << 14;
  std::vector<double> t_;
};
const NLogN& nlogn() {
  static const NLogN t;
  return t;
}

// Sum over classes of c log c for a histogram, and its total.
double histTerm(const std::uint32_t* h, std::uint32_t& total) {
  const NLogN& f = nlogn();
  double s = 0;
  total = 0;
  for (int c = 0; c < kBodyClasses; ++c) {
    s += f(h[c]);
    total += h[c];
  }
  return s;
}
// n H(hist) in bits x n: n log n - sum c log c.
double weightedEntropy(const std::uint32_t* h) {
  std::uint32_t n;
  const double s = histTerm(h, n);
  return nlogn()(n) - s;
}

struct SplitResult {
  double gain = -1;  // bits
  float threshold = 0;
  Feature feature{};
  int index = -1;  // feature index within the node (ties: the lower wins)
};

struct NodeJob {
  int node;               // index in the tree
  std::size_t begin, end;  // range of the tree's sample order
  std::uint64_t key;
  double parent_entropy_n;  // n H(parent)
};

struct Task {
  int job;
  int first, last;  // feature indices
};

class Trainer {
 public:
  Trainer(const TrainingSet& set, const SkeletonTrainOptions& o, const SkeletonOptions& sk, std::uint64_t seed,
          const std::function<void(const std::string&)>& progress)
      : set_(set), opt_(o), background_(static_cast<float>(sk.background_depth)), seed_(seed), progress_(progress) {
    crops_.reserve(set.size());
    for (const auto& c : set.crops) crops_.push_back({c.depth.ptr<float>(0), c.depth.step1(), c.depth.cols, c.depth.rows});
  }

  void say(const std::string& s) const {
    if (progress_) progress_(s);
  }

  // Samples of one tree: up to `per_image` body pixels of each crop, drawn without replacement.
  std::vector<Sample> sampleTree(int tree, int per_image) const {
    std::vector<Sample> out;
    std::vector<std::pair<std::int16_t, std::int16_t>> body;
    for (std::size_t i = 0; i < set_.size(); ++i) {
      const cv::Mat& lab = set_.labels[i];
      const cv::Mat& dep = set_.crops[i].depth;
      const cv::Mat& msk = set_.crops[i].mask;
      body.clear();
      for (int y = 0; y < lab.rows; ++y) {
        const auto* l = lab.ptr<std::uint8_t>(y);
        const auto* m = msk.ptr<std::uint8_t>(y);
        const float* d = dep.ptr<float>(y);
        for (int x = 0; x < lab.cols; ++x)
          if (l[x] != kNoLabel && m[x] && d[x] > 0 && std::isfinite(d[x]))
            body.emplace_back(static_cast<std::int16_t>(x), static_cast<std::int16_t>(y));
      }
      Rng rng(key(key(seed_, 1000 + static_cast<std::uint64_t>(tree)), i));
      const std::size_t k = std::min(body.size(), static_cast<std::size_t>(per_image));
      for (std::size_t j = 0; j < k; ++j) {  // partial Fisher-Yates
        std::swap(body[j], body[j + rng.below(body.size() - j)]);
        const auto [x, y] = body[j];
        out.push_back({static_cast<std::uint32_t>(i), x, y, dep.at<float>(y, x), lab.at<std::uint8_t>(y, x)});
      }
    }
    return out;
  }

  // Best split of one task's features over a job's samples.
  SplitResult searchTask(const NodeJob& job, int first, int last, const std::vector<Sample>& samples,
                         const std::vector<std::uint32_t>& order, std::vector<float>& scratch,
                         std::vector<std::uint32_t>& hist) const {
    SplitResult best;
    const std::size_t n = job.end - job.begin;
    const int T = opt_.candidate_thresholds;
    const std::size_t m = std::min(n, kThresholdSubsample);
    std::vector<float> th, padded;
    th.reserve(static_cast<std::size_t>(T));
    for (int fi = first; fi < last; ++fi) {
      const Feature f = drawFeature(job.key, fi, opt_.max_offset);
      // Thresholds: quantiles of the responses on an evenly spaced subsample (midpoints of neighbours).
      scratch.resize(m);
      for (std::size_t j = 0; j < m; ++j)
        scratch[j] = response(f, samples[order[job.begin + j * n / m]], crops_.data(), background_);
      std::sort(scratch.begin(), scratch.end());
      th.clear();
      for (int k = 0; k < T; ++k) {
        const std::size_t idx = (static_cast<std::size_t>(k) + 1) * m / (static_cast<std::size_t>(T) + 1);
        if (idx == 0 || idx >= m) continue;
        if (scratch[idx - 1] == scratch[idx]) continue;
        const float t = 0.5f * (scratch[idx - 1] + scratch[idx]);
        if (th.empty() || t > th.back()) th.push_back(t);
      }
      if (th.empty()) continue;
      const std::size_t bins = th.size() + 1;
      hist.assign(bins * kBodyClasses, 0);
      // Branchless search: thresholds padded with +inf to 2^k - 1 entries (2^k >= bins); the bin is
      // the number of thresholds <= r, as std::upper_bound would give.
      std::size_t pow2 = 1;
      while (pow2 < bins) pow2 *= 2;
      padded.assign(pow2 - 1, std::numeric_limits<float>::infinity());
      std::copy(th.begin(), th.end(), padded.begin());
      const float* pt = padded.data();
      for (std::size_t j = job.begin; j < job.end; ++j) {
        const Sample& s = samples[order[j]];
        const float r = response(f, s, crops_.data(), background_);
        std::size_t b = 0;
        for (std::size_t half = pow2 / 2; half >= 1; half /= 2) b += (pt[b + half - 1] <= r) ? half : 0;
        ++hist[b * kBodyClasses + s.label];
      }
      // Threshold k: bins 0..k go left (r < th[k]).
      std::array<std::uint32_t, kBodyClasses> left{}, right{};
      for (std::size_t b = 0; b < bins; ++b)
        for (int c = 0; c < kBodyClasses; ++c) right[static_cast<std::size_t>(c)] += hist[b * kBodyClasses + static_cast<std::size_t>(c)];
      for (std::size_t k = 0; k < th.size(); ++k) {
        for (int c = 0; c < kBodyClasses; ++c) {
          const std::uint32_t v = hist[k * kBodyClasses + static_cast<std::size_t>(c)];
          left[static_cast<std::size_t>(c)] += v;
          right[static_cast<std::size_t>(c)] -= v;
        }
        const double children = weightedEntropy(left.data()) + weightedEntropy(right.data());
        const double gain = (job.parent_entropy_n - children) / static_cast<double>(n);
        if (gain > best.gain) {
          best.gain = gain;
          best.threshold = th[k];
          best.feature = f;
          best.index = fi;
        }
      }
    }
    return best;
  }

  // Searches all jobs with the thread pool; returns the best split per job.
  std::vector<SplitResult> searchJobs(const std::vector<NodeJob>& jobs, int features, const std::vector<Sample>& samples,
                                      const std::vector<std::uint32_t>& order) const {
    std::vector<Task> tasks;
    for (std::size_t j = 0; j < jobs.size(); ++j)
      for (int f = 0; f < features; f += kFeatureBlock)
        tasks.push_back({static_cast<int>(j), f, std::min(features, f + kFeatureBlock)});
    std::vector<SplitResult> results(tasks.size());
    std::atomic<std::size_t> next{0};
    auto worker = [&] {
      std::vector<float> scratch;
      std::vector<std::uint32_t> hist;
      for (;;) {
        const std::size_t t = next.fetch_add(1);
        if (t >= tasks.size()) break;
        const Task& task = tasks[t];
        results[t] = searchTask(jobs[static_cast<std::size_t>(task.job)], task.first, task.last, samples, order,
                                scratch, hist);
      }
    };
    const int threads = std::max(1, std::min<int>(opt_.threads, static_cast<int>(tasks.size())));
    std::vector<std::thread> pool;
    for (int i = 1; i < threads; ++i) pool.emplace_back(worker);
    worker();
    for (auto& th : pool) th.join();
    // Reduce in task order: the first task with the strictly largest gain wins.
    std::vector<SplitResult> best(jobs.size());
    for (std::size_t t = 0; t < tasks.size(); ++t) {
      SplitResult& b = best[static_cast<std::size_t>(tasks[t].job)];
      if (results[t].gain > b.gain) b = results[t];
    }
    return best;
  }

  struct TreeStats {
    std::size_t pixels = 0, nodes = 0, leaves = 0;
    int depth = 0;
    bool stopped_by_budget = false;
  };

  // Trains one tree; appends its leaves to `leaf_q`.
  std::vector<PackedNode> trainTree(int tree, int per_image, std::vector<std::uint8_t>& leaf_q, TreeStats& stats,
                                    Clock::time_point t0, double budget_s) const {
    const std::vector<Sample> samples = sampleTree(tree, per_image);
    stats.pixels = samples.size();
    std::vector<std::uint32_t> order(samples.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<std::uint32_t>(i);
    std::vector<PackedNode> nodes(1);
    struct Open {
      int node;
      std::size_t begin, end;
    };
    std::vector<Open> level{{0, 0, samples.size()}};
    const std::uint64_t tree_key = key(seed_, static_cast<std::uint64_t>(tree));
    auto histogram = [&](const Open& o) {
      std::array<std::uint32_t, kBodyClasses> h{};
      for (std::size_t j = o.begin; j < o.end; ++j) ++h[samples[order[j]].label];
      return h;
    };
    auto makeLeaf = [&](const Open& o) {
      const auto h = histogram(o);
      const std::uint32_t n = static_cast<std::uint32_t>(o.end - o.begin);
      const std::size_t leaf = leaf_q.size() / kBodyClasses;
      for (int c = 0; c < kBodyClasses; ++c) {
        // Quantized to 0..255; an empty node (never made by training) gets a uniform distribution.
        const double p = n ? static_cast<double>(h[static_cast<std::size_t>(c)]) / n : 1.0 / kBodyClasses;
        leaf_q.push_back(static_cast<std::uint8_t>(std::lround(p * 255.0)));
      }
      nodes[static_cast<std::size_t>(o.node)].child = -static_cast<std::int32_t>(leaf) - 1;
      ++stats.leaves;
    };
    for (int depth = 0; !level.empty(); ++depth) {
      std::vector<NodeJob> jobs;
      std::vector<Open> searched;
      const bool over_budget = secondsSince(t0) > budget_s;
      if (over_budget && depth < opt_.max_depth) stats.stopped_by_budget = true;
      for (const Open& o : level) {
        const auto h = histogram(o);
        const std::size_t n = o.end - o.begin;
        int nonzero = 0;
        for (auto v : h) nonzero += v ? 1 : 0;
        if (depth >= opt_.max_depth || n < static_cast<std::size_t>(opt_.min_samples_leaf) || nonzero <= 1 ||
            over_budget) {
          makeLeaf(o);
          continue;
        }
        jobs.push_back({o.node, o.begin, o.end, key(tree_key, static_cast<std::uint64_t>(o.node)),
                        weightedEntropy(h.data())});
        searched.push_back(o);
      }
      std::size_t level_pixels = 0;
      for (const Open& o : searched) level_pixels += o.end - o.begin;
      const std::vector<SplitResult> best = searchJobs(jobs, opt_.candidate_features, samples, order);
      std::vector<Open> next;
      int splits = 0;
      for (std::size_t j = 0; j < jobs.size(); ++j) {
        const Open& o = searched[j];
        const SplitResult& b = best[j];
        if (b.index < 0 || !(b.gain >= opt_.min_gain) || b.gain <= 0) {
          makeLeaf(o);
          continue;
        }
        // Partition the node's pixels (stable: the order stays a function of the data alone).
        const auto mid = std::stable_partition(order.begin() + static_cast<std::ptrdiff_t>(o.begin),
                                               order.begin() + static_cast<std::ptrdiff_t>(o.end),
                                               [&](std::uint32_t i) {
                                                 return response(b.feature, samples[i], crops_.data(), background_) <
                                                        b.threshold;
                                               });
        const std::size_t split = static_cast<std::size_t>(mid - order.begin());
        if (split == o.begin || split == o.end) {  // cannot happen with subsample thresholds in range; be safe
          makeLeaf(o);
          continue;
        }
        const int child = static_cast<int>(nodes.size());
        nodes.resize(nodes.size() + 2);
        PackedNode& nd = nodes[static_cast<std::size_t>(o.node)];
        nd.ux = b.feature.ux;
        nd.uy = b.feature.uy;
        nd.vx = b.feature.vx;
        nd.vy = b.feature.vy;
        nd.threshold = b.threshold;
        nd.child = child;
        next.push_back({child, o.begin, split});
        next.push_back({child + 1, split, o.end});
        ++splits;
      }
      if (!jobs.empty()) {
        stats.depth = depth + 1;
        char line[200];
        std::snprintf(line, sizeof line, "tree %d level %d: %zu nodes searched, %d split, %zu pixels, %.1f s elapsed",
                      tree, depth, jobs.size(), splits, level_pixels, secondsSince(t0));
        say(line);
      }
      level = std::move(next);
    }
    stats.nodes = nodes.size();
    return nodes;
  }

  // Seconds per (pixel x candidate feature) of a root search on a subsample of tree 0.
  double calibrate(std::size_t& pixels_measured) const {
    std::vector<Sample> samples = sampleTree(0, opt_.pixels_per_image);
    const std::size_t n = std::min<std::size_t>(samples.size(), 20000);
    std::vector<std::uint32_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<std::uint32_t>(i * samples.size() / n);
    pixels_measured = n;
    std::array<std::uint32_t, kBodyClasses> h{};
    for (auto i : order) ++h[samples[i].label];
    const int features = std::min(opt_.candidate_features, std::max(kFeatureBlock * opt_.threads, 64));
    const std::vector<NodeJob> jobs{{0, 0, n, key(seed_, 0xCA1Bull), weightedEntropy(h.data())}};
    const auto t = Clock::now();
    searchJobs(jobs, features, samples, order);
    const double s = secondsSince(t);
    return s / (static_cast<double>(n) * features);
  }

 private:
  const TrainingSet& set_;
  const SkeletonTrainOptions& opt_;
  float background_;
  std::uint64_t seed_;
  const std::function<void(const std::string&)>& progress_;
  std::vector<CropView> crops_;
};

void checkSet(const TrainingSet& set) {
  const std::string src = "training set";
  if (set.crops.empty()) throw Error(src, "no training crops");
  if (set.labels.size() != set.crops.size())
    throw Error(src, std::to_string(set.crops.size()) + " crops but " + std::to_string(set.labels.size()) + " label images");
  if (!set.joints.empty() && set.joints.size() != set.crops.size())
    throw Error(src, std::to_string(set.crops.size()) + " crops but " + std::to_string(set.joints.size()) + " joint lists");
  if (set.crops.size() > std::numeric_limits<std::uint32_t>::max()) throw Error(src, "too many crops");
  std::size_t body = 0;
  for (std::size_t i = 0; i < set.size(); ++i) {
    const PersonCrop& c = set.crops[i];
    const cv::Mat& l = set.labels[i];
    const std::string at = "crop " + std::to_string(i) + ": ";
    if (c.depth.empty()) continue;  // an empty crop contributes nothing
    if (c.depth.type() != CV_32FC1 || c.mask.type() != CV_8UC1 || c.mask.size() != c.depth.size())
      throw Error(src, at + "depth must be CV_32FC1 with a CV_8UC1 mask of its size");
    if (l.type() != CV_8UC1 || l.size() != c.depth.size()) throw Error(src, at + "labels must be CV_8UC1 of the crop's size");
    if (c.depth.cols > 32767 || c.depth.rows > 32767) throw Error(src, at + "crop larger than 32767 pixels");
    if (!set.joints.empty() && !set.joints[i].empty() && set.joints[i].size() != static_cast<std::size_t>(kBodyClasses))
      throw Error(src, at + std::to_string(set.joints[i].size()) + " joints (expected " + std::to_string(kBodyClasses) + ")");
    for (int y = 0; y < l.rows; ++y) {
      const auto* p = l.ptr<std::uint8_t>(y);
      for (int x = 0; x < l.cols; ++x) {
        if (p[x] == kNoLabel) continue;
        if (p[x] >= kBodyClasses)
          throw Error(src, at + "label " + std::to_string(p[x]) + " at (" + std::to_string(x) + ", " + std::to_string(y) +
                               ") is neither a class (0-19) nor 255");
        ++body;
      }
    }
  }
  if (body == 0) throw Error(src, "no labelled body pixels");
}

// Shotton's z_c: per class, mean of (true joint depth - pixel depth), clamped to [0, 0.15] m.
std::vector<float> learnPushBack(const TrainingSet& set) {
  constexpr float kFallback = 0.039f;  // Shotton et al. 2011 (learned z_c ~ 0.039 m) for classes never seen
  std::vector<double> sum(kBodyClasses, 0.0);
  std::vector<std::size_t> count(kBodyClasses, 0);
  for (std::size_t i = 0; i < set.size() && i < set.joints.size(); ++i) {
    if (set.joints[i].size() != static_cast<std::size_t>(kBodyClasses) || set.crops[i].depth.empty()) continue;
    const cv::Mat& l = set.labels[i];
    const cv::Mat& d = set.crops[i].depth;
    const cv::Mat& m = set.crops[i].mask;
    for (int y = 0; y < l.rows; ++y)
      for (int x = 0; x < l.cols; ++x) {
        const std::uint8_t c = l.at<std::uint8_t>(y, x);
        const float z = d.at<float>(y, x);
        if (c >= kBodyClasses || !m.at<std::uint8_t>(y, x) || !(z > 0) || !std::isfinite(z)) continue;
        const float jz = set.joints[i][c].z();
        if (!std::isfinite(jz)) continue;
        sum[c] += jz - z;
        ++count[c];
      }
  }
  std::vector<float> out(kBodyClasses, kFallback);
  for (int c = 0; c < kBodyClasses; ++c)
    if (count[static_cast<std::size_t>(c)])
      out[static_cast<std::size_t>(c)] =
          static_cast<float>(std::clamp(sum[static_cast<std::size_t>(c)] / count[static_cast<std::size_t>(c)], 0.0, 0.15));
  return out;
}

std::string jsonNumber(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

}  // namespace

BodyPartForest BodyPartForest::withMetadata(std::string metadata) const {
  auto impl = std::make_shared<Impl>(this->impl());
  impl->metadata = std::move(metadata);
  return BodyPartForest(std::move(impl));
}

BodyPartForest trainForest(const TrainingSet& set, const SkeletonTrainOptions& options, const SkeletonOptions& skeleton,
                           std::uint64_t seed, const std::function<void(const std::string&)>& progress) {
  options.validate();
  skeleton.validate();
  if (options.max_offset > kMaxOffset)
    throw Error("skeleton_train", "max_offset: must be <= " + jsonNumber(kMaxOffset) + " (model offsets are int16)");
  checkSet(set);
  const auto t0 = Clock::now();
  Trainer trainer(set, options, skeleton, seed, progress);

  // Calibration: time a root search on a subsample, extrapolate, shrink pixels per image to fit.
  std::size_t cal_pixels = 0;
  const double rate = trainer.calibrate(cal_pixels);
  std::size_t body_pixels = 0;
  {
    const std::vector<Sample> s0 = trainer.sampleTree(0, options.pixels_per_image);
    body_pixels = s0.size();
  }
  const double levels_for = std::log2(std::max(2.0, static_cast<double>(body_pixels) / options.min_samples_leaf)) + 4;
  const double levels = std::min<double>(options.max_depth, std::ceil(levels_for));
  const double projected = rate * static_cast<double>(body_pixels) * options.candidate_features * levels * options.trees;
  const double budget_s = options.budget_minutes * 60.0;
  int per_image = options.pixels_per_image;
  if (projected > 0.9 * budget_s) {
    per_image = std::max(1, static_cast<int>(std::floor(options.pixels_per_image * 0.9 * budget_s / projected)));
  }
  {
    char line[300];
    std::snprintf(line, sizeof line,
                  "calibration: %.1f ns per pixel x feature (%zu pixels, %d threads); projected %.0f s for %zu pixels "
                  "per tree x %.0f levels x %d trees; budget %.0f s -> %d pixels per image",
                  rate * 1e9, cal_pixels, options.threads, projected, body_pixels, levels, options.trees, budget_s,
                  per_image);
    trainer.say(line);
  }

  auto impl = std::make_shared<BodyPartForest::Impl>();
  std::vector<Trainer::TreeStats> stats(static_cast<std::size_t>(options.trees));
  for (int t = 0; t < options.trees; ++t) {
    const auto tt = Clock::now();
    impl->trees.push_back(trainer.trainTree(t, per_image, impl->leaf_q, stats[static_cast<std::size_t>(t)], t0, budget_s));
    const auto& st = stats[static_cast<std::size_t>(t)];
    char line[200];
    std::snprintf(line, sizeof line, "tree %d done: %zu pixels, %zu nodes, %zu leaves, depth %d, %.1f s%s", t, st.pixels,
                  st.nodes, st.leaves, st.depth, secondsSince(tt), st.stopped_by_budget ? " (stopped by the budget)" : "");
    trainer.say(line);
  }
  impl->buildLeafFloats();
  impl->push_back = learnPushBack(set);

  // Metadata: the training record (JSON). Timing and thread count live only here; the trees,
  // leaves and push-back depths do not depend on them.
  std::string m = "{\"format\":\"rgbd_people body-part forest\",\"seed\":" + std::to_string(seed);
  m += ",\"options\":{";
  bool first = true;
  SkeletonTrainOptions copy = options;
  struct Visitor {
    std::string& m;
    bool& first;
    void add(const char* k, const std::string& v) {
      m += std::string(first ? "" : ",") + "\"" + k + "\":" + v;
      first = false;
    }
    void operator()(const char* k, int& v, const char*, const char*, const char*) { add(k, std::to_string(v)); }
    void operator()(const char* k, double& v, const char*, const char*, const char*) { add(k, jsonNumber(v)); }
  } visitor{m, first};
  copy.visit(visitor);
  m += "},\"focal_px\":" + jsonNumber(skeleton.focal_px) + ",\"background_depth\":" + jsonNumber(skeleton.background_depth);
  m += ",\"images\":" + std::to_string(set.size()) + ",\"pixels_per_image_used\":" + std::to_string(per_image);
  std::string px, nd, lv, dp;
  bool budget_stop = false;
  for (std::size_t t = 0; t < stats.size(); ++t) {
    const std::string sep = t ? "," : "";
    px += sep + std::to_string(stats[t].pixels);
    nd += sep + std::to_string(stats[t].nodes);
    lv += sep + std::to_string(stats[t].leaves);
    dp += sep + std::to_string(stats[t].depth);
    budget_stop = budget_stop || stats[t].stopped_by_budget;
  }
  m += ",\"pixels_per_tree\":[" + px + "],\"nodes\":[" + nd + "],\"leaves\":[" + lv + "],\"depth\":[" + dp + "]";
  m += ",\"calibration\":{\"ns_per_pixel_feature\":" + jsonNumber(rate * 1e9) + ",\"projected_s\":" + jsonNumber(projected) +
       "},\"stopped_by_budget\":" + std::string(budget_stop ? "true" : "false");
  m += ",\"seconds\":" + jsonNumber(secondsSince(t0)) + "}";
  impl->metadata = std::move(m);
  char line[120];
  std::snprintf(line, sizeof line, "forest trained: %d trees, %zu leaves, %.1f s", options.trees, impl->leaves(),
                secondsSince(t0));
  trainer.say(line);
  return BodyPartForest(std::move(impl));
}

}  // namespace rgbd_people::pose
