// The skeletal tracker's evaluation on the synthetic world (issue 10; docs/skeleton.md, "Data"): the
// generated views (pipeline/skeleton_data.h) scored against their exact joints.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "rgbd_people/core/frame.h"
#include "rgbd_people/config/fwd.h"
#include "rgbd_people/core/skeleton.h"
#include "rgbd_people/pipeline/skeleton_data.h"
#include "rgbd_people/pose/forest.h"

namespace rgbd_people::suites {

using pose::generateSkeletonViews;
using pose::generateTrainingSet;
using pose::jointRegionLabels;
using pose::SkeletonDataOptions;
using pose::skeletonSuites;
using pose::SkeletonView;

/// Joint position errors against the truth (per Kinect20 joint and overall).
struct JointErrorStats {
  std::vector<double> mean_error_m;     ///< per joint, over the skeletons that have the joint finite
  std::vector<double> within_10cm;      ///< per joint, fraction in [0, 1]
  double mean_error = 0, within = 0;    ///< over all joints
  std::size_t skeletons = 0;            ///< skeletons scored
  std::size_t missing = 0;              ///< views without a skeleton (count as 0 within 10 cm)
  /// By the state the skeleton gave the joint (index = JointState: 0 NotTracked, 1 Inferred, 2 Tracked):
  /// joints scored and their mean error (NaN without any), m.
  std::array<std::size_t, 3> state_joints{};
  std::array<double, 3> state_mean_error_m{};
};

struct SkeletonEvalResult {
  std::string suite;
  std::uint64_t seed = 1;
  std::size_t views = 0;
  JointErrorStats estimated, reference;
  double ms_per_skeleton = 0;           ///< median, one thread
};

/// Runs the estimator (config.skeleton; model from config.skeleton.model or the shipped one) on a suite
/// and scores it and the reference tracker against the truth.
SkeletonEvalResult runSkeletonSuite(const SkeletonDataOptions& options, const Config& config,
                                    const std::function<void(const std::string&)>& log = {});

}  // namespace rgbd_people::suites
