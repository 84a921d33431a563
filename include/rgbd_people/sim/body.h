// The synthetic world's articulated human body: shape, clothing, pose, forward kinematics,
// skeletons in both joint sets and the renderable primitives (docs/simulator-body.md).
// Everything is in the world frame (z up, floor at z = 0, metres); left/right are the person's own.
#pragma once

#include "rgbd_people/core/skeleton.h"
#include "rgbd_people/sim/primitives.h"

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <random>
#include <vector>

namespace rgbd_people::sim {

/// Body dimensions in metres. Lengths come from stature ratios (Drillis & Contini 1966 as tabled by
/// Winter, "Biomechanics and Motor Control of Human Movement"), girths are full breadths (y, across
/// the body) and depths (x, front to back).
struct BodyShape {
  double height = 1.75;          ///< stature, floor to vertex
  bool female = false;

  // Segment lengths (joint centre to joint centre).
  double upper_arm = 0;          ///< shoulder - elbow          (0.186 H)
  double forearm = 0;            ///< elbow - wrist             (0.146 H)
  double hand = 0;               ///< wrist - fingertip         (0.108 H)
  double thigh = 0;              ///< hip - knee                (0.245 H)
  double shank = 0;              ///< knee - ankle              (0.246 H)
  double ankle_height = 0;       ///< floor - ankle centre      (0.039 H)
  double foot_length = 0;        ///< heel - toe                (0.152 H)
  double foot_width = 0;         ///<                           (0.055 H)
  double pelvis_drop = 0;        ///< hip centre (Kinect HipCenter) above the hip joints (0.020 H)
  double lower_trunk = 0;        ///< HipCenter - Spine         (0.080 H)
  double upper_trunk = 0;        ///< Spine - ShoulderCenter    (to shoulder height 0.818 H)
  double neck_head = 0;          ///< ShoulderCenter - head centre (0.117 H)
  double neck_length = 0;        ///< ShoulderCenter - chin     (0.052 H)
  double head_height = 0;        ///< chin - vertex             (0.130 H)
  double head_width = 0, head_depth = 0;

  // Breadths.
  double shoulder_width = 0;     ///< outer breadth across the shoulders (0.259 H)
  double hip_width = 0;          ///< breadth across the hips   (0.191 H)
  double chest_width = 0, chest_depth = 0;
  double waist_width = 0, waist_depth = 0;
  double hip_depth = 0;
  // Limb radii (capsules).
  double neck_radius = 0, upper_arm_radius = 0, forearm_radius = 0, thigh_radius = 0,
         shank_radius = 0;

  /// The average person of a stature (all ratios at their table values, average girths).
  static BodyShape standard(double height = 1.75, bool female = false);
  /// A random person, deterministic from the generator: sex 50/50, stature normal per sex
  /// (men 1.757 +- 0.071 m, women 1.629 +- 0.064 m) redrawn until inside [min_height, max_height],
  /// segment ratios jittered by `ratio_jitter` (relative sd), girths by a body-mass factor
  /// (sd 10 %) plus a per-girth sd of 4 %.
  static BodyShape sample(std::mt19937& rng, double min_height = 1.5, double max_height = 2.0,
                          double ratio_jitter = 0.03);

  /// Distance between the two shoulder joints / the two hip joints.
  double shoulderJointSeparation() const { return shoulder_width - 2.0 * upper_arm_radius; }
  double hipJointSeparation() const { return 0.55 * hip_width; }
  /// Height of the hip joints / HipCenter above the floor when standing upright.
  double hipHeight() const { return ankle_height + shank + thigh; }
  double hipCentreHeight() const { return hipHeight() + pelvis_drop; }

  /// Length of Skeleton::bones(set)[bone] when it is rigid in this model; Kinect20 bones are all
  /// rigid, Nite15's Torso-Hip and Knee-Foot bones are not (returns a negative value for those).
  double boneLength(JointSet set, std::size_t bone) const;

  /// Throws rgbd_people::Error("body shape", ...) when a value is not finite, not positive or the
  /// stature is outside [1.0, 2.5] m.
  void validate() const;
};

/// Garments, skin and hair. Swapping the Clothing of a BodyShape models a change of clothes.
struct Clothing {
  Material upper;                ///< shirt / jacket: torso, upper arms (and forearms with long sleeves)
  Material lower;                ///< trousers / skirt: pelvis, thighs, shins (shins with long legs)
  Material skin;                 ///< head, neck, hands (forearms with short sleeves)
  Material hair;
  Material shoes;
  bool long_sleeves = true;
  bool long_legs = true;         ///< false: shorts (skin on the shins)
  int hair_style = 0;            ///< 0 short, 1 long, 2 none (bald)
  /// Draw a face on the head (Material texture 4; its features person-specific, from the body's
  /// dimensions: faceFeatures). Off by default: the suites that need faces turn it on.
  bool face = false;

  /// Random garments (colours from a palette of common garment colours plus jitter, 30 % textured),
  /// skin and hair tones, deterministic from the generator.
  static Clothing sample(std::mt19937& rng);
};

/// Rotational joints of the body model. Each rotates its segment relative to the parent segment.
enum class BodyJoint : std::uint8_t {
  Pelvis,                        ///< pelvis relative to the heading frame (root)
  Lumbar, Thorax, Neck,          ///< at HipCenter, Spine, ShoulderCenter
  ShoulderLeft, ElbowLeft, WristLeft,
  ShoulderRight, ElbowRight, WristRight,
  HipLeft, KneeLeft, AnkleLeft,
  HipRight, KneeRight, AnkleRight,
  Count
};
constexpr std::size_t kBodyJointCount = static_cast<std::size_t>(BodyJoint::Count);

/// Parent of each body joint / segment (-1 for the pelvis).
int bodyJointParent(BodyJoint j);
const char* toString(BodyJoint j);

/// A body pose (named BodyPose so that it never shadows rgbd_people::Pose, the rigid transform).
/// Rotations are relative to the parent segment and expressed in the parent's rest
/// axes: x forward, y to the person's left, z up (the rest pose is standing upright, arms hanging,
/// palms facing the thighs). Identity everywhere is the rest pose. Sign conventions of the helpers
/// in motion.h: flexion of hip/shoulder moves the limb forward, knee flexion moves the shank back.
struct BodyPose {
  Eigen::Vector2d position{0, 0};  ///< world (x, y) of the floor point below the HipCenter at rest
  double heading = 0.0;            ///< yaw about world z; 0 faces world +x
  double pelvis_offset = 0.0;      ///< HipCenter height minus its standing height (m)
  std::array<Eigen::Quaterniond, kBodyJointCount> rotation;

  BodyPose();
  /// Throws Error("body pose", ...) when a coordinate, the heading or the offset is not finite or
  /// a rotation is not a finite non-zero quaternion (forwardKinematics calls it).
  void validate() const;
  Eigen::Quaterniond& operator[](BodyJoint j) { return rotation[static_cast<std::size_t>(j)]; }
  const Eigen::Quaterniond& operator[](BodyJoint j) const {
    return rotation[static_cast<std::size_t>(j)];
  }
};

/// World frames of every segment after forward kinematics. Segment i is the one body joint i moves;
/// its origin is that joint's centre and its axes are the rest axes carried along (x forward,
/// y left, z up at rest).
struct BodyFrames {
  std::array<Eigen::Matrix3d, kBodyJointCount> rotation;
  std::array<Eigen::Vector3d, kBodyJointCount> origin;
  Eigen::Vector3d hip_centre, spine, shoulder_centre, head;
  Eigen::Vector3d hand_left, hand_right, foot_left, foot_right;
};

/// Forward kinematics. Microseconds; no allocation. Throws Error for an invalid pose.
BodyFrames forwardKinematics(const BodyShape& shape, const BodyPose& pose);

/// The true skeleton in the WORLD frame (frame_id "world"), every joint Tracked, with absolute link
/// orientations: the rotation whose columns are the link's axes in world coordinates, y along the
/// bone that ends at the joint (parent -> joint), z towards the person's front in the rest pose
/// (towards up for the foot bone), x = y cross z. HipCenter (and Nite Torso for the hips) take the
/// pelvis frame with y up, z forward.
Skeleton bodySkeleton(const BodyShape& shape, const BodyPose& pose, JointSet set = JointSet::Kinect20,
                      int person_id = -1);
inline Skeleton skeletonKinect20(const BodyShape& shape, const BodyPose& pose) {
  return bodySkeleton(shape, pose, JointSet::Kinect20);
}
inline Skeleton skeletonNite15(const BodyShape& shape, const BodyPose& pose) {
  return bodySkeleton(shape, pose, JointSet::Nite15);
}

/// Number of primitives bodyPrimitives() produces (19).
constexpr std::size_t kBodyPrimitiveCount = 19;

/// A person's face features (Material::face, texture 4), deterministic from the body's dimensions
/// (every BodyShape::sample person has their own): eye spacing +-0.03, eye height +-0.03, eye size
/// +-0.02, brow height +-0.02, mouth height +-0.03 and width +-0.05 around the defaults.
std::array<float, 6> faceFeatures(const BodyShape& shape);

/// The renderable body: ellipsoids for head, hair, chest, abdomen and pelvis, capsules for the
/// shoulder girdle, neck and limbs, ellipsoids for the hands, boxes for the shoes; each labelled
/// with its BodyPart and `person_id`.
std::vector<Primitive> bodyPrimitives(const BodyShape& shape, const Clothing& clothing,
                                      const BodyPose& pose, int person_id);
/// Same, appending to `out` (no allocation once `out` has the capacity).
void appendBodyPrimitives(const BodyShape& shape, const Clothing& clothing, const BodyPose& pose,
                          int person_id, std::vector<Primitive>& out);

/// Lowest z of each shoe sole (box corners) for a pose: {left, right}.
std::array<double, 2> soleHeights(const BodyShape& shape, const BodyPose& pose);

/// Distance from a point to the surface-or-inside of a primitive (0 inside): used by tests and by
/// ground truth that asks whether a point is on the body.
double distanceToPrimitive(const Primitive& p, const Eigen::Vector3d& x);

}  // namespace rgbd_people::sim
