// The online colour appearance classifier (thesis 3.5) at its defaults (HSV, 16 bins, 250 weak
// classifiers, 50 selectors). Budgets (the whole tracker <= 1 ms per frame with 10 people):
// update with 1 positive + 9 negatives <= 60 us, confidence() <= 3 us, fromBgr of 400 samples <= 30 us.
//
//   build/bench/bench_color [--benchmark_repetitions=N]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>
#include <vector>

#include "rgbd_people/track/color_classifier.h"

namespace {

using namespace rgbd_people;
using namespace rgbd_people::track;

struct Outfit {
  cv::Vec3b shirt, trousers;
};

Outfit randomOutfit(std::mt19937& rng) {
  auto c = [&] { return static_cast<std::uint8_t>(rng() % 256); };
  return {cv::Vec3b(c(), c(), c()), cv::Vec3b(c(), c(), c())};
}

/// 400 noisy samples of a person: 50 % shirt, 40 % trousers, 10 % skin (BGR).
std::vector<cv::Vec3b> personSamples(const Outfit& o, std::mt19937& rng, std::size_t n = 400) {
  auto channel = [&](int v) { return static_cast<std::uint8_t>(std::clamp(v + static_cast<int>(rng() % 37) - 18, 0, 255)); };
  const cv::Vec3b skin(120, 150, 210);
  std::vector<cv::Vec3b> s(n);
  for (auto& p : s) {
    const unsigned r = rng() % 10;
    const cv::Vec3b& c = r < 5 ? o.shirt : (r < 9 ? o.trousers : skin);
    p = cv::Vec3b(channel(c[0]), channel(c[1]), channel(c[2]));
  }
  return s;
}

/// Histograms of ten people, `frames` noisy versions each.
std::vector<std::vector<ColorHistogram>> tenPeople(const ColorClassifierOptions& o, int frames) {
  std::vector<std::vector<ColorHistogram>> people(10);
  std::mt19937 rng(5);
  for (auto& p : people) {
    const Outfit outfit = randomOutfit(rng);
    for (int f = 0; f < frames; ++f)
      p.push_back(ColorHistogram::fromBgr(personSamples(outfit, rng), o.color_space, o.bins,
                                          o.max_samples));
  }
  return people;
}

void BM_FromBgr400(benchmark::State& state) {
  const ColorSpace space = static_cast<ColorSpace>(state.range(0));
  std::mt19937 rng(1);
  const std::vector<cv::Vec3b> s = personSamples(randomOutfit(rng), rng);
  for (auto _ : state) {
    ColorHistogram h = ColorHistogram::fromBgr(s, space, 16);
    benchmark::DoNotOptimize(h);
  }
  state.SetLabel(toString(space));
}

// One frame of a track's training: its person positive, the nine others negative.
void BM_Update1Pos9Neg(benchmark::State& state) {
  const ColorClassifierOptions o;
  const auto people = tenPeople(o, 8);
  OnlineColorClassifier c(o, 1);
  std::size_t frame = 0;
  std::vector<const ColorHistogram*> negs(9);
  for (auto _ : state) {
    const std::size_t f = frame++ % 8;
    for (int k = 1; k < 10; ++k) negs[k - 1] = &people[k][f];
    c.update(people[0][f], negs);
  }
  benchmark::DoNotOptimize(c.updates());
}

void BM_Confidence(benchmark::State& state) {
  const ColorClassifierOptions o;
  const auto people = tenPeople(o, 8);
  OnlineColorClassifier c(o, 1);
  std::vector<const ColorHistogram*> negs(9);
  for (int f = 0; f < 8; ++f) {
    for (int k = 1; k < 10; ++k) negs[k - 1] = &people[k][f];
    c.update(people[0][f], negs);
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const double v = c.confidence(people[i % 10][i % 8]);
    ++i;
    benchmark::DoNotOptimize(v);
  }
}

BENCHMARK(BM_FromBgr400)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_Update1Pos9Neg)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_Confidence)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
