// Detection's building blocks on one core (they were timed inside unit tests before; speed is a
// benchmark's job): ground-plane initialisation and tracking on 20 000 points of a KTP-like frame,
// and the image classifiers' score of one person window (OpenCV's Dalal-Triggs and PCL's HOG + SVM,
// re-implemented). Budgets (docs/detection.md): initialisation <= 30 ms, tracking <= 5 ms, a window
// <= 20 ms. Run: bench_detect --benchmark_repetitions=5 (the SVM file: ../shared/data/pcl-people-svm).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>
#include <vector>

#include "rgbd_people/core/frame.h"
#include "rgbd_people/detect/ground_estimator.h"
#include "rgbd_people/detect/person_classifier.h"
#include "rgbd_people/sim/scenario.h"
#include "rgbd_people/sim/world.h"

namespace {

using namespace rgbd_people;

// Frame 200 of ktp-group-still at VGA (five people in front of the robot) with its ground truth.
const sim::WorldFrame& groupFrame() {
  static const sim::WorldFrame frame = [] {
    sim::World world(sim::builtinScenario("ktp-group-still", 1), sim::WorldOptions(), 1);
    sim::WorldFrame wf;
    while (world.nextIndex() <= 200 && world.next(wf)) {
    }
    wf.sensor.frame.color = wf.sensor.frame.color.clone();
    return wf;
  }();
  return frame;
}

std::vector<Eigen::Vector3f> twentyThousandPoints() {
  const Frame& f = groupFrame().sensor.frame;
  const cv::Mat pts = f.hasPoints() ? f.points : depthToPoints(f.depth, f.depth_intrinsics);
  std::vector<Eigen::Vector3f> all;
  for (int v = 0; v < pts.rows; ++v)
    for (int u = 0; u < pts.cols; ++u) {
      const cv::Vec3f p = pts.at<cv::Vec3f>(v, u);
      if (std::isfinite(p[2])) all.emplace_back(p[0], p[1], p[2]);
    }
  std::vector<Eigen::Vector3f> out;
  for (std::size_t i = 0; i < 20000; ++i) out.push_back(all[i * all.size() / 20000]);
  return out;
}

void BM_GroundInitialisation(benchmark::State& state) {
  const auto cloud = twentyThousandPoints();
  for (auto _ : state) {
    detect::GroundEstimator g;
    benchmark::DoNotOptimize(g.update(cloud));
  }
  state.counters["points"] = double(cloud.size());
}
BENCHMARK(BM_GroundInitialisation)->Unit(benchmark::kMillisecond);

void BM_GroundTracking(benchmark::State& state) {
  const auto cloud = twentyThousandPoints();
  detect::GroundEstimator g;
  if (g.update(cloud).status != detect::GroundStatus::Initialised) state.SkipWithError("no ground plane");
  for (auto _ : state) benchmark::DoNotOptimize(g.update(cloud));
}
BENCHMARK(BM_GroundTracking)->Unit(benchmark::kMillisecond);

// One window around a person of the frame (its true box), scored by the classifier of range(0):
// 0 OpenCV's Dalal-Triggs, 1 PCL's HOG + SVM (skipped without the SVM file).
void BM_PersonWindow(benchmark::State& state) {
  const sim::WorldFrame& wf = groupFrame();
  if (wf.truth.persons.empty()) {
    state.SkipWithError("nobody in the frame");
    return;
  }
  const cv::Rect2d box = wf.truth.persons.front().box;
  std::unique_ptr<detect::PersonClassifier> c;
  if (state.range(0) == 0) {
    c = detect::makeOpenCvClassifier();
  } else {
    const std::string svm = std::string(RGBDP_SHARED_DATA) + "/pcl-people-svm/trainedLinearSVMForPeopleDetectionWithHOG.yaml";
    if (!std::filesystem::exists(svm)) {
      state.SkipWithError(("no " + svm).c_str());
      return;
    }
    c = detect::makePclClassifier(detect::loadLinearSvm(svm));
  }
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(c->score(wf.sensor.frame.color, {box.x + (i++ % 7), box.y, box.width, box.height}));
  }
  state.SetLabel(c->name() + ", " + std::to_string(int(box.height)) + " px window");
}
BENCHMARK(BM_PersonWindow)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
