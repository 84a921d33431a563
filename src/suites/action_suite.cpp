// The synthetic IAS-Lab-Action-like suite (thesis 5.5; docs/actions.md, "Synthetic suite"): each clip
// is its own small world with one actor facing a still camera ~3 m away, standing, performing the
// action, standing; the flow descriptors are computed as the frames are made.
#include "rgbd_people/config/config.h"
#include "rgbd_people/suites/action_suite.h"

#include <opencv2/core.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <random>

#include "rgbd_people/action/cloud.h"
#include "rgbd_people/action/flow_methods.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/pose/forest.h"
#include "rgbd_people/pose/skeleton_estimator.h"
#include "rgbd_people/sim/motion.h"
#include "rgbd_people/sim/scenario.h"
#include "rgbd_people/sim/world.h"
#include "rgbd_people/core/parallel.h"
#include "rgbd_people/core/statistics.h"

namespace rgbd_people::suites {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kLeadIn = 0.5;  // s standing before the action (the skeletal tracker acquires)

void need(bool ok, const std::string& problem) {
  if (!ok) throw Error("action suite", problem);
}

struct Job {
  int action = 0, actor = 0, repetition = 0;
};

sim::Scenario clipScenario(const Job& job, std::uint64_t seed) {
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + std::uint64_t(job.actor) * 1000003ull +
                      std::uint64_t(job.action) * 7919ull + std::uint64_t(job.repetition) * 104729ull + 5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto U = [&](double a, double b) { return a + (b - a) * u(rng); };
  sim::Scenario s;
  s.name = "action-suite-" + sim::actionNames()[std::size_t(job.action)] + "-" + std::to_string(job.actor) + "-" +
           std::to_string(job.repetition);
  s.room = "lab";
  s.skeleton = JointSet::Kinect20;
  s.robot.start = Eigen::Vector2d(0.0, 0.0);
  sim::PersonScript p;
  // The id changes with the clip (the action's per-performance variation and the tracker noise are
  // drawn from it); `body` keeps the actor's body and clothes.
  p.id = 1 + job.actor * 1000 + job.action * 10 + job.repetition;
  p.body = std::uint64_t(job.actor + 1);
  p.start = Eigen::Vector2d(U(2.9, 3.2), U(-0.25, 0.25));
  p.start_heading = kPi + U(-0.2, 0.2);
  sim::ScriptStep stand;
  stand.kind = sim::ScriptStep::Kind::Stand;
  stand.duration = kLeadIn;
  sim::ScriptStep act;
  act.kind = sim::ScriptStep::Kind::Action;
  act.action = sim::actionNames()[std::size_t(job.action)];
  p.steps = {stand, act};
  s.people.push_back(p);
  s.duration = kLeadIn + 15.0;  // generous: rendering stops after the action's last frame
  s.validate();
  return s;
}

// `forest`: run the project's skeletal tracker on every frame (ActionSuiteOptions::estimated_skeletons).
ActionClipData renderClip(const Job& job, std::uint64_t seed, const Config& base, double scale, int flow_frames,
                          const pose::BodyPartForest* forest) {
  Config config = base;
  config.sensor.resolution_scale = scale;
  const sim::Scenario sc = clipScenario(job, seed);
  const int id = sc.people.front().id;
  sim::World world(sc, config, seed);
  std::int64_t start = -1, end = -1;
  for (const ActionTruth& a : world.actions())
    if (a.person == id) start = a.start, end = a.end;
  need(start >= 1 && end > start, sc.name + ": the action has no frames");
  // The frames with a flow (and their predecessors, the flow's sources).
  std::vector<char> wanted(std::size_t(end + 1), 0);
  const std::int64_t span = end - start + 1;
  if (flow_frames <= 0 || flow_frames >= span) {
    for (std::int64_t k = start; k <= end; ++k) wanted[std::size_t(k)] = 1;
  } else {
    for (int j = 0; j < flow_frames; ++j)
      wanted[std::size_t(start + std::llround(double(j) * double(span - 1) / double(flow_frames - 1)))] = 1;
  }

  ActionClipData clip;
  clip.action = job.action;
  clip.actor = job.actor;
  clip.repetition = job.repetition;
  clip.name = sim::actionNames()[std::size_t(job.action)] + "/actor" + std::to_string(job.actor) + "/rep" +
              std::to_string(job.repetition);
  const ActionOptions& ao = config.action;
  std::vector<cv::Mat> sum_rows, raw_rows, mean_rows;
  sim::WorldFrame wf;
  action::ColoredCloud previous;
  bool have_previous = false;
  cv::Mat mask;
  std::optional<pose::SkeletonEstimator> estimator;
  if (forest) estimator.emplace(config.skeleton, *forest);
  std::optional<Skeleton> estimate;
  while (world.next(wf)) {
    const std::int64_t k = wf.sensor.frame.index;
    if (k > end) break;
    const bool is_flow = k >= start && wanted[std::size_t(k)];
    const bool is_source = k >= start - 1 && k + 1 <= end && wanted[std::size_t(k + 1)];
    if (!estimator && !is_flow && !is_source) continue;
    cv::compare(wf.sensor.person, cv::Scalar(id), mask, cv::CMP_EQ);
    if (estimator) {  // every frame, as a live tracker would see them
      const PersonTruth* t = nullptr;
      for (const PersonTruth& p : wf.truth.persons)
        if (p.id == id) t = &p;
      estimate = estimator->estimate(wf.sensor.frame, mask, id, std::nullopt,
                                     t ? std::optional<double>(t->height) : std::nullopt);
      if (!is_flow && !is_source) continue;
    }
    const auto t0 = std::chrono::steady_clock::now();
    action::ColoredCloud cloud = action::voxelize(action::personCloud(wf.sensor.frame, mask), ao.voxel_size);
    if (!is_flow) {  // only the source of the next frame's flow
      previous = std::move(cloud);
      have_previous = true;
      continue;
    }
    need(have_previous, clip.name + ": no source cloud");
    const PersonTruth* truth = nullptr;
    for (const PersonTruth& p : wf.truth.persons)
      if (p.id == id) truth = &p;
    const double height = truth ? truth->height : world.people().front().shape.height;
    const action::FlowRows rows = action::flowRows(previous, cloud, height, ao);
    sum_rows.push_back(rows.sumflow);
    raw_rows.push_back(rows.sumflow_raw);
    mean_rows.push_back(rows.meanflow);
    const auto t1 = std::chrono::steady_clock::now();
    clip.flow_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    clip.stamps.push_back(wf.sensor.frame.stamp);
    clip.heights.push_back(height);
    clip.points.push_back(int(cloud.size()));
    if (estimator) clip.estimated_skeletons.push_back(estimate);
    if (truth) {
      clip.skeletons.push_back(truth->tracker_skeleton);
      clip.true_skeletons.push_back(truth->skeleton ? *truth->skeleton : Skeleton(JointSet::Kinect20));
    } else {
      clip.skeletons.emplace_back(std::nullopt);
      clip.true_skeletons.emplace_back(JointSet::Kinect20);
    }
    previous = std::move(cloud);
  }
  need(!sum_rows.empty(), clip.name + ": no frame rendered");
  cv::vconcat(sum_rows, clip.sumflow);
  cv::vconcat(raw_rows, clip.sumflow_raw);
  cv::vconcat(mean_rows, clip.meanflow);
  return clip;
}

}  // namespace

void ActionSuiteOptions::validate() const {
  need(suite == "ias-like", "unknown suite '" + suite + "' (suites: ias-like)");
  need(actors >= 0 && actors <= 100, "actors must lie in [0, 100] (0 = the suite's)");
  need(repetitions >= 0 && repetitions <= 100, "repetitions must lie in [0, 100] (0 = the suite's)");
  need(actions >= 0 && actions <= int(sim::actionNames().size()), "actions must lie in [0, 15] (0 = all)");
  need(jobs >= 1 && jobs <= 64, "jobs must lie in [1, 64]");
  need(flow_frames == 0 || (flow_frames >= 2 && flow_frames <= 10000), "flow_frames must be 0 (all) or in [2, 10000]");
  need(std::isfinite(resolution_scale) && resolution_scale >= 0.1 && resolution_scale <= 1.0,
       "resolution_scale must lie in [0.1, 1]");
}

std::vector<std::pair<std::string, std::string>> actionSuites() {
  return {{"ias-like",
           "IAS-Lab Action-like: 15 actions x 12 actors x 3 repetitions, one actor ~3 m in front of a still "
           "Kinect (QVGA), facing it; Kinect 20-joint tracker-like skeletons"}};
}

const std::vector<std::string>& flowSuiteMethods() { return action::flowMethods(); }

std::vector<ActionClipData> generateActionClips(const ActionSuiteOptions& options, const Config& config) {
  options.validate();
  config.action.validate();
  const int actors = options.actors > 0 ? options.actors : 12;
  const int reps = options.repetitions > 0 ? options.repetitions : 3;
  const int actions = options.actions > 0 ? options.actions : int(sim::actionNames().size());
  std::vector<Job> jobs;
  for (int a = 0; a < actions; ++a)
    for (int p = 0; p < actors; ++p)
      for (int r = 0; r < reps; ++r) jobs.push_back({a, p, r});
  if (options.log)
    options.log("action suite " + options.suite + ": " + std::to_string(actions) + " actions x " +
                std::to_string(actors) + " actors x " + std::to_string(reps) + " repetitions, " +
                std::to_string(options.jobs) + " jobs");
  std::optional<pose::BodyPartForest> forest;  // loaded once, shared by the jobs (read-only)
  if (options.estimated_skeletons) {
    config.skeleton.validate();
    forest = pose::BodyPartForest::load(config.skeleton.model.empty() ? pose::defaultModelPath() : config.skeleton.model);
  }
  std::vector<ActionClipData> out(jobs.size());
  std::mutex m;
  std::size_t done = 0;
  parallelFor(jobs.size(), options.jobs, [&](std::size_t i) {
    out[i] = renderClip(jobs[i], options.seed, config, options.resolution_scale, options.flow_frames,
                        forest ? &*forest : nullptr);
    std::lock_guard<std::mutex> lock(m);
    ++done;
    if (options.progress) options.progress(done, jobs.size());
    if (options.log && (done % 45 == 0 || done == jobs.size()))
      options.log("action suite: " + std::to_string(done) + "/" + std::to_string(jobs.size()) + " clips");
  });
  return out;
}

std::vector<action::ClipFeatures> flowClipFeatures(const std::vector<ActionClipData>& clips, const std::string& method) {
  need(action::isFlowMethod(method), "unknown flow method '" + method + "' (methods: sumflow, sumflow-raw, meanflow)");
  std::vector<action::ClipFeatures> out;
  out.reserve(clips.size());
  for (const ActionClipData& c : clips) {
    action::ClipFeatures f;
    f.frames = method == "sumflow" ? c.sumflow : method == "sumflow-raw" ? c.sumflow_raw : c.meanflow;
    f.stamps = c.stamps;
    f.label = c.action;
    f.subject = c.actor;
    f.sequence = c.repetition;
    f.name = c.name;
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace rgbd_people::suites
