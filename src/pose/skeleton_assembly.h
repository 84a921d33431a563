// Private stages of the skeleton estimator (src/pose/skeleton_estimator.cpp): assembly of joint
// proposals into a Kinect20 skeleton with bone-length checks, per-joint Kalman smoothing and the
// front/back (facing) stage. Declared here so that tests can drive each stage alone.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include <Eigen/Core>


#include "rgbd_people/core/skeleton.h"
#include "rgbd_people/pose/joint_proposals.h"
#include "rgbd_people/pose/person_crop.h"

namespace rgbd_people::pose::detail {

constexpr int kJoints = 20;  // Kinect20
using JointArray = std::array<double, kJoints>;

/// Expected length of the bone that ends at each Kinect20 joint (0 for HipCenter, the root) for a
/// person of stature `height`, from the standard body's ratios (sim::BodyShape::standard, male).
JointArray standardBoneLengths(double height);

/// Bone direction (parent -> joint) of each joint in the rest pose, in the body's axes (x forward,
/// y left, z up); HipCenter: up.
Eigen::Vector3d restDirection(int joint);

/// What the assembly knows besides the proposals.
struct AssemblyInput {
  JointArray expected{};            ///< bone lengths (index = child joint), m
  double tolerance = 0.3;           ///< largest relative deviation of an accepted bone
  double tracked_min_weight = 0.1;  ///< Tracked: mode weight >= this x the median chosen weight
  const Skeleton* previous = nullptr;  ///< the person's previous output (bone directions), may be null
  Eigen::Vector3d fallback_root{0, 0, 0};  ///< root when no torso joint has a proposal
  /// Side-agnostic proposals: the person's left axis (unit, camera frame). Each left/right pair's
  /// proposals are then one merged list (given for both joints of the pair); the shoulders and hips
  /// take their sides from their offsets along this axis, every further pair the assignment of its
  /// modes to the two sides that fits the bones to the two parents best.
  std::optional<Eigen::Vector3d> left_axis;
};

struct AssemblyResult {
  Skeleton skeleton{JointSet::Kinect20};
  std::array<bool, kJoints> from_mode{};  ///< joint placed on one of its own proposals
  std::array<double, kJoints> weight{};   ///< weight of the chosen proposal (0 when filled)
};

/// Per joint in kinematic order: the strongest proposal whose bone to the parent is within tolerance
/// of the expected length (a filled parent only bounds the distance to the nearest placed ancestor);
/// otherwise the joint is filled from its parent along the previous frame's bone direction, or the
/// rest direction in the body axes estimated from the torso proposals (Inferred; NotTracked when the
/// joint had no proposal and there is no previous frame). Orientations are not set.
AssemblyResult assembleSkeleton(const std::vector<std::vector<JointProposal>>& proposals, const AssemblyInput& in);

/// Heading evidence of one frame from the forest's left/right probabilities: for 16 candidate left
/// axes l (perpendicular to `up`), E(l) = sum over pixels of (sum of left-class minus right-class
/// probabilities) x tanh(((point - centroid) . l) / scale) x z^2, normalized by the sum of |left minus
/// right| x z^2; returns sum of E(l) l / 8 (a vector along the best left axis, length the confidence,
/// at most 1). Zero without pixels.
Eigen::Vector3d headingEvidence(const PixelProbabilities& probs, const PersonCrop& crop, const Eigen::Vector3d& up,
                                double scale);

/// Torso left-to-right... precisely: the person's left axis (left minus right shoulders plus hips)
/// and up axis (ShoulderCenter - HipCenter) of a Kinect20 skeleton; false when degenerate.
bool torsoAxes(const Skeleton& s, Eigen::Vector3d& left, Eigen::Vector3d& up);

/// Constant-velocity Kalman filter of one joint (three independent axes sharing one covariance).
struct JointFilter {
  bool initialised = false;
  Eigen::Vector3d p{0, 0, 0}, v{0, 0, 0};
  double P00 = 0, P01 = 0, P11 = 0;
  /// Predicts by dt and updates with z (measurement std r); an innovation beyond `gate` (m)
  /// restarts the filter at z. Returns the filtered position.
  Eigen::Vector3d update(const Eigen::Vector3d& z, double dt, double accel_std, double r, double gate);
};

/// Front/back stage of one person: filters "faces away from the camera" with hysteresis from the
/// assembled skeleton's own front, the walking direction and the continuity of the left axis.
struct FacingFilter {
  bool initialised = false;
  bool away = false;   ///< filtered hypothesis
  int contrary = 0;    ///< consecutive frames of evidence against it
  /// Returns true when `raw` (camera frame, Kinect20) has its sides swapped and must be mirrored.
  /// `previous`: the person's previous output (after this stage) when recent, else null.
  bool decide(const Skeleton& raw, const Skeleton* previous, const std::optional<Eigen::Vector3d>& velocity,
              int hysteresis);
};

}  // namespace rgbd_people::pose::detail
