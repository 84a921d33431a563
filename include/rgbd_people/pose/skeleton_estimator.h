// The project's own skeletal tracker (issue 10, docs/skeleton.md): person depth -> body-part forest ->
// joint proposals -> skeleton assembly with bone-length constraints -> temporal smoothing -> front/back
// stage. Replaces the Kinect SDK / NiTE trackers of thesis Appendix A.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "rgbd_people/core/detection.h"
#include "rgbd_people/core/frame.h"
#include "rgbd_people/core/ground_plane.h"
#include "rgbd_people/pose/options.h"
#include "rgbd_people/core/skeleton.h"
#include "rgbd_people/pose/forest.h"
#include "rgbd_people/pose/joint_proposals.h"
#include "rgbd_people/pose/person_crop.h"

namespace rgbd_people::pose {

/// What happened inside one estimate (for drawing, tests and the evaluation).
struct EstimateDebug {
  PersonCrop crop;
  PixelProbabilities probabilities;
  std::vector<std::vector<JointProposal>> proposals;
  bool flipped = false;        ///< the front/back stage swapped left and right
  double classify_ms = 0, proposals_ms = 0, assembly_ms = 0;
};

class SkeletonEstimator {
 public:
  /// Loads options.model (or the shipped model when empty). Throws Error for invalid options or an
  /// unreadable model.
  explicit SkeletonEstimator(const SkeletonOptions& options = {});
  /// With a forest already in memory (tests, training evaluation).
  SkeletonEstimator(const SkeletonOptions& options, BodyPartForest forest);
  ~SkeletonEstimator();
  SkeletonEstimator(SkeletonEstimator&&) noexcept;
  SkeletonEstimator& operator=(SkeletonEstimator&&) noexcept;

  /// One person in one frame: `mask` (CV_8UC1, depth-image size, non-zero = person) selects the
  /// person's pixels of frame.depth. `person_id` keys the temporal state (smoothing, bone lengths,
  /// facing); -1 = no state (every call independent). `velocity_camera`: the person's velocity in the
  /// camera frame when known (the tracker's), a front/back cue. `height`: the person's height when
  /// known (detection), the prior of the bone lengths.
  /// Returns a Kinect20 skeleton in the camera optical frame (frame_id = frame.frame_id, stamp =
  /// frame.stamp, person_id) with per-joint states and link orientations (bodySkeleton's convention:
  /// y along the bone, z to the person's front), or nullopt when the person has too few pixels.
  /// Nite15: Skeleton::toJointSet. Throws Error(frame.source, ...) for a mask of the wrong size/type.
  std::optional<Skeleton> estimate(const Frame& frame, const cv::Mat& mask, int person_id = -1,
                                   const std::optional<Eigen::Vector3d>& velocity_camera = std::nullopt,
                                   std::optional<double> height = std::nullopt, EstimateDebug* debug = nullptr);

  /// The same stages after classification, from given probabilities (oracle tests: one-hot true labels).
  std::optional<Skeleton> fromProbabilities(const PixelProbabilities& probs, const PersonCrop& crop, const Frame& frame,
                                            int person_id = -1,
                                            const std::optional<Eigen::Vector3d>& velocity_camera = std::nullopt,
                                            std::optional<double> height = std::nullopt,
                                            EstimateDebug* debug = nullptr);

  /// Drops the temporal state of one person / of everybody.
  void forget(int person_id);
  void reset();

  const SkeletonOptions& options() const;
  const BodyPartForest& forest() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Link orientations of a Kinect20 skeleton from its joint positions, in bodySkeleton's convention
/// (y along the bone parent -> joint, z towards the person's front; HipCenter: pelvis frame with y up,
/// z forward). The front comes from the shoulders and hips (left-to-right axis crossed with up).
void setLinkOrientations(Skeleton& skeleton);

/// Left/right mirror of a skeleton (a person seen from the other side): each left joint takes its right
/// counterpart's position and state, link orientations recomputed.
Skeleton mirrorLeftRight(const Skeleton& skeleton);

/// The skeletons of one frame's detections without tracking (what `skeleton draw` and the ROS
/// detector node give): each detection's person mask (personMask with `options`) and the estimator's
/// skeleton with person id -1 (no temporal state: no ids before tracking) and the detection's height;
/// nullopt where the estimator gives none. `ms`, when given, receives the time per detection (mask +
/// estimate). Throws as personMask and estimate do.
std::vector<std::optional<Skeleton>> detectionSkeletons(const Frame& frame, const std::vector<Detection>& detections,
                                                        const GroundPlane& ground, SkeletonEstimator& estimator,
                                                        const SkeletonOptions& options,
                                                        std::vector<double>* ms = nullptr);

}  // namespace rgbd_people::pose
