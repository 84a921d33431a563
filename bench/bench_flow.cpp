// 3D motion flow + grid descriptor speed (issue 7, point 8): a person of about 1000 points at voxel
// 0.02 m (rendered by the synthetic world's Kinect model, the right arm moving; the full noisy VGA person
// has ~4000 voxels, the thesis's clusters ~1000), on one core. Target: >= 30 fps
// (<= 33 ms); thesis Table 5.1: 0.246 s per frame. Run: bench_flow --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <algorithm>

#include "rgbd_people/action/cloud.h"
#include "rgbd_people/action/flow_descriptor.h"
#include "rgbd_people/action/motion_flow.h"
#include "rgbd_people/sim/body.h"
#include "rgbd_people/sim/motion.h"
#include "rgbd_people/sim/render.h"
#include "rgbd_people/sim/sensor.h"

namespace {

using namespace rgbd_people;

constexpr double kThesisSeconds = 0.2458;  // Table 5.1, total per frame

// The person at `distance` in front of a VGA Kinect model (noisy depth), right arm flexed by `flex`.
action::ColoredCloud personAt(double flex, double stamp, double distance) {
  std::mt19937 rng(5);
  const sim::BodyShape shape = sim::BodyShape::standard(1.75);
  const sim::Clothing clothes = sim::Clothing::sample(rng);
  sim::JointAngles a;
  a.arm_right.flex = flex;
  sim::BodyPose pose = sim::poseFromAngles(a);
  pose.position = Eigen::Vector2d(distance, 0.0);
  pose.heading = 3.14159265358979;
  const auto prims = sim::bodyPrimitives(shape, clothes, pose, 1);
  SensorOptions so;
  so.seed = 3;
  sim::KinectSensor sensor(so);
  Pose T = Pose::Identity();
  T.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  T.translation() = Eigen::Vector3d(0, 0, 1.1);
  const sim::SimulatedFrame f = sensor.capture(sim::Scene(), prims, T, stamp);
  cv::Mat mask = f.person == 1;
  return action::voxelize(action::personCloud(f.frame, mask), 0.02);
}

void report(benchmark::State& state, std::size_t points) {
  state.counters["points"] = double(points);
  state.counters["fps"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["thesis_ratio"] =
      benchmark::Counter(double(state.iterations()) * kThesisSeconds, benchmark::Counter::kIsRate);  // speed-up
}

void BM_FlowAndSumflow(benchmark::State& state) {
  const double distance = double(state.range(0)) / 10.0;
  const action::ColoredCloud a = personAt(60, 0.0, distance), b = personAt(64, 1.0 / 30, distance);
  const ActionOptions o;
  for (auto _ : state) {
    const action::MotionFlow f = action::computeMotionFlow(a, b, o);
    const cv::Mat d =
        action::flowDescriptor(f, action::cloudCentroid(b), 1.75, action::FlowDescriptorKind::SumFlow, o);
    benchmark::DoNotOptimize(d.data);
  }
  report(state, b.size());
}
BENCHMARK(BM_FlowAndSumflow)->Arg(25)->Arg(30)->Unit(benchmark::kMillisecond);

// The same person thinned to about 1000 points (every k-th voxel), the thesis's cluster size.
action::ColoredCloud thin(const action::ColoredCloud& c, std::size_t want) {
  const std::size_t k = std::max<std::size_t>(1, c.size() / want);
  action::ColoredCloud out;
  out.stamp = c.stamp;
  for (std::size_t i = 0; i < c.size(); i += k) {
    out.xyz.push_back(c.xyz[i]);
    out.bgr.push_back(c.bgr[i]);
  }
  return out;
}
void BM_FlowAndSumflow1000(benchmark::State& state) {
  const action::ColoredCloud a = thin(personAt(60, 0.0, 2.5), 1000), b = thin(personAt(64, 1.0 / 30, 2.5), 1000);
  const ActionOptions o;
  for (auto _ : state) {
    const action::MotionFlow f = action::computeMotionFlow(a, b, o);
    const cv::Mat d =
        action::flowDescriptor(f, action::cloudCentroid(b), 1.75, action::FlowDescriptorKind::SumFlow, o);
    benchmark::DoNotOptimize(d.data);
  }
  report(state, b.size());
}
BENCHMARK(BM_FlowAndSumflow1000)->Unit(benchmark::kMillisecond);

void BM_FlowNoReciprocal(benchmark::State& state) {
  const action::ColoredCloud a = personAt(60, 0.0, 2.5), b = personAt(64, 1.0 / 30, 2.5);
  const ActionOptions o;
  for (auto _ : state) {
    const action::MotionFlow f = action::computeMotionFlow(a, b, o, action::FlowSteps{false, true, true});
    benchmark::DoNotOptimize(f.velocity.data());
  }
  report(state, b.size());
}
BENCHMARK(BM_FlowNoReciprocal)->Unit(benchmark::kMillisecond);

// Cloud extraction + voxel grid of one VGA frame (not in the thesis's table: it starts from a cluster).
void BM_PersonCloudVoxel(benchmark::State& state) {
  std::mt19937 rng(5);
  const sim::BodyShape shape = sim::BodyShape::standard(1.75);
  const sim::Clothing clothes = sim::Clothing::sample(rng);
  sim::BodyPose pose = sim::poseFromAngles(sim::JointAngles());
  pose.position = Eigen::Vector2d(2.5, 0.0);
  pose.heading = 3.14159265358979;
  sim::KinectSensor sensor{SensorOptions()};
  Pose T = Pose::Identity();
  T.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  T.translation() = Eigen::Vector3d(0, 0, 1.1);
  const sim::SimulatedFrame f = sensor.capture(sim::Scene(), sim::bodyPrimitives(shape, clothes, pose, 1), T, 0.0);
  cv::Mat mask = f.person == 1;
  std::size_t n = 0;
  for (auto _ : state) {
    const action::ColoredCloud c = action::voxelize(action::personCloud(f.frame, mask), 0.02);
    n = c.size();
    benchmark::DoNotOptimize(c.xyz.data());
  }
  state.counters["points"] = double(n);
}
BENCHMARK(BM_PersonCloudVoxel)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
