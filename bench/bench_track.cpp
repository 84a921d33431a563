// The tracker's own cost per frame (issue 5, point 5: Tracker::update <= 1 ms with 10 people,
// online colour appearance), in steady state: N people walk at ~1.3 m/s inside a circle of 4 m radius (turning back at its edge),
// detected every frame at 30 Hz with position noise, each detection carrying ~300 BGR samples of
// its person's two clothing colours plus noise (what the detector hands the tracker). Only the
// update() call is timed (manual time); the per-stage TrackerProfile medians are reported as
// counters (predict / cost / assign / update, microseconds). Also: Munkres on 10x10 and 30x30,
// one UKF predict + update.
//
//   build/bench/bench_track --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <vector>

#include "rgbd_people/core/statistics.h"
#include "rgbd_people/core/assignment.h"
#include "rgbd_people/track/tracker.h"
#include "rgbd_people/track/ukf.h"

namespace {

using namespace rgbd_people;
using namespace rgbd_people::track;

const AppearanceMode kModes[] = {AppearanceMode::Online, AppearanceMode::None, AppearanceMode::Bhattacharyya};

/// People walking in a box, bouncing off its walls and turning a little every frame.
class WalkingCrowd {
 public:
  WalkingCrowd(int people, std::uint64_t seed) : rng_(seed) {
    std::uniform_real_distribution<double> ang(-M_PI, M_PI), speed(1.0, 1.6);
    std::uniform_int_distribution<int> channel(0, 255);
    for (int i = 0; i < people; ++i) {
      Person p;
      // Start on a grid inside the circle (at least 1 m apart) so the first frame gives one track each.
      const int side = int(std::ceil(std::sqrt(double(people))));
      const double w = 1.4 * kHalf;
      p.xy = Eigen::Vector2d(-0.5 * w + w * (i % side + 0.5) / side, -0.5 * w + w * (i / side + 0.5) / side);
      const double a = ang(rng_), s = speed(rng_);
      p.v = Eigen::Vector2d(s * std::cos(a), s * std::sin(a));
      p.height = 1.6 + 0.3 * (rng_() % 100) / 100.0;
      p.shirt = cv::Vec3b(channel(rng_), channel(rng_), channel(rng_));
      p.trousers = cv::Vec3b(channel(rng_), channel(rng_), channel(rng_));
      // A pool of noisy sample sets per person (drawn once: the bench times the tracker, not the rng).
      for (int k = 0; k < kVariants; ++k) p.samples.push_back(samples(p));
      people_.push_back(std::move(p));
    }
  }

  /// The next frame's detections (stamps at 30 Hz), positions in the world (z up).
  TrackerInput next() {
    TrackerInput in;
    in.detections.frame = frame_;
    in.detections.stamp = frame_ / 30.0;
    in.positions_in_world = true;
    in.min_confidence = -1.0;
    std::normal_distribution<double> noise(0.0, 0.05), turn(0.0, 0.02), conf(0.3, 0.2);
    for (Person& p : people_) {
      // Heading: a small random turn, and outside the 4 m circle a turn back towards the centre of at
      // most 90 deg/s (people turn, they do not bounce).
      double a = turn(rng_);
      if (p.xy.norm() > kHalf) {
        const double to_centre = std::atan2(-p.xy.y(), -p.xy.x()) - std::atan2(p.v.y(), p.v.x());
        a += std::clamp(std::remainder(to_centre, 2 * M_PI), -M_PI / 60, M_PI / 60);
      }
      p.v = Eigen::Vector2d(std::cos(a) * p.v.x() - std::sin(a) * p.v.y(), std::sin(a) * p.v.x() + std::cos(a) * p.v.y());
      p.xy += p.v / 30.0;
      Detection d;
      d.world_xyz = Eigen::Vector3d(p.xy.x() + noise(rng_), p.xy.y() + noise(rng_), 0.5 * p.height);
      // Camera 1.2 m above the floor at (-kHalf - 1, 0) looking along +x (optical: x right, y down, z forward).
      d.camera_xyz = Eigen::Vector3d(-d.world_xyz.y(), 1.2 - d.world_xyz.z(), d.world_xyz.x() + kHalf + 1.0);
      d.height = p.height;
      d.confidence = std::max(-0.4, conf(rng_));  // green (>= threshold -1.0 + 0.5)
      d.box = cv::Rect2d(300, 100, 60, 200);
      d.colors = p.samples[std::size_t(frame_) % p.samples.size()];
      in.detections.detections.push_back(std::move(d));
    }
    ++frame_;
    return in;
  }

 private:
  static constexpr double kHalf = 4.0;  // radius of the walking area, m
  static constexpr int kVariants = 16;
  struct Person {
    Eigen::Vector2d xy, v;
    double height = 1.7;
    cv::Vec3b shirt, trousers;
    std::vector<std::vector<cv::Vec3b>> samples;
  };

  /// ~300 BGR samples: 55 % shirt, 45 % trousers, each channel +-20 noise, sample count +-10 %.
  std::vector<cv::Vec3b> samples(const Person& p) {
    std::normal_distribution<double> noise(0.0, 10.0);
    const std::size_t n = 270 + rng_() % 61;
    std::vector<cv::Vec3b> s(n);
    for (std::size_t i = 0; i < n; ++i) {
      const cv::Vec3b& c = i < n * 55 / 100 ? p.shirt : p.trousers;
      for (int ch = 0; ch < 3; ++ch) s[i][ch] = cv::saturate_cast<std::uint8_t>(c[ch] + noise(rng_));
    }
    return s;
  }

  std::mt19937_64 rng_;
  std::vector<Person> people_;
  std::int64_t frame_ = 0;
};


// Tracker::update with range(0) people and appearance kModes[range(1)], after 90 warm-up frames.
// Counters: mean live tracks per frame (= people in steady state), tracks created per 1000 timed
// frames (0 when no track is lost), the median update() wall time per frame (median_us), and the
// median TrackerProfile total and stages in microseconds (other = total minus the four stages).
void BM_TrackerUpdate(benchmark::State& state) {
  const int people = int(state.range(0));
  TrackerOptions o;
  o.appearance = kModes[state.range(1)];
  Tracker tracker(o);
  WalkingCrowd crowd(people, 7);
  for (int f = 0; f < 90; ++f) tracker.update(crowd.next());
  std::vector<double> wall, total, other, predict, cost, assign, update;
  std::size_t tracks = 0, frames = 0;
  const std::size_t created_before = tracker.stats().tracks_created;
  for (auto _ : state) {
    const TrackerInput in = crowd.next();
    const auto t0 = std::chrono::steady_clock::now();
    TrackFrame out = tracker.update(in);
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(out);
    state.SetIterationTime(std::chrono::duration<double>(t1 - t0).count());
    const TrackerProfile& p = tracker.profile();
    wall.push_back(1e-3 * std::chrono::duration<double, std::micro>(t1 - t0).count());
    total.push_back(p.total_ms);
    other.push_back(p.total_ms - p.predict_ms - p.cost_ms - p.assign_ms - p.update_ms);
    predict.push_back(p.predict_ms);
    cost.push_back(p.cost_ms);
    assign.push_back(p.assign_ms);
    update.push_back(p.update_ms);
    tracks += out.tracks.size();
    ++frames;
  }
  state.counters["tracks"] = frames ? double(tracks) / double(frames) : 0.0;
  state.counters["new_per_1k"] = frames ? 1000.0 * double(tracker.stats().tracks_created - created_before) / double(frames) : 0.0;
  // Medians per frame: robust to the other sessions' processes preempting this one (the Time
  // column is the mean, which preemption inflates on the shared machine).
  state.counters["median_us"] = 1e3 * upperMedian(wall);
  state.counters["total_us"] = 1e3 * upperMedian(total);
  state.counters["other_us"] = 1e3 * upperMedian(other);
  state.counters["predict_us"] = 1e3 * upperMedian(predict);
  state.counters["cost_us"] = 1e3 * upperMedian(cost);
  state.counters["assign_us"] = 1e3 * upperMedian(assign);
  state.counters["update_us"] = 1e3 * upperMedian(update);
  state.SetLabel(std::to_string(people) + " people, " + enumName(kModes[state.range(1)]));
}

Eigen::MatrixXd randomCost(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 100.0);
  Eigen::MatrixXd c(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) c(i, j) = u(rng);
  return c;
}

void BM_SolveAssignment(benchmark::State& state) {
  const int n = int(state.range(0));
  std::vector<Eigen::MatrixXd> costs;
  for (int k = 0; k < 16; ++k) costs.push_back(randomCost(n, 100 + std::uint64_t(k)));
  std::size_t k = 0;
  for (auto _ : state) {
    std::vector<int> a = solveAssignment(costs[k++ % costs.size()]);
    benchmark::DoNotOptimize(a);
  }
  state.SetLabel(std::to_string(n) + "x" + std::to_string(n));
}

// One frame of one track: predict by 1/30 s, predicted measurement with velocity, update.
void BM_UkfPredictUpdate(benchmark::State& state) {
  ConstantVelocityUkf ukf(Eigen::Vector2d(1.0, 2.0), 0.01, 1.0);
  UkfMeasurement m;
  m.with_velocity = true;
  m.R = Eigen::Vector4d(0.01, 0.01, 0.09, 0.09).asDiagonal();
  double t = 0;
  for (auto _ : state) {
    t += 1.0 / 30.0;
    ukf.predict(1.0 / 30.0, 4.0);
    m.z = Eigen::Vector4d(1.0 + 1.2 * t, 2.0, 1.2, 0.0);
    const UkfPrediction p = ukf.predictMeasurement(m);
    ukf.update(m, p);
    benchmark::DoNotOptimize(ukf.state());
  }
}

BENCHMARK(BM_TrackerUpdate)
    ->ArgsProduct({{1, 5, 10, 20}, {0, 1, 2}})
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SolveAssignment)->Arg(10)->Arg(30)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_UkfPredictUpdate)->Unit(benchmark::kNanosecond);

}  // namespace

BENCHMARK_MAIN();
