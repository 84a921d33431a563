// Long-term re-identification speed (issue 9, item 9; thesis Table 4.5): matching one test cloud
// against 50 body models (thesis 254 ms; goal >= 10x faster) and the whole per-frame pipeline
// (segmentation, transformation, filtering, matching; thesis about 2.8 fps, goal >= 10 fps) on one
// core. Baseline in the same process: PCL's IterativeClosestPoint with a kd-tree per model (the
// thesis's implementation, [13]) on the same voxel-gridded test clouds. Counters: ms per 50 matches,
// x_thesis = 254.34 ms / that, x_pcl = the PCL baseline's time / that, rank1 = share of the 50
// generated people whose own model scores best (true skeletons: an upper bound; the suites measure
// accuracy with tracker skeletons, docs/reid-longterm.md).
#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <functional>
#include <memory>
#include <random>
#include <vector>

#ifdef RGBDP_BENCH_PCL
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>
#endif

#include "longterm_fixture.h"

using namespace rgbd_people;
using namespace rgbd_people::reid;

namespace {

constexpr int kPeople = 50;
constexpr double kThesisMatchMs = 254.34;        // Table 4.5, ICP and fitness scores, 50 models
constexpr double kThesisFrameMs = 3.03 + 0.41 + 56.35 + 254.34;  // without the face detection

struct Person {
  sim::BodyShape shape;
  StandardPose pose;
  CloudModel model;
  Cloud test_points;        // camera frame, VGA
  Skeleton test_skeleton;   // with orientations
  Cloud test_standard;      // warped
};

struct World {
  std::vector<Person> people;
  std::vector<CloudModel> models;
};

const World& world() {
  static const World w = [] {
    World w;
    LongTermReidOptions o;
    std::mt19937 rng(11);
    for (int i = 0; i < kPeople; ++i) {
      Person p;
      p.shape = sim::BodyShape::sample(rng);
      const Skeleton rest = withLinkOrientations(
          test::renderBody(p.shape, test::placed(test::standardAngles(o), 2.6, 0.0, test::kPi), 1.0).skeleton, o);
      p.pose = StandardPose::fromSkeleton(rest, o);
      BodyModelBuilder builder(JointSet::Kinect20, o);
      for (int k = 0; k < 5; ++k) {
        const test::BodyView v =
            test::renderBody(p.shape, test::placed(test::bentAngles(0.9 * k), 2.4 + 0.1 * k, 0.1, test::kPi + 0.25 * (k - 2)), 1.0);
        const Skeleton s = withLinkOrientations(v.skeleton, o);
        std::vector<int> kept;
        const Cloud c = toStandardPose(v.points, segmentBody(v.points, s, o), s, p.pose, o, &kept);
        builder.add(c, kept);
      }
      p.model = CloudModel(builder.finish(), o.grid_cell_m);
      const test::BodyView t = test::renderBody(p.shape, test::placed(test::bentAngles(2.2), 2.8, -0.1, test::kPi + 0.4), 1.0);
      p.test_points = t.points;
      p.test_skeleton = withLinkOrientations(t.skeleton, o);
      p.test_standard = toStandardPose(t.points, segmentBody(t.points, p.test_skeleton, o), p.test_skeleton, p.pose, o);
      w.models.push_back(p.model);
      w.people.push_back(std::move(p));
    }
    return w;
  }();
  return w;
}

LongTermReidOptions variant(int v) {
  LongTermReidOptions o;
  switch (v) {
    case 1: o.icp_max_iterations = 5; break;
    case 2: o.test_voxel_m = 0.04; break;
    case 3: o.test_voxel_m = 0.04; o.icp_max_iterations = 5; break;
    case 4: o.icp_max_points = 100; o.icp_max_iterations = 5; break;
    case 5: break;  // refine the 10 best
    case 6: o.test_voxel_m = 0.04; o.icp_max_iterations = 5; break;  // + refine the 10 best
    default: break;
  }
  return o;
}
const char* variantName(int v) {
  static const char* names[] = {"defaults (3 cm voxel, <= 10 iterations, 200 ICP points)", "icp_max_iterations=5",
                                "test_voxel_m=0.04", "test_voxel_m=0.04 + icp_max_iterations=5",
                                "icp_max_points=100 + icp_max_iterations=5", "defaults, ICP for the 10 best (cascade)",
                                "test_voxel_m=0.04 + icp_max_iterations=5 + ICP for the 10 best"};
  return names[v];
}

std::size_t refineOf(int v) { return v >= 5 ? 10 : 0; }

// Share of the people whose own model scores best; `match` gives a test cloud's fitness per model.
double rank1(const std::function<std::vector<double>(const Cloud&)>& match) {
  const World& w = world();
  int right = 0;
  for (int i = 0; i < kPeople; ++i) right += argmin(match(w.people[std::size_t(i)].test_standard)) == i;
  return double(right) / kPeople;
}
double rank1(const LongTermReidOptions& o, std::size_t refine) {
  return rank1([&](const Cloud& c) { return matchAll(c, world().models, o, refine); });
}

// The counters of a benchmark that matches one test cloud against the 50 models per iteration.
void matchCounters(benchmark::State& state) {
  state.counters["ms_per_50"] = benchmark::Counter(double(state.iterations()) * 1e-3,
                                                   benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["x_thesis"] = benchmark::Counter(double(state.iterations()) * kThesisMatchMs * 1e-3,
                                                  benchmark::Counter::kIsRate);
}

#ifdef RGBDP_BENCH_PCL
using PclCloud = pcl::PointCloud<pcl::PointXYZ>;
PclCloud::Ptr toPcl(const Cloud& c) {
  PclCloud::Ptr p(new PclCloud);
  for (const auto& q : c) p->push_back(pcl::PointXYZ(q.x(), q.y(), q.z()));
  return p;
}
struct PclModel {
  PclCloud::Ptr cloud;
  pcl::KdTreeFLANN<pcl::PointXYZ>::Ptr tree;
  pcl::search::KdTree<pcl::PointXYZ>::Ptr search;
};
const std::vector<PclModel>& pclModels() {
  static const std::vector<PclModel> m = [] {
    std::vector<PclModel> out;
    for (const CloudModel& cm : world().models) {
      PclModel p;
      p.cloud = toPcl(cm.points());
      p.tree.reset(new pcl::KdTreeFLANN<pcl::PointXYZ>);
      p.tree->setInputCloud(p.cloud);
      p.search.reset(new pcl::search::KdTree<pcl::PointXYZ>);
      p.search->setInputCloud(p.cloud);
      out.push_back(p);
    }
    return out;
  }();
  return m;
}
// The thesis's matching with PCL: ICP of the voxel-gridded test cloud to each model (target trees
// built beforehand), then the mean distance to the nearest model point (eq. 4.7, bounded as ours).
std::vector<double> pclMatchAll(const Cloud& test, const LongTermReidOptions& o) {
  const PclCloud::Ptr src = toPcl(voxelGrid(test, o.test_voxel_m));
  std::vector<double> out;
  PclCloud aligned;
  std::vector<int> idx(1);
  std::vector<float> d2(1);
  for (const PclModel& m : pclModels()) {
    pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
    icp.setSearchMethodTarget(m.search, true);
    icp.setInputTarget(m.cloud);
    icp.setInputSource(src);
    icp.setMaximumIterations(o.icp_max_iterations);
    icp.setMaxCorrespondenceDistance(o.icp_max_correspondence_m);
    icp.setTransformationEpsilon(1e-8);
    icp.align(aligned);
    double sum = 0;
    for (const auto& p : aligned) {
      m.tree->nearestKSearch(p, 1, idx, d2);
      sum += std::min(std::sqrt(double(d2[0])), o.fitness_max_distance_m);
    }
    out.push_back(sum / double(aligned.size()));
  }
  return out;
}
double pclMs() {
  static const double ms = [] {
    const LongTermReidOptions o;
    // CPU time, as the benchmarks' own (a loaded machine inflates the wall clock).
    const std::clock_t t0 = std::clock();
    for (int i = 0; i < 5; ++i) benchmark::DoNotOptimize(pclMatchAll(world().people[std::size_t(i)].test_standard, o));
    return 1000.0 * double(std::clock() - t0) / CLOCKS_PER_SEC / 5;
  }();
  return ms;
}
#endif

void BM_MatchAgainst50Models(benchmark::State& state) {
  const int v = int(state.range(0));
  const LongTermReidOptions o = variant(v);
  const World& w = world();
  state.SetLabel(variantName(v));
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(matchAll(w.people[i % kPeople].test_standard, w.models, o, refineOf(v)));
    ++i;
  }
  matchCounters(state);
#ifdef RGBDP_BENCH_PCL
  state.counters["x_pcl"] = benchmark::Counter(double(state.iterations()) * pclMs() * 1e-3, benchmark::Counter::kIsRate);
#endif
  state.counters["rank1"] = rank1(o, refineOf(v));
}
BENCHMARK(BM_MatchAgainst50Models)->DenseRange(0, 6)->Unit(benchmark::kMillisecond);

#ifdef RGBDP_BENCH_PCL
void BM_PclIcpAgainst50Models(benchmark::State& state) {
  const LongTermReidOptions o;
  const World& w = world();
  pclModels();
  state.SetLabel("PCL IterativeClosestPoint + KdTreeFLANN, same options and clouds");
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(pclMatchAll(w.people[i++ % kPeople].test_standard, o));
  matchCounters(state);
  state.counters["rank1"] = rank1([&](const Cloud& c) { return pclMatchAll(c, o); });
}
BENCHMARK(BM_PclIcpAgainst50Models)->Unit(benchmark::kMillisecond);
#endif

// The per-frame pipeline of Table 4.5 without the face detection: link orientations, body
// segmentation, transformation to the standard pose, voxel grid (in matchAll) and 50 matches.
void BM_PerFramePipeline(benchmark::State& state) {
  const int v = int(state.range(0));
  const LongTermReidOptions o = variant(v);
  const World& w = world();
  state.SetLabel(variantName(v));
  std::size_t i = 0;
  for (auto _ : state) {
    const Person& p = w.people[i++ % kPeople];
    const Skeleton s = withLinkOrientations(p.test_skeleton, o);
    const std::vector<int> labels = segmentBody(p.test_points, s, o);
    const Cloud c = toStandardPose(p.test_points, labels, s, p.pose, o);
    benchmark::DoNotOptimize(matchAll(c, w.models, o, refineOf(v)));
  }
  state.counters["fps"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["x_thesis"] = benchmark::Counter(double(state.iterations()) * kThesisFrameMs * 1e-3,
                                                  benchmark::Counter::kIsRate);
  state.counters["test_points"] = double(w.people[0].test_points.size());
}
BENCHMARK(BM_PerFramePipeline)->Arg(0)->Arg(3)->Arg(5)->Arg(6)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
