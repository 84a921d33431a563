// Synthetic bodies for the long-term re-identification tests: a body rendered from a camera 1.1 m
// above the floor, its points (camera frame), their true part labels and the true skeleton.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "rgbd_people/reid/longterm_options.h"
#include "rgbd_people/sim/options.h"
#include "rgbd_people/reid/longterm.h"
#include "rgbd_people/sim/body.h"
#include "rgbd_people/sim/motion.h"
#include "rgbd_people/sim/render.h"
#include "rgbd_people/sim/sensor.h"
#include "rgbd_people/sim/tracker_skeleton.h"

namespace rgbd_people::reid::test {

constexpr double kPi = 3.14159265358979323846;

struct BodyView {
  Cloud points;                         ///< camera optical frame
  std::vector<sim::BodyPart> parts;     ///< true label per point
  Skeleton skeleton;                    ///< true skeleton, camera frame, with orientations
  Pose T_world_camera;
};

/// Camera 1.1 m above the world origin looking along world +x.
inline Pose testCamera() {
  SensorOptions o;
  o.mount_height = 1.1;
  return sim::cameraPoseOnRobot(Pose::Identity(), o);
}

/// A pose from angles placed at (x, y) with a heading (pi: facing the camera at the origin).
inline sim::BodyPose placed(const sim::JointAngles& a, double x, double y, double heading) {
  sim::BodyPose p = sim::poseFromAngles(a);
  p.position = Eigen::Vector2d(x, y);
  p.heading = heading;
  return p;
}

/// The standard pose of LongTermReidOptions' defaults as simulator angles: arms straight down,
/// turned out by arm_abduction_deg, legs straight.
inline sim::JointAngles standardAngles(const LongTermReidOptions& o) {
  sim::JointAngles a;
  a.arm_left = {0, o.arm_abduction_deg, 0, 0, 0};
  a.arm_right = {0, o.arm_abduction_deg, 0, 0, 0};
  a.leg_left = {0, o.leg_abduction_deg, 0, 0};
  a.leg_right = {0, o.leg_abduction_deg, 0, 0};
  return a;
}

/// A walking-like pose with bent limbs.
inline sim::JointAngles bentAngles(double phase = 0.0) {
  sim::JointAngles a;
  const double s = std::sin(phase), c = std::cos(phase);
  a.arm_left = {35 * s + 10, 12, 10, 45 + 10 * c, 5};
  a.arm_right = {-30 * s - 5, 18, -5, 25 + 10 * s, 0};
  a.leg_left = {25 * s + 5, 4, 30 + 10 * c, 8};
  a.leg_right = {-20 * s, 6, 15, -5};
  return a;
}

/// Renders one body (person id 1) at resolution `scale` of VGA.
inline BodyView renderBody(const sim::BodyShape& shape, const sim::BodyPose& pose, double scale = 0.5) {
  BodyView v;
  v.T_world_camera = testCamera();
  const Intrinsics K = Intrinsics::kinectV1().scaled(scale);
  sim::RenderOutput out;
  sim::render(sim::bodyPrimitives(shape, sim::Clothing(), pose, 1), {}, sim::Light(), K, v.T_world_camera, out);
  for (int r = 0; r < out.depth.rows; ++r) {
    for (int c = 0; c < out.depth.cols; ++c) {
      const float z = out.depth.at<float>(r, c);
      if (!std::isfinite(z) || out.person.at<unsigned short>(r, c) != 1) continue;
      v.points.push_back(K.backproject(c, r, z).cast<float>());
      v.parts.push_back(static_cast<sim::BodyPart>(out.part.at<unsigned char>(r, c)));
    }
  }
  v.skeleton = sim::toFrame(sim::bodySkeleton(shape, pose, JointSet::Kinect20, 1), v.T_world_camera.inverse(),
                            "camera_optical");
  return v;
}

/// Distance of a world point to the body's surface (0 inside).
inline double distanceToBody(const std::vector<sim::Primitive>& body, const Eigen::Vector3d& x) {
  double best = 1e9;
  for (const auto& p : body) best = std::min(best, sim::distanceToPrimitive(p, x));
  return best;
}

}  // namespace rgbd_people::reid::test
