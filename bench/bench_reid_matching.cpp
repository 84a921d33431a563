// Re-identification matching cost: signatureDistance per pair (SIFT 20x128 floats, BRIEF 20x32
// bytes) and Gallery::rank over 2000 frames of 28 subjects, brute force vs the exact pruned
// search, beside an OpenCV FLANN kd-tree / LSH over whole signatures (build + query) for scale.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include <opencv2/flann.hpp>

#include "rgbd_people/reid/matching.h"

using namespace rgbd_people;
using namespace rgbd_people::reid;

namespace {

constexpr int kSubjects = 28, kFrames = 2000;

// A subject-like signature: the subject's base descriptor plus noise; ~85 % of the joints valid and
// tracked (the thesis's BIWI probes track 10-20 of 20 joints).
Signature makeSignature(bool binary, int person, std::mt19937& rng, bool all_joints = false) {
  const int cols = binary ? 32 : 128;
  Signature s;
  s.method = binary ? "brief" : "sift";
  s.metric = binary ? Metric::Hamming : Metric::L2;
  s.rows = cv::Mat::zeros(20, cols, binary ? CV_8U : CV_32F);
  s.valid.assign(20, 0);
  s.state.assign(20, JointState::NotTracked);
  s.person = person;
  std::mt19937 base_rng(1000u + unsigned(person));
  std::uniform_real_distribution<float> uni(0.0f, 1.0f);
  std::normal_distribution<float> noise(0.0f, 0.25f);
  std::bernoulli_distribution keep(0.85), flip(0.2);
  for (int j = 0; j < 20; ++j) {
    const bool on = all_joints || keep(rng);
    for (int c = 0; c < cols; ++c) {
      if (binary) {
        std::uint8_t v = std::uint8_t(base_rng() & 0xFF);
        for (int b = 0; b < 8; ++b)
          if (flip(rng)) v = std::uint8_t(v ^ (1u << b));
        s.rows.at<std::uint8_t>(j, c) = v;
      } else {
        s.rows.at<float>(j, c) = uni(base_rng) + noise(rng);
      }
    }
    if (!on) continue;
    s.valid[std::size_t(j)] = 1;
    s.state[std::size_t(j)] = JointState::Tracked;
  }
  return s;
}

void BM_SignatureDistance(benchmark::State& state) {
  const bool binary = state.range(0) == 1;
  std::mt19937 rng(7);
  const Signature a = makeSignature(binary, 1, rng, true), b = makeSignature(binary, 2, rng, true);
  ReidOptions o;
  o.method = binary ? "brief" : "sift";
  for (auto _ : state) benchmark::DoNotOptimize(signatureDistance(a, b, o));
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(binary ? "BRIEF 20x32 bytes" : "SIFT 20x128 floats");
}
BENCHMARK(BM_SignatureDistance)->Arg(0)->Arg(1);

// The sift-keypoints baseline: Lowe's ratio matching of n x n SIFT descriptors per pair.
void BM_KeypointRatio(benchmark::State& state) {
  const int n = int(state.range(0));
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> uni(0.0f, 1.0f);
  auto make = [&]() {
    Signature s;
    s.method = "sift-keypoints";
    s.metric = Metric::KeypointRatio;
    s.per_joint = false;
    s.rows = cv::Mat(n, 128, CV_32F);
    for (int i = 0; i < n * 128; ++i) s.rows.ptr<float>(0)[i] = uni(rng);
    s.valid.assign(std::size_t(n), 1);
    return s;
  };
  const Signature a = make(), b = make();
  ReidOptions o;
  o.method = "sift-keypoints";
  for (auto _ : state) benchmark::DoNotOptimize(signatureDistance(a, b, o));
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(std::to_string(n) + " x " + std::to_string(n) + " keypoints");
}
BENCHMARK(BM_KeypointRatio)->Arg(50)->Arg(200)->Unit(benchmark::kMicrosecond);

void BM_GalleryRank(benchmark::State& state) {
  const bool binary = state.range(0) == 1;
  ReidOptions o;
  o.method = binary ? "brief" : "sift";
  o.search = state.range(1) == 1 ? GallerySearch::Index : GallerySearch::Brute;
  Gallery g(o);
  std::mt19937 rng(11);
  const int frames = int(state.range(2));
  for (int i = 0; i < frames; ++i) g.add(makeSignature(binary, i % kSubjects, rng));
  std::vector<Signature> probes;
  for (int i = 0; i < 64; ++i) probes.push_back(makeSignature(binary, i % kSubjects, rng));
  std::size_t k = 0, right = 0;
  for (auto _ : state) {
    const auto r = g.rank(probes[k % probes.size()]);
    right += r.front().person == probes[k % probes.size()].person;
    ++k;
    benchmark::DoNotOptimize(r.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(std::string(binary ? "BRIEF" : "SIFT") + " " + enumName(o.search) + ", rank-1 " +
                 std::to_string(100.0 * double(right) / double(std::max<std::size_t>(k, 1))) + " %");
}
// Arguments: binary, pruned search, gallery frames.
BENCHMARK(BM_GalleryRank)
    ->Args({0, 0, kFrames})->Args({0, 1, kFrames})->Args({1, 0, kFrames})->Args({1, 1, kFrames})
    ->Args({0, 0, 112})->Args({0, 1, 112})->Args({1, 0, 112})->Args({1, 1, 112})
    ->Unit(benchmark::kMillisecond);

// FLANN over whole signatures (every joint valid: the only case one index serves every probe).
void BM_FlannIndex(benchmark::State& state) {
  const bool binary = state.range(0) == 1;
  const bool build_only = state.range(1) == 1;
  std::mt19937 rng(13);
  const int cols = binary ? 32 * 20 : 128 * 20;
  cv::Mat data(kFrames, cols, binary ? CV_8U : CV_32F), query(1, cols, data.type());
  for (int i = 0; i < kFrames; ++i) makeSignature(binary, i % kSubjects, rng, true).rows.reshape(1, 1).copyTo(data.row(i));
  makeSignature(binary, 3, rng, true).rows.reshape(1, 1).copyTo(query);
  auto params = [&]() -> cv::Ptr<cv::flann::IndexParams> {
    if (binary) return cv::makePtr<cv::flann::LshIndexParams>(12, 20, 2);
    return cv::makePtr<cv::flann::KDTreeIndexParams>(4);
  };
  const cvflann::flann_distance_t dist = binary ? cvflann::FLANN_DIST_HAMMING : cvflann::FLANN_DIST_L2;
  cv::flann::Index index;
  if (!build_only) index.build(data, *params(), dist);
  cv::Mat idx, d;
  for (auto _ : state) {
    if (build_only) {
      cv::flann::Index fresh(data, *params(), dist);
      benchmark::DoNotOptimize(&fresh);
    } else {
      index.knnSearch(query, idx, d, 5, cv::flann::SearchParams(64));
      benchmark::DoNotOptimize(idx.data);
    }
  }
  state.SetLabel(std::string(binary ? "LSH" : "KD-tree x4") + (build_only ? " build" : " query k=5 checks=64"));
}
BENCHMARK(BM_FlannIndex)->Args({0, 1})->Args({0, 0})->Args({1, 1})->Args({1, 0})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
