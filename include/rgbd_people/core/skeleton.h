// Skeletons in the two joint sets the thesis uses (Appendix A): Kinect SDK v1 (20 joints) and
// NiTE (15 joints).
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace rgbd_people {

enum class JointSet { Kinect20, Nite15 };

/// Kinect for Windows SDK v1 joints, in the SDK's own order (NUI_SKELETON_POSITION_INDEX).
enum class KinectJoint : std::uint8_t {
  HipCenter, Spine, ShoulderCenter, Head,
  ShoulderLeft, ElbowLeft, WristLeft, HandLeft,
  ShoulderRight, ElbowRight, WristRight, HandRight,
  HipLeft, KneeLeft, AnkleLeft, FootLeft,
  HipRight, KneeRight, AnkleRight, FootRight,
  Count
};

/// NiTE 1.5 joints (the 15 OpenNI XnSkeletonJoint values NiTE reports), in OpenNI's order.
enum class NiteJoint : std::uint8_t {
  Head, Neck, Torso,
  LeftShoulder, LeftElbow, LeftHand,
  RightShoulder, RightElbow, RightHand,
  LeftHip, LeftKnee, LeftFoot,
  RightHip, RightKnee, RightFoot,
  Count
};

/// What the skeletal tracker said of a joint.
enum class JointState : std::uint8_t { NotTracked = 0, Inferred = 1, Tracked = 2 };

/// One joint: position in the skeleton's frame (metres) and, optionally, the absolute orientation
/// of the link it ends (rotation from the frame's axes to the link's, as the trackers report it).
struct Joint {
  Eigen::Vector3d position{0, 0, 0};
  JointState state = JointState::NotTracked;
  std::optional<Eigen::Quaterniond> orientation;
};

/// "Left"/"right" are the person's own sides.
class Skeleton {
 public:
  explicit Skeleton(JointSet set = JointSet::Kinect20);

  JointSet jointSet() const { return set_; }
  std::size_t size() const { return joints_.size(); }
  static std::size_t jointCount(JointSet set) { return set == JointSet::Kinect20 ? 20 : 15; }

  Joint& operator[](std::size_t i) { return joints_.at(i); }
  const Joint& operator[](std::size_t i) const { return joints_.at(i); }
  /// Named access; throws std::logic_error when the name is of the other joint set.
  Joint& operator[](KinectJoint j);
  const Joint& operator[](KinectJoint j) const;
  Joint& operator[](NiteJoint j);
  const Joint& operator[](NiteJoint j) const;

  const std::vector<Joint>& joints() const { return joints_; }

  /// Number of joints in state Tracked.
  std::size_t trackedCount() const;
  /// True when every joint position is finite.
  bool finite() const;

  /// Converts to the other joint set (see docs/conventions.md, "Joint sets"). Kinect20 -> Nite15
  /// drops wrists and ankles (NiTE hands/feet take the Kinect hand/foot joints; torso = spine;
  /// neck = shoulder centre). Nite15 -> Kinect20 fills the joints NiTE lacks: hip centre = mean of
  /// the hips, wrists = hands, ankles = feet, all marked at most Inferred.
  Skeleton toJointSet(JointSet target) const;

  /// Joint names, e.g. "HipCenter", "LeftShoulder".
  static const std::string& jointName(JointSet set, std::size_t joint);
  /// Index of a joint by name; -1 when unknown.
  static int jointIndex(JointSet set, const std::string& name);
  /// Bones (parent, child) forming the kinematic tree rooted at the hip centre / torso.
  static const std::vector<std::pair<int, int>>& bones(JointSet set);
  /// (left, right) joint pairs.
  static const std::vector<std::pair<int, int>>& symmetricPairs(JointSet set);
  /// The joint's left/right mirror (itself for joints on the mid line).
  static int mirrorJoint(JointSet set, int joint);

  int person_id = -1;    ///< tracker's user / person id, -1 when unknown
  double stamp = 0.0;    ///< seconds
  std::string frame_id = "camera_optical";  ///< frame the positions are expressed in

 private:
  JointSet set_;
  std::vector<Joint> joints_;
};

/// The joint of the other set that corresponds to `joint`, or -1 when it has no counterpart.
int correspondingJoint(JointSet from, int joint, JointSet to);

const char* toString(JointSet set);
const char* toString(JointState state);

}  // namespace rgbd_people
