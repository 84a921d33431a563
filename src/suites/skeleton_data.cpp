// The skeletal tracker's evaluation on the generated views (issue 10; docs/skeleton.md, "Data").
#include "rgbd_people/config/config.h"
#include "rgbd_people/suites/skeleton_data.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

#include "rgbd_people/core/error.h"
#include "rgbd_people/core/statistics.h"
#include "rgbd_people/pose/skeleton_estimator.h"

namespace rgbd_people::suites {

namespace {
using Eigen::Vector3d;
using KJ = KinectJoint;
}  // namespace

// ---- evaluation -----------------------------------------------------------------------------------

namespace {

struct StatsAccumulator {
  std::array<double, 20> sum{}, within{};
  std::array<std::size_t, 20> count{};
  std::array<double, 3> state_sum{};
  std::array<std::size_t, 3> state_count{};
  std::size_t skeletons = 0, missing = 0;

  void add(const std::optional<Skeleton>& s, const Skeleton& truth) {
    if (!s) {
      ++missing;
      return;
    }
    ++skeletons;
    const Skeleton k = s->jointSet() == JointSet::Kinect20 ? *s : s->toJointSet(JointSet::Kinect20);
    for (std::size_t j = 0; j < 20; ++j) {
      const Vector3d& p = k[j].position;
      if (!p.allFinite()) continue;
      const double e = (p - truth[j].position).norm();
      sum[j] += e;
      ++count[j];
      if (e < 0.10) within[j] += 1.0;
      const auto st = static_cast<std::size_t>(k[j].state);
      if (st < 3) {
        state_sum[st] += e;
        ++state_count[st];
      }
    }
  }
  JointErrorStats stats() const {
    JointErrorStats out;
    out.skeletons = skeletons;
    out.missing = missing;
    out.mean_error_m.assign(20, 0.0);
    out.within_10cm.assign(20, 0.0);
    const double views = double(skeletons + missing);
    double all_sum = 0, all_within = 0;
    std::size_t all_count = 0;
    for (std::size_t j = 0; j < 20; ++j) {
      out.mean_error_m[j] = count[j] ? sum[j] / double(count[j]) : std::nan("");
      out.within_10cm[j] = views > 0 ? within[j] / views : 0.0;
      all_sum += sum[j];
      all_count += count[j];
      all_within += within[j];
    }
    out.mean_error = all_count ? all_sum / double(all_count) : std::nan("");
    out.within = views > 0 ? all_within / (20.0 * views) : 0.0;
    for (std::size_t st = 0; st < 3; ++st) {
      out.state_joints[st] = state_count[st];
      out.state_mean_error_m[st] = state_count[st] ? state_sum[st] / double(state_count[st]) : std::nan("");
    }
    return out;
  }
};

}  // namespace

SkeletonEvalResult runSkeletonSuite(const SkeletonDataOptions& options, const Config& config,
                                    const std::function<void(const std::string&)>& log) {
  options.validate();
  if (options.suite == "train") {
    std::string list;
    for (const auto& [name, description] : skeletonSuites()) list += (list.empty() ? "" : ", ") + name;
    throw Error("skeleton data", "suite 'train' is not an evaluation suite (suites: " + list + ")");
  }
  config.skeleton.validate();
  pose::SkeletonEstimator estimator(config.skeleton);  // loads the model before the views are made
  const auto t_start = std::chrono::steady_clock::now();
  const std::vector<SkeletonView> views = generateSkeletonViews(options, config);
  const double gen_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  if (log) log("generated " + std::to_string(views.size()) + " views of suite " + options.suite + " in " + std::to_string(gen_s) + " s");

  StatsAccumulator est, ref;
  std::vector<double> ms;
  int current_clip = -1;
  const SkeletonView* previous = nullptr;
  for (const SkeletonView& v : views) {
    if (v.clip != current_clip) {
      if (current_clip >= 0) estimator.forget(current_clip);
      current_clip = v.clip;
      previous = nullptr;
    }
    // The tracker's velocity stands in as the root's true velocity between consecutive frames.
    std::optional<Vector3d> velocity;
    if (previous && v.frame.stamp > previous->frame.stamp)
      velocity = (v.truth[KJ::HipCenter].position - previous->truth[KJ::HipCenter].position) /
                 (v.frame.stamp - previous->frame.stamp);
    const auto t0 = std::chrono::steady_clock::now();
    const std::optional<Skeleton> s = estimator.estimate(v.frame, v.mask, v.clip, velocity, v.height);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    est.add(s, v.truth);
    ref.add(v.reference, v.truth);
    previous = &v;
  }
  SkeletonEvalResult r;
  r.suite = options.suite;
  r.seed = options.seed;
  r.views = views.size();
  r.estimated = est.stats();
  r.reference = ref.stats();
  r.ms_per_skeleton = median(ms);
  return r;
}

}  // namespace rgbd_people::suites
