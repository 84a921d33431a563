// The skeleton "as a depth-based skeletal tracker would report it" (issue 3, point 5): a model of the
// Kinect SDK v1 (Kinect20) and NiTE 1.5 (Nite15) trackers of thesis Appendix A, applied to the true
// skeleton of a synthetic person (docs/simulator-skeleton.md).
#pragma once

#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "rgbd_people/core/frame.h"
#include "rgbd_people/core/intrinsics.h"
#include "rgbd_people/sim/options.h"
#include "rgbd_people/core/skeleton.h"

namespace rgbd_people::sim {

/// SimSkeletonOptions lives in sim/options.h (section `sim_skeleton` of the parameter table).
using rgbd_people::SimSkeletonOptions;

/// Per-joint visibility of a true skeleton (camera optical frame) in a true render.
struct JointVisibility {
  bool in_view = false;
  bool occluded = false;
  bool visible() const { return in_view && !occluded; }
};

/// in_view: the joint projects inside the image and lies in front of the camera; occluded: the true depth at its
/// pixel (small neighbourhood, person mask) shows something else well in front of the joint's body surface (another
/// person or object), not the person itself.
///
/// Precisely: in the (2 r + 1)^2 neighbourhood of the joint's rounded pixel (r = visibility_radius_px, clipped
/// to the image), `own` counts pixels of `person_id` and `occluding` counts pixels of anything else whose depth
/// is finite and nearer than the joint's depth minus occlusion_margin; the joint is occluded when
/// occluding > own. Out-of-view joints are never flagged occluded.
/// Throws Error("sim::jointVisibility", ...) for images of the wrong type or size, invalid intrinsics, a
/// person_id outside [1, 65535] or a non-finite joint.
std::vector<JointVisibility> jointVisibility(const Skeleton& true_camera, const Intrinsics& intrinsics,
                                             const cv::Mat& true_depth /*CV_32F, NaN none*/,
                                             const cv::Mat& person_mask /*CV_16U ids*/, int person_id);
/// The same with the neighbourhood and margin of `options`.
std::vector<JointVisibility> jointVisibility(const Skeleton& true_camera, const Intrinsics& intrinsics,
                                             const cv::Mat& true_depth, const cv::Mat& person_mask, int person_id,
                                             const SimSkeletonOptions& options);

/// A skeleton moved into another frame: positions p' = T p, orientations R' = T.linear() R; frame_id set to
/// `frame_id`. For the true skeleton in the camera: toFrame(world_skeleton, T_world_camera.inverse(), "camera_optical").
Skeleton toFrame(const Skeleton& skeleton, const Pose& T_target_source, const std::string& frame_id);

/// True when the person of a (true) skeleton shows the camera (at the origin of the skeleton's frame) his
/// back: the angle between the torso's front (left-right axis of shoulders + hips crossed with the hip-to-neck
/// axis) and the direction from the root joint to the camera exceeds `angle_deg`.
bool facingAway(const Skeleton& true_camera, double angle_deg = 90.0);

/// The left-right flip of a tracker that assumes the person faces it: every left joint takes its right
/// counterpart's position and orientation and vice versa, and every link frame is turned by 180 degrees about
/// its own bone axis (y), so that its "front" (z) points the other way. States are swapped with the joints.
Skeleton flipLeftRight(const Skeleton& skeleton);

/// One simulated skeletal tracker for one person: stateful (temporally correlated noise, acquisition delay, loss),
/// deterministic from the seed.
class TrackerSkeletonSimulator {
 public:
  /// Throws Error("sim_skeleton", ...) for invalid options.
  TrackerSkeletonSimulator(const SimSkeletonOptions& options, std::uint64_t seed);

  /// true_camera: the true skeleton in the camera optical frame (all joints Tracked, with link orientations,
  /// set Kinect20 or Nite15); visibility from jointVisibility; visible_fraction of the body's pixels.
  /// Returns the skeleton the tracker would report (same joint set, same person_id/stamp/frame_id) or nullopt
  /// when the tracker has no skeleton for this person in this frame.
  /// Throws Error("sim::TrackerSkeletonSimulator", ...) for a visibility list of the wrong size, a non-finite
  /// joint, stamp or fraction, a fraction outside [0, 1], a stamp earlier than the previous call's or a joint
  /// set other than the one of the previous calls (reset() first).
  std::optional<Skeleton> observe(const Skeleton& true_camera, const std::vector<JointVisibility>& visibility,
                                  double visible_fraction, double stamp);

  /// Forgets the person: the next observe() starts a new acquisition with fresh noise (the random
  /// generator continues, so a reset tracker is not a copy of a new one).
  void reset();

  const SimSkeletonOptions& options() const { return options_; }
  /// Per-axis position error std (m) of a Tracked, non-extremity joint at root depth `distance`.
  double positionNoiseStd(double distance) const;
  /// True while the tracker holds a skeleton of the person (after the acquisition delay).
  bool tracking() const { return tracking_; }

 private:
  struct JointNoise {
    Eigen::Vector3d position{0, 0, 0};     ///< unit-variance AR(1) state
    Eigen::Vector3d orientation{0, 0, 0};  ///< unit-variance AR(1) state
    Eigen::Vector3d bias{0, 0, 0};         ///< unit-variance bias of this acquisition (root frame)
  };

  double distanceScale(double distance) const;
  void advanceNoise(std::size_t joints, double stamp);
  void lose();

  SimSkeletonOptions options_;
  std::mt19937_64 rng_;
  std::mt19937_64 bias_rng_;  ///< the bias's own generator (options().bias_noise > 0 only)
  std::vector<JointNoise> noise_;
  std::optional<double> last_stamp_;   ///< stamp of the previous observe() (monotonic check)
  std::optional<double> noise_stamp_;  ///< stamp of the last noise update (empty: fresh noise next)
  std::optional<JointSet> set_;
  int eligible_streak_ = 0;
  bool tracking_ = false;
};

}  // namespace rgbd_people::sim
