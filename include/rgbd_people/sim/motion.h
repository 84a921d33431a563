// Motion of the synthetic people: gait (walking, running), standing, turning on the spot, path
// following and keyframe clips with the 15 IAS-Lab actions (docs/simulator-body.md).
#pragma once

#include "rgbd_people/sim/body.h"

#include <Eigen/Core>
#include <random>
#include <string>
#include <vector>

namespace rgbd_people::sim {

/// Joint angles in degrees, a readable way to author poses. Signs: flexion moves a limb forward
/// (knee flexion moves the shank back), abduction moves it away from the mid line, twist of an arm
/// is an external rotation, trunk/neck "side" bends to the person's left, "twist"/"yaw" turn left,
/// ankle > 0 points the toes down. Left and right arms/legs use the same signs (mirrored).
struct JointAngles {
  struct Arm { double flex = 0, abd = 5, twist = 0, elbow = 8, wrist = 0; };
  struct Leg { double flex = 0, abd = 0, knee = 0, ankle = 0; };
  double pelvis_flex = 0, pelvis_roll = 0, pelvis_yaw = 0;
  double trunk = 0, trunk_side = 0, trunk_twist = 0;
  double neck = 0, neck_side = 0, neck_yaw = 0;
  Arm arm_left, arm_right;
  Leg leg_left, leg_right;
};

/// The rotations of a pose from angles (root position, heading and pelvis offset left at zero).
BodyPose poseFromAngles(const JointAngles& a);

/// Gait parameters of one person at one speed.
struct Gait {
  double speed = 1.3;        ///< m/s
  bool running = false;
  double step_length = 0.7;  ///< m (half a stride)
  double cadence = 1.85;     ///< steps per second
  double duty = 0.6;         ///< fraction of a stride a foot is on the floor (< 0.5: flight)
  double arm_swing = 1.0;    ///< amplitude factor

  double stridePeriod() const { return 2.0 / cadence; }
  /// Step length from stature and speed (walking: 0.415 H at 1.4 m/s, growing with sqrt(speed);
  /// running: 0.55 H at 3 m/s), cadence = speed / step length, duty 0.62 -> 0.58 with walking
  /// speed, 0.38 running. Throws Error for a non-finite or non-positive speed.
  static Gait forSpeed(const BodyShape& shape, double speed, bool running = false);
};

/// BodyPose of a person walking or running along +x of the world from x = 0 at t = 0 (phase 0 = left
/// heel strike): root x = speed * t, feet planted during stance (leg inverse kinematics), heel-off
/// roll, swing with toe clearance, counter-phase arm swing, pelvis rotation, list and lateral sway,
/// vertical bob from the legs' reach. Throws Error for a non-finite t or a gait with a non-positive
/// or non-finite speed, step length or cadence, or a duty outside (0.2, 0.9).
BodyPose locomotionPose(const BodyShape& shape, const Gait& gait, double t);

/// Standing with a small idle sway (feet planted), phases from `seed`. Throws Error for a
/// non-finite t (as do turningPose, placePose and Clip::at for non-finite arguments).
BodyPose standingPose(const BodyShape& shape, double t, unsigned seed = 0);

/// Turning on the spot at `rate` rad/s (positive: counter-clockwise seen from above), stepping:
/// each foot keeps its place and direction while on the floor.
BodyPose turningPose(const BodyShape& shape, double t, double rate);

/// Places a pose (in the person's own frame: walking along +x from the origin) at a world position
/// and heading.
BodyPose placePose(const BodyPose& local, const Eigen::Vector2d& position, double heading);

/// Walking (or running) along a polyline at a constant speed, heading along the path (smoothed at
/// the corners), standing before the start and after the end.
class PathMotion {
 public:
  /// Throws Error for fewer than two waypoints, a non-finite coordinate, a zero-length path or a
  /// non-positive speed.
  PathMotion(const BodyShape& shape, std::vector<Eigen::Vector2d> waypoints, double speed,
             bool running = false, double start_time = 0.0);

  BodyPose at(double t) const;
  double startTime() const { return start_; }
  double endTime() const { return start_ + length_ / gait_.speed; }
  double length() const { return length_; }
  const Gait& gait() const { return gait_; }
  /// Path point and heading at arc length s.
  Eigen::Vector2d pointAt(double s) const;
  double headingAt(double s) const;

 private:
  BodyShape shape_;
  std::vector<Eigen::Vector2d> points_;
  std::vector<double> cumulative_;  // arc length at each waypoint
  double length_ = 0, start_ = 0;
  Gait gait_;
};

/// One keyframe: the full pose (rotations and root motion) at a time.
struct Keyframe {
  double time = 0;
  BodyPose pose;
};

/// A keyframe animation. Rotations are slerped, root position, pelvis offset and heading are
/// interpolated linearly; `ease` applies a smoothstep between keys (authored gestures).
/// `anchor` plants the feet: after interpolation the pose is lowered/raised so the anchored sole(s)
/// touch the floor and shifted so the anchored foot (the mid point of both) stays where it is in the
/// first key.
struct Clip {
  enum class Anchor { None, Both, Left, Right };
  std::string name;
  std::vector<Keyframe> keys;
  Anchor anchor = Anchor::Both;
  bool ease = true;

  double duration() const { return keys.empty() ? 0.0 : keys.back().time - keys.front().time; }
  /// BodyPose at time t (clamped to the clip), in the actor's own frame; the body is needed for
  /// anchoring. Throws Error for an empty clip or keys out of time order.
  BodyPose at(const BodyShape& shape, double t) const;
};

/// Names of the 15 built-in IAS-Lab actions, in the dataset's order: check_watch, cross_arms,
/// get_up, kick, pick_up, point, punch, scratch_head, sit_down, standing, throw_from_bottom_up,
/// throw_over_head, turn_around, walk, wave.
const std::vector<std::string>& actionNames();

/// A built-in action performed by one actor: per-actor variation of speed (x0.8-1.25 duration),
/// amplitude (x0.85-1.15 of the gesture angles) and timing (jitter of the inner keys) drawn from
/// `rng`. Throws Error for an unknown name (the message lists the names).
Clip actionClip(const std::string& name, std::mt19937& rng, const BodyShape& shape = BodyShape::standard());

}  // namespace rgbd_people::sim
