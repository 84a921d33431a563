// Body-part forest classification (issue 10: the whole skeleton <= 33 ms; the forest's goal < 1 ms
// for a ~100x200 person crop at stride 2 with 3 trees of depth 20).
//
// The forest is synthetic and pessimistic: every root-to-leaf path has exactly 20 tests (random
// splits down to depth 12, then a chain whose tests all evaluate their two probes), ~73k nodes per
// tree (a trained tree of 15k leaves has 30k), so both the work and the cache footprint are upper bounds.
// A second case trains a small forest on hand-made crops to time the trainer per pixel x feature.
//
//   build/bench/bench_forest [--benchmark_repetitions=N]
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <random>

#include "pose/forest_impl.h"
#include "rgbd_people/pose/forest.h"

namespace {

using namespace rgbd_people;
using namespace rgbd_people::pose;

/// A person-like crop: an ellipse of ~100x200 px, depth 2.0-2.3 m, background 10 m around it.
PersonCrop personCrop(int w = 110, int h = 210) {
  PersonCrop c;
  c.depth = cv::Mat(h, w, CV_32FC1, cv::Scalar(10.0f));
  c.mask = cv::Mat(h, w, CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double ex = (x - w / 2.0) / (w / 2.0 - 5), ey = (y - h / 2.0) / (h / 2.0 - 5);
      if (ex * ex + ey * ey > 1) continue;
      c.depth.at<float>(y, x) = static_cast<float>(2.0 + 0.3 * (ex * ex) + 0.02 * std::sin(y * 0.3));
      c.mask.at<std::uint8_t>(y, x) = 255;
    }
  return c;
}

BodyPartForest syntheticForest(int trees, int depth, int random_depth, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> off(-65 * 32, 65 * 32);
  std::uniform_real_distribution<float> th(-0.3f, 0.3f);
  auto impl = std::make_shared<BodyPartForest::Impl>();
  std::size_t leaves = 0;
  for (int t = 0; t < trees; ++t) {
    std::vector<PackedNode> nodes(1);
    std::vector<std::pair<int, int>> open{{0, 0}};  // node, depth
    for (std::size_t i = 0; i < open.size(); ++i) {
      const auto [n, d] = open[i];
      if (d >= depth) {
        nodes[static_cast<std::size_t>(n)].child = -static_cast<int>(leaves++) - 1;
        continue;
      }
      const int child = static_cast<int>(nodes.size());
      nodes.resize(nodes.size() + 2);
      PackedNode& p = nodes[static_cast<std::size_t>(n)];
      p.ux = static_cast<std::int16_t>(off(rng));
      p.uy = static_cast<std::int16_t>(off(rng));
      p.vx = static_cast<std::int16_t>(off(rng));
      p.vy = static_cast<std::int16_t>(off(rng));
      p.threshold = d < random_depth ? th(rng) : 1e9f;  // below random_depth: always left, probes still read
      p.child = child;
      open.push_back({child, d + 1});
      if (d < random_depth)
        open.push_back({child + 1, d + 1});
      else
        nodes[static_cast<std::size_t>(child + 1)].child = -static_cast<int>(leaves++) - 1;
    }
    impl->trees.push_back(std::move(nodes));
  }
  impl->leaf_q.resize(leaves * kBodyClasses);
  for (auto& q : impl->leaf_q) q = static_cast<std::uint8_t>(rng() % 64);
  for (std::size_t l = 0; l < leaves; ++l) impl->leaf_q[l * kBodyClasses] = 1;
  impl->buildLeafFloats();
  impl->push_back.assign(kBodyClasses, 0.039f);
  return BodyPartForest(std::move(impl));
}

void BM_ClassifyCrop(benchmark::State& state) {
  const BodyPartForest forest = syntheticForest(3, 20, 11, 1);
  const PersonCrop crop = personCrop();
  const int stride = static_cast<int>(state.range(0));
  PixelProbabilities out;
  for (auto _ : state) {
    forest.classify(crop, stride, 0, 10.0f, out);
    benchmark::DoNotOptimize(out.probs.data);
  }
  state.counters["pixels"] = static_cast<double>(out.pixels.size());
  state.counters["nodes"] = static_cast<double>(forest.nodes());
  state.counters["ns_per_pixel"] = benchmark::Counter(static_cast<double>(out.pixels.size()),
                                                      benchmark::Counter::kIsIterationInvariantRate |
                                                          benchmark::Counter::kInvert);
}
BENCHMARK(BM_ClassifyCrop)->Arg(2)->Arg(1)->Unit(benchmark::kMicrosecond);

// Training: hand-made crops (a person rectangle with a depth step), one root-to-leaf run per iteration.
void BM_TrainSmall(benchmark::State& state) {
  std::mt19937 rng(3);
  TrainingSet set;
  for (int i = 0; i < 200; ++i) {
    PersonCrop c = personCrop(50, 100);
    cv::Mat labels(c.depth.size(), CV_8UC1, cv::Scalar(kNoLabel));
    const int step = 30 + static_cast<int>(rng() % 40);
    for (int y = 0; y < labels.rows; ++y)
      for (int x = 0; x < labels.cols; ++x)
        if (c.mask.at<std::uint8_t>(y, x)) {
          labels.at<std::uint8_t>(y, x) = y < step ? 3 : (x < 25 ? 12 : 16);
          if (y >= step) c.depth.at<float>(y, x) += 0.2f;
        }
    set.crops.push_back(c);
    set.labels.push_back(labels);
  }
  SkeletonTrainOptions o;
  o.pixels_per_image = 150;
  o.trees = 1;
  o.max_depth = 12;
  o.candidate_features = 200;
  o.candidate_thresholds = 32;
  o.min_samples_leaf = 20;
  o.threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    const BodyPartForest f = trainForest(set, o, SkeletonOptions{}, 1);
    benchmark::DoNotOptimize(f.nodes());
  }
}
BENCHMARK(BM_TrainSmall)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
