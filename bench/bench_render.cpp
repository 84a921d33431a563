// Renderer and sensor speed: 640x480, five 16-capsule mannequins in the furnished "lab" room.
// Target (issue 3): one frame in at most 20 ms on one core. Run: bench_render --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include "rgbd_people/sim/body.h"
#include "rgbd_people/sim/motion.h"
#include "rgbd_people/sim/render.h"
#include "rgbd_people/sim/scene.h"
#include "rgbd_people/sim/sensor.h"
#include "rgbd_people/sim/world.h"

namespace {

using namespace rgbd_people;
using namespace rgbd_people::sim;

std::vector<Primitive> fivePeople() {
  std::vector<Primitive> all;
  const double at[5][3] = {{2.2, 0.4, 3.0}, {3.0, -0.6, 2.5}, {3.8, 1.0, 3.3}, {4.5, -0.2, 0.5}, {5.2, 0.9, 1.2}};
  for (int i = 0; i < 5; ++i) {
    const auto p = mannequin(i + 1, at[i][0], at[i][1], at[i][2], 1.6 + 0.08 * i);
    all.insert(all.end(), p.begin(), p.end());
  }
  return all;
}

void BM_RenderVgaFivePeopleLab(benchmark::State& state) {
  const Scene lab = scene("lab");
  const auto people = fivePeople();
  const Intrinsics K = Intrinsics::kinectV1().scaled(state.range(0) / 640.0);
  const Pose T = cameraPoseOnRobot(planarPose(0, 0, 0), SensorOptions());
  RenderOutput out;
  for (auto _ : state) {
    render(lab, people, K, T, out);
    benchmark::DoNotOptimize(out.depth.data);
  }
  state.counters["primitives"] = double(lab.objects.size() + people.size());
}
BENCHMARK(BM_RenderVgaFivePeopleLab)->Arg(640)->Arg(160)->Unit(benchmark::kMillisecond);

void BM_CaptureVgaFivePeopleLab(benchmark::State& state) {
  const Scene lab = scene("lab");
  const auto people = fivePeople();
  SensorOptions o;
  o.resolution_scale = state.range(0) / 640.0;
  KinectSensor sensor(o);
  const Pose T = cameraPoseOnRobot(planarPose(0, 0, 0), o);
  double t = 0;
  for (auto _ : state) {
    SimulatedFrame f = sensor.capture(lab, people, T, t);
    t += 1.0 / 30;
    benchmark::DoNotOptimize(f.frame.depth.data);
  }
}
BENCHMARK(BM_CaptureVgaFivePeopleLab)->Arg(640)->Arg(160)->Unit(benchmark::kMillisecond);

/// A whole world frame: five articulated people (19 primitives each) animated by their scripts, the
/// moving robot, render, sensor model, odometry and the ground truth of every person. The frames are
/// taken while all five people of the KTP group situation stand in view.
void BM_WorldFrameKtpGroup(benchmark::State& state) {
  sim::WorldOptions config;
  config.sensor.resolution_scale = state.range(0) / 640.0;
  World world(builtinScenario("ktp-group-translation", 1), config, 1);
  sim::WorldFrame f;
  // Skip to the gathering (frame 200 of the situation): every person visible.
  while (world.nextIndex() < 200) world.next(f);
  std::size_t people = 0, frames = 0;
  for (auto _ : state) {
    if (!world.next(f)) {
      world.rewind();
      while (world.nextIndex() < 200) world.next(f);
      world.next(f);
    }
    people += f.truth.persons.size();
    ++frames;
    benchmark::DoNotOptimize(f.sensor.frame.depth.data);
  }
  state.counters["people_in_truth"] = frames ? double(people) / double(frames) : 0.0;
}
BENCHMARK(BM_WorldFrameKtpGroup)->Arg(640)->Arg(160)->Unit(benchmark::kMillisecond)->Iterations(150);

/// One body's gait pose and primitives (the world builds five per frame; budget: well under a
/// millisecond for five, issue 3). Formerly timed inside tests/sim/body_test.cpp.
void BM_GaitPoseAndBodyPrimitives(benchmark::State& state) {
  const BodyShape s = BodyShape::standard();
  const Clothing c;
  const Gait g = Gait::forSpeed(s, 1.3);
  std::vector<Primitive> out;
  out.reserve(kBodyPrimitiveCount);
  int i = 0;
  for (auto _ : state) {
    out.clear();
    appendBodyPrimitives(s, c, locomotionPose(s, g, 0.01 * i++), 1, out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_GaitPoseAndBodyPrimitives)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
