// Motion: gait contact and speed, running flight, path following, action clips.
#include "rgbd_people/core/error.h"
#include "rgbd_people/sim/motion.h"

#include <gtest/gtest.h>

#include <cmath>

namespace rgbd_people::sim {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

struct ContactStats {
  double min_sole = 1e9;        // lowest sole over the run
  double max_slide = 0;         // largest horizontal drift of a foot while on the floor
  std::array<double, 2> min_per_foot{1e9, 1e9};
  int contacts = 0;             // contact intervals seen
  bool flight = false;          // both feet off the floor at some time
};

/// The four bottom corners of each shoe box (left, right) in the world.
std::array<std::array<Vector3d, 4>, 2> soleCorners(const BodyShape& s, const BodyPose& p) {
  std::array<std::array<Vector3d, 4>, 2> out;
  for (const Primitive& prim : bodyPrimitives(s, Clothing(), p, 1)) {
    if (prim.part != BodyPart::FootLeft && prim.part != BodyPart::FootRight) continue;
    const int k = prim.part == BodyPart::FootLeft ? 0 : 1;
    const Box& b = prim.box;
    int i = 0;
    for (double sx : {-1.0, 1.0})
      for (double sy : {-1.0, 1.0})
        out[k][i++] = b.centre + b.rotation * Vector3d(sx * b.half.x(), sy * b.half.y(), -b.half.z());
  }
  return out;
}

/// Samples a motion at 250 Hz. A foot is on the floor when its lowest sole corner is within 3 mm
/// of it; its slide is the horizontal travel of the sole corners that stay on the floor, summed over
/// one contact.
template <typename F>
ContactStats contactStats(const BodyShape& s, F poseAt, double t0, double t1) {
  ContactStats st;
  const double on_floor = 0.003;
  std::array<bool, 2> down{false, false};
  std::array<double, 2> slide{0, 0};
  auto prev = soleCorners(s, poseAt(t0));
  for (double t = t0; t <= t1; t += 0.004) {
    const BodyPose p = poseAt(t);
    const auto soles = soleHeights(s, p);
    const auto corners = soleCorners(s, p);
    bool any = false;
    for (int k = 0; k < 2; ++k) {
      st.min_sole = std::min(st.min_sole, soles[k]);
      st.min_per_foot[k] = std::min(st.min_per_foot[k], soles[k]);
      const bool on = soles[k] < on_floor;
      any = any || on;
      if (on && !down[k]) {
        slide[k] = 0;
        ++st.contacts;
      } else if (on) {
        double step = 0;
        for (int i = 0; i < 4; ++i)
          if (corners[k][i].z() < on_floor && prev[k][i].z() < on_floor)
            {
            const Vector3d d = corners[k][i] - prev[k][i];
            step = std::max(step, std::hypot(d.x(), d.y()));
          }
        slide[k] += step;
        st.max_slide = std::max(st.max_slide, slide[k]);
      }
      down[k] = on;
    }
    prev = corners;
    if (!any) st.flight = true;
  }
  return st;
}

TEST(Motion, GaitParametersFollowSpeedAndStature) {
  const BodyShape s = BodyShape::standard(1.75);
  const Gait g = Gait::forSpeed(s, 1.4);
  EXPECT_NEAR(g.step_length, 0.415 * 1.75, 1e-9);
  EXPECT_NEAR(g.cadence * 60, 115.6, 1.0);  // steps per minute, adult normal gait ~ 110-120
  EXPECT_GT(g.duty, 0.5);
  const Gait r = Gait::forSpeed(s, 3.5, true);
  EXPECT_LT(r.duty, 0.5);
  EXPECT_GT(r.cadence, g.cadence);
  EXPECT_THROW(Gait::forSpeed(s, 0.0), Error);
  EXPECT_THROW(Gait::forSpeed(s, std::nan("")), Error);
}

TEST(Motion, WalkingFeetTouchButNeverPenetrateTheFloorAndDoNotSlide) {
  std::mt19937 rng(8);
  std::vector<BodyShape> shapes{BodyShape::standard(1.75), BodyShape::standard(1.52, true),
                                BodyShape::standard(1.98), BodyShape::sample(rng)};
  for (const BodyShape& s : shapes) {
    for (double v : {0.6, 1.0, 1.4, 1.9}) {
      const Gait g = Gait::forSpeed(s, v);
      const ContactStats st =
          contactStats(s, [&](double t) { return locomotionPose(s, g, t); }, 0.0, 3 * g.stridePeriod());
      SCOPED_TRACE("height " + std::to_string(s.height) + " speed " + std::to_string(v));
      EXPECT_GE(st.min_sole, -0.01);
      EXPECT_LT(st.min_per_foot[0], 0.002);
      EXPECT_LT(st.min_per_foot[1], 0.002);
      EXPECT_LT(st.max_slide, 0.03);
      EXPECT_GE(st.contacts, 5);
      EXPECT_FALSE(st.flight);
    }
  }
}

TEST(Motion, WalkingSpeedOverACycleIsTheRequestedSpeed) {
  const BodyShape s = BodyShape::standard(1.70);
  for (double v : {0.8, 1.3, 1.8}) {
    const Gait g = Gait::forSpeed(s, v);
    const double T = g.stridePeriod();
    const Skeleton a = skeletonKinect20(s, locomotionPose(s, g, 0.3));
    const Skeleton b = skeletonKinect20(s, locomotionPose(s, g, 0.3 + T));
    const double hip_speed = (b[KinectJoint::HipCenter].position - a[KinectJoint::HipCenter].position).norm() / T;
    const double foot_speed = (b[KinectJoint::FootLeft].position - a[KinectJoint::FootLeft].position).norm() / T;
    EXPECT_NEAR(hip_speed, v, 0.05 * v);
    EXPECT_NEAR(foot_speed, v, 0.05 * v);
  }
}

TEST(Motion, WalkingLooksLikeWalking) {
  const BodyShape s = BodyShape::standard(1.75);
  const Gait g = Gait::forSpeed(s, 1.3);
  const double T = g.stridePeriod();
  double zmin = 1e9, zmax = -1e9, knee_max = 0, arm_min = 1e9, arm_max = -1e9;
  for (double t = 0; t < T; t += 0.005) {
    const BodyPose p = locomotionPose(s, g, t);
    const Skeleton sk = skeletonKinect20(s, p);
    const double z = sk[KinectJoint::HipCenter].position.z();
    zmin = std::min(zmin, z);
    zmax = std::max(zmax, z);
    knee_max = std::max(knee_max, Eigen::AngleAxisd(p[BodyJoint::KneeLeft]).angle());
    // Arm swing relative to the pelvis, in counter phase with the legs.
    const double hand = sk[KinectJoint::HandLeft].position.x() - sk[KinectJoint::HipCenter].position.x();
    arm_min = std::min(arm_min, hand);
    arm_max = std::max(arm_max, hand);
    const double foot = sk[KinectJoint::FootLeft].position.x() - sk[KinectJoint::HipCenter].position.x();
    if (std::abs(t - 0.0) < 1e-9) {  // left heel strike: left foot ahead, left hand behind
      EXPECT_GT(foot, 0.2);
      EXPECT_LT(hand, 0.0);
    }
  }
  const double bob = zmax - zmin;
  EXPECT_GT(bob, 0.01);
  EXPECT_LT(bob, 0.08);
  EXPECT_GT(knee_max, 45.0 * M_PI / 180);  // swing knee flexion ~ 60 deg
  EXPECT_LT(knee_max, 85.0 * M_PI / 180);
  EXPECT_GT(arm_max - arm_min, 0.15);
}

TEST(Motion, RunningHasAFlightPhaseAndStaysAboveTheFloor) {
  const BodyShape s = BodyShape::standard(1.75);
  const Gait g = Gait::forSpeed(s, 3.2, true);
  const ContactStats st =
      contactStats(s, [&](double t) { return locomotionPose(s, g, t); }, 0.0, 3 * g.stridePeriod());
  EXPECT_TRUE(st.flight);
  EXPECT_GE(st.min_sole, -0.01);
  EXPECT_LT(st.min_per_foot[0], 0.002);
  EXPECT_LT(st.max_slide, 0.03);
}

TEST(Motion, StandingAndTurningKeepTheFeetPlanted) {
  const BodyShape s = BodyShape::standard(1.65, true);
  const ContactStats stand = contactStats(s, [&](double t) { return standingPose(s, t, 4); }, 0.0, 6.0);
  EXPECT_GE(stand.min_sole, -0.005);
  EXPECT_LT(stand.max_slide, 0.005);
  EXPECT_EQ(stand.contacts, 2);
  const double rate = 1.2;
  const ContactStats turn = contactStats(s, [&](double t) { return turningPose(s, t, rate); }, 0.0, 4.0);
  EXPECT_GE(turn.min_sole, -0.01);
  EXPECT_LT(turn.max_slide, 0.03);
  EXPECT_GE(turn.contacts, 6);  // it steps
  EXPECT_NEAR(turningPose(s, 2.0, rate).heading, 2.4, 1e-12);
  const BodyPose p = turningPose(s, 2.0, rate);
  EXPECT_LT(p.position.norm(), 1e-12);  // on the spot
}

TEST(Motion, PathFollowingWalksAlongThePolyline) {
  const BodyShape s = BodyShape::standard();
  const PathMotion path(s, {{0, 0}, {4, 0}, {4, 3}}, 1.2, false, 1.0);
  EXPECT_NEAR(path.length(), 7.0, 1e-12);
  EXPECT_NEAR(path.endTime(), 1.0 + 7.0 / 1.2, 1e-12);
  const BodyPose before = path.at(0.5);
  EXPECT_LT(before.position.norm(), 0.02);
  const BodyPose mid = path.at(1.0 + 2.0 / 1.2);  // 2 m along the first leg
  EXPECT_NEAR(mid.position.x(), 2.0, 1e-9);
  EXPECT_LT(std::abs(mid.position.y()), 0.03);  // lateral sway only
  EXPECT_NEAR(mid.heading, 0.0, 1e-9);
  const BodyPose second = path.at(1.0 + 5.5 / 1.2);  // 1.5 m up the second leg
  EXPECT_NEAR(second.position.y(), 1.5, 0.03);
  EXPECT_NEAR(second.position.x(), 4.0, 0.03);
  EXPECT_NEAR(second.heading, M_PI / 2, 1e-9);
  const BodyPose corner = path.at(1.0 + 4.0 / 1.2);
  EXPECT_NEAR(corner.heading, M_PI / 4, 1e-6);  // smoothed at the corner
  const BodyPose after = path.at(100.0);
  EXPECT_LT((after.position - Vector2d(4, 3)).norm(), 0.02);
  EXPECT_THROW(PathMotion(s, {{0, 0}}, 1.0), Error);
  EXPECT_THROW(PathMotion(s, {{0, 0}, {0, 0}}, 1.0), Error);
  EXPECT_THROW(PathMotion(s, {{0, 0}, {1, std::nan("")}}, 1.0), Error);
  EXPECT_THROW(PathMotion(s, {{0, 0}, {1, 0}}, -1.0), Error);
  // The walk on the straight leg keeps the feet planted.
  const ContactStats st = contactStats(s, [&](double t) { return path.at(t); }, 1.2, 3.5);
  EXPECT_LT(st.max_slide, 0.03);
  EXPECT_GE(st.min_sole, -0.01);
}

double maxJointDisplacement(const Skeleton& a, const Skeleton& b) {
  double m = 0;
  for (std::size_t j = 0; j < a.size(); ++j) m = std::max(m, (a[j].position - b[j].position).norm());
  return m;
}

TEST(Motion, EveryActionMovesTheBodyAndVariesByActor) {
  const BodyShape s = BodyShape::standard(1.72);
  std::mt19937 r0(0);
  const Clip standing = actionClip("standing", r0, s);
  const Skeleton rest = skeletonKinect20(s, standing.at(s, 0.0));  // relaxed upright pose
  ASSERT_EQ(actionNames().size(), 15u);
  for (const std::string& name : actionNames()) {
    SCOPED_TRACE(name);
    std::mt19937 r1(1), r2(2);
    const Clip c1 = actionClip(name, r1, s), c2 = actionClip(name, r2, s);
    ASSERT_GT(c1.duration(), 1.0);
    EXPECT_LT(c1.duration(), 8.0);
    double displacement = 0, differ = 0;
    double min_sole = 1e9;
    for (double u = 0; u <= 1.0; u += 0.02) {
      const BodyPose p1 = c1.at(s, u * c1.duration());
      const Skeleton k1 = skeletonKinect20(s, p1);
      displacement = std::max(displacement, maxJointDisplacement(k1, rest));
      differ = std::max(differ, maxJointDisplacement(k1, skeletonKinect20(s, c2.at(s, u * c2.duration()))));
      const auto soles = soleHeights(s, p1);
      min_sole = std::min({min_sole, soles[0], soles[1]});
    }
    if (name == "standing") {
      EXPECT_LT(displacement, 0.10);
      EXPECT_GT(displacement, 0.005);
    } else {
      EXPECT_GT(displacement, 0.10);
    }
    EXPECT_GT(differ, 0.01) << "two actors perform it identically";
    EXPECT_GE(min_sole, -0.01);
    // Deterministic from the seed.
    std::mt19937 r1b(1);
    const Clip again = actionClip(name, r1b, s);
    EXPECT_EQ(again.duration(), c1.duration());
    EXPECT_LT(maxJointDisplacement(skeletonKinect20(s, again.at(s, 0.5 * again.duration())),
                                   skeletonKinect20(s, c1.at(s, 0.5 * c1.duration()))), 1e-12);
  }
  std::mt19937 rng(0);
  EXPECT_THROW(actionClip("dance", rng, s), Error);
}

/// The joints of an action at the middle of its clip.
Skeleton middleOf(const std::string& name, const BodyShape& s, double at = 0.5) {
  std::mt19937 rng(7);
  const Clip c = actionClip(name, rng, s);
  return skeletonKinect20(s, c.at(s, at * c.duration()));
}

TEST(Motion, ActionsPutTheLimbsWhereTheyBelong) {
  using K = KinectJoint;
  const BodyShape s = BodyShape::standard(1.75);
  {
    const Skeleton k = middleOf("wave", s);
    EXPECT_GT(k[K::HandRight].position.z(), k[K::ShoulderRight].position.z() + 0.1);
    EXPECT_LT(k[K::HandLeft].position.z(), k[K::HipCenter].position.z());
  }
  {
    const Skeleton k = middleOf("scratch_head", s, 0.45);
    EXPECT_LT((k[K::HandRight].position - k[K::Head].position).norm(), 0.25);
    EXPECT_GT(k[K::HandRight].position.z(), k[K::ShoulderRight].position.z() + 0.2);
  }
  {
    const Skeleton k = middleOf("point", s);
    EXPECT_NEAR(k[K::HandRight].position.z(), k[K::ShoulderRight].position.z(), 0.12);
    EXPECT_GT(k[K::HandRight].position.x() - k[K::ShoulderRight].position.x(), 0.5);
  }
  {
    const Skeleton k = middleOf("check_watch", s);
    EXPECT_GT(k[K::WristLeft].position.z(), k[K::ElbowLeft].position.z());
    EXPECT_GT(k[K::WristLeft].position.x(), k[K::ShoulderLeft].position.x() + 0.15);
  }
  {
    const Skeleton k = middleOf("cross_arms", s);
    // Forearms across the chest: each wrist on the other side of the mid line or at it.
    EXPECT_LT(k[K::WristLeft].position.y(), 0.06);
    EXPECT_GT(k[K::WristRight].position.y(), -0.06);
    EXPECT_GT(k[K::WristLeft].position.x(), 0.1);
  }
  {
    std::mt19937 rng(3);
    const Clip c = actionClip("sit_down", rng, s);
    const Skeleton end = skeletonKinect20(s, c.at(s, c.duration()));
    EXPECT_LT(end[K::HipCenter].position.z(), 0.62 * s.hipCentreHeight());
    EXPECT_NEAR(end[K::KneeLeft].position.z(), end[K::HipLeft].position.z(), 0.12);  // thighs ~ level
    const Skeleton start = skeletonKinect20(s, c.at(s, 0));
    // Feet stay where they were.
    EXPECT_LT((end[K::FootLeft].position - start[K::FootLeft].position).head<2>().norm(), 0.03);
  }
  {
    const Skeleton k = middleOf("pick_up", s);
    EXPECT_LT(k[K::HandRight].position.z(), 0.45);
  }
  {
    std::mt19937 rng(3);
    const Clip c = actionClip("turn_around", rng, s);
    EXPECT_NEAR(c.at(s, c.duration()).heading, M_PI, 0.05);
  }
  {
    std::mt19937 rng(3);
    const Clip c = actionClip("walk", rng, s);
    EXPECT_GT(c.at(s, c.duration()).position.x(), 2.0);
  }
  {
    const Skeleton k = middleOf("kick", s, 0.48);
    EXPECT_GT(k[K::FootRight].position.z(), 0.3);
    EXPECT_LT(k[K::FootLeft].position.z(), 0.05);
  }
}

TEST(Motion, BadArgumentsAreRejected) {
  const BodyShape s = BodyShape::standard();
  const double nan = std::nan("");
  Gait g = Gait::forSpeed(s, 1.2);
  EXPECT_THROW(locomotionPose(s, g, nan), Error);
  g.cadence = 0;
  EXPECT_THROW(locomotionPose(s, g, 1.0), Error);
  g = Gait::forSpeed(s, 1.2);
  g.duty = 1.0;
  EXPECT_THROW(locomotionPose(s, g, 1.0), Error);
  EXPECT_THROW(standingPose(s, nan), Error);
  EXPECT_THROW(turningPose(s, 1.0, nan), Error);
  EXPECT_THROW(placePose(BodyPose(), Vector2d(nan, 0), 0.0), Error);
  std::mt19937 rng(1);
  EXPECT_THROW(actionClip("wave", rng, s).at(s, nan), Error);
}

TEST(Motion, ClipsRejectBadKeys) {
  Clip c;
  c.name = "bad";
  EXPECT_THROW(c.at(BodyShape::standard(), 0.0), Error);
  c.keys = {{1.0, BodyPose()}, {0.5, BodyPose()}};
  EXPECT_THROW(c.at(BodyShape::standard(), 0.7), Error);
}

}  // namespace
}  // namespace rgbd_people::sim
