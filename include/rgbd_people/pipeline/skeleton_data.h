// Generated people for the skeletal tracker (issue 10): training crops and evaluation views from the
// synthetic world, with exact joints and body-part labels. docs/skeleton.md, "Data". What
// `rgbd-people skeleton train` trains the forest on and the skeleton suites score.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "rgbd_people/config/fwd.h"
#include "rgbd_people/core/frame.h"
#include "rgbd_people/core/skeleton.h"
#include "rgbd_people/pose/forest.h"

namespace rgbd_people::pose {

/// One person seen by the simulated Kinect in one frame.
struct SkeletonView {
  Frame frame;                 ///< noisy depth + colour + intrinsics (sensor model), stamp
  cv::Mat mask;                ///< CV_8UC1 0/255, depth size: the person's pixels with valid depth
  cv::Mat part;                ///< CV_8UC1 sim::BodyPart labels (true) of this person only (0 elsewhere)
  cv::Mat true_depth;          ///< CV_32FC1 exact depth before the sensor model (labels); may be empty
  Skeleton truth;              ///< true Kinect20 skeleton, camera optical frame
  /// The world's "skeletal-tracker-like" Kinect20 skeleton (sim::TrackerSkeletonSimulator, the
  /// reference of what the thesis's trackers delivered); nullopt when it reports none for the frame.
  std::optional<Skeleton> reference;
  double distance = 0;         ///< root joint depth, m
  double view_angle_deg = 0;   ///< 0 = faces the camera, 180 = shows its back
  bool occluded = false;       ///< an occluder covers part of the body
  int body_id = 0;             ///< which generated body (sequence key with `clip`)
  int clip = 0;                ///< views of one clip are consecutive frames of one person
  double height = 0;           ///< the person's stature, m
};

/// Evaluation suites: frontal (|view angle| < 45 deg), back (> 135), side (45-135), occluded (a box or
/// another person in front), far (3.5-5 m), all (a mix). Each is made of short clips (consecutive
/// frames of one person moving: walking, turning, standing, action clips) so that temporal smoothing
/// and the reference tracker's acquisition apply; body ids 1..people, clothes and poses from the seed.
std::vector<std::pair<std::string, std::string>> skeletonSuites();

struct SkeletonDataOptions {
  std::string suite = "all";   ///< a skeletonSuites() name, or "train" (random views, one frame per clip)
  std::uint64_t seed = 1;
  int clips = 0;               ///< 0 = the suite's default
  int frames_per_clip = 0;     ///< 0 = the suite's default (train: 1)
  int first_body_id = 1;       ///< train: SkeletonTrainOptions::first_body_id
  int jobs = 2;
  /// Sensor image scale used instead of config.sensor.resolution_scale (0.5 = QVGA, the forest's
  /// focal length); 0 = config.sensor.resolution_scale.
  double resolution_scale = 0.5;
  std::function<void(std::size_t, std::size_t)> progress;  ///< (done, total) clips; may throw to stop
  void validate() const;       ///< Throws Error("skeleton data", ...)
};

/// Generates the views (deterministic from options and config.sensor / config.sim_skeleton).
std::vector<SkeletonView> generateSkeletonViews(const SkeletonDataOptions& options, const Config& config);

/// Training set of the forest: `options.images` random views (suite "train", bodies from
/// first_body_id) turned into crops (pose::makePersonCrop with `config.skeleton`) and joint-region labels
/// (the Kinect20 joint of each pixel's body part nearest to its true point, docs/skeleton.md "Labels").
pose::TrainingSet generateTrainingSet(const SkeletonTrainOptions& options, const Config& config, std::uint64_t seed,
                                      const std::function<void(std::size_t, std::size_t)>& progress = {});
/// The joint-region label image (CV_8UC1, depth size; pose::kNoLabel off the person) of a view.
cv::Mat jointRegionLabels(const SkeletonView& view);

}  // namespace rgbd_people::pose
