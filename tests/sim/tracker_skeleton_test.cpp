// Simulated skeletal tracker: noise statistics, states, dropouts, acquisition, left-right flip, visibility.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numeric>
#include <string>

#include "rgbd_people/config/config.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/sim/body.h"
#include "rgbd_people/sim/render.h"
#include "rgbd_people/sim/sensor.h"
#include "rgbd_people/sim/tracker_skeleton.h"

namespace rgbd_people::sim {
namespace {

const Intrinsics K = Intrinsics::kinectV1();
constexpr double kPi = 3.14159265358979323846;

/// Camera 1.1 m above the world origin looking along world +x.
Pose camera() {
  SensorOptions o;
  o.mount_height = 1.1;
  return cameraPoseOnRobot(Pose::Identity(), o);
}

BodyPose poseAt(double x, double y, double heading) {
  BodyPose p;
  p.position = Eigen::Vector2d(x, y);
  p.heading = heading;
  return p;
}

/// True skeleton in the camera frame of a standard person at world (x, y); heading pi faces the camera.
Skeleton trueSkeleton(double x, double y = 0.0, double heading = kPi, JointSet set = JointSet::Kinect20, int id = 3) {
  Skeleton world = bodySkeleton(BodyShape::standard(1.75), poseAt(x, y, heading), set, id);
  world.stamp = 12.5;
  return toFrame(world, camera().inverse(), "camera_optical");
}

std::vector<JointVisibility> allVisible(const Skeleton& s) {
  std::vector<JointVisibility> v(s.size());
  for (auto& j : v) j.in_view = true;
  return v;
}

SimSkeletonOptions noAcquisition() {
  SimSkeletonOptions o;
  o.acquisition_frames = 0;
  o.nite_acquisition_frames = 0;
  return o;
}

double stddev(const std::vector<double>& x) {
  const double m = std::accumulate(x.begin(), x.end(), 0.0) / x.size();
  double s = 0;
  for (double v : x) s += (v - m) * (v - m);
  return std::sqrt(s / (x.size() - 1));
}

/// Per-axis errors of joint `j` over `n` frames spaced `dt` apart.
std::vector<double> errors(const Skeleton& truth, std::size_t j, int n, double dt, std::uint64_t seed,
                           const SimSkeletonOptions& o = noAcquisition(),
                           std::vector<JointVisibility> vis = {}) {
  if (vis.empty()) vis = allVisible(truth);
  TrackerSkeletonSimulator t(o, seed);
  std::vector<double> e;
  for (int i = 0; i < n; ++i) {
    const auto s = t.observe(truth, vis, 1.0, i * dt);
    EXPECT_TRUE(s.has_value());
    if (!s) return e;
    for (int a = 0; a < 3; ++a) e.push_back((*s)[j].position[a] - truth[j].position[a]);
  }
  return e;
}

TEST(TrackerSkeleton, PositionNoiseStdMatchesTheOptionAt2mAnd4m) {
  const SimSkeletonOptions o = noAcquisition();
  const std::size_t spine = static_cast<std::size_t>(KinectJoint::Spine);
  const std::size_t hand = static_cast<std::size_t>(KinectJoint::HandLeft);
  for (double d : {2.0, 4.0}) {
    const Skeleton truth = trueSkeleton(d);
    ASSERT_NEAR(truth[KinectJoint::HipCenter].position.z(), d, 1e-9);
    // Stamps 1 s apart: independent samples (correlation exp(-1/0.15) ~ 0.001).
    const double expected = o.position_noise * d / 2.0;
    EXPECT_NEAR(stddev(errors(truth, spine, 3000, 1.0, 7)), expected, 0.05 * expected) << d;
    EXPECT_NEAR(stddev(errors(truth, hand, 3000, 1.0, 8)), 2.0 * expected, 0.1 * expected) << d;
    TrackerSkeletonSimulator t(o, 1);
    EXPECT_DOUBLE_EQ(t.positionNoiseStd(d), expected);
  }
}

TEST(TrackerSkeleton, NoiseIsTemporallyCorrelated) {
  const Skeleton truth = trueSkeleton(2.5);
  const std::size_t j = static_cast<std::size_t>(KinectJoint::ShoulderCenter);
  auto lag1 = [&](double dt) {
    const std::vector<double> e = errors(truth, j, 3000, dt, 21);
    double num = 0, den = 0;
    for (std::size_t i = 0; i + 3 < e.size(); ++i) {  // same axis one frame later is 3 entries on
      num += e[i] * e[i + 3];
      den += e[i] * e[i];
    }
    return num / den;
  };
  EXPECT_NEAR(lag1(1.0 / 30.0), std::exp(-1.0 / (30.0 * 0.15)), 0.05);  // 0.80
  EXPECT_NEAR(lag1(1.0), 0.0, 0.06);
}

TEST(TrackerSkeleton, OrientationsAreJitteredAroundTheTruth) {
  const Skeleton truth = trueSkeleton(2.0);
  TrackerSkeletonSimulator t(noAcquisition(), 4);
  const std::size_t j = static_cast<std::size_t>(KinectJoint::Spine);
  std::vector<double> angles;
  for (int i = 0; i < 1000; ++i) {
    const auto s = t.observe(truth, allVisible(truth), 1.0, i * 1.0);
    ASSERT_TRUE(s && (*s)[j].orientation);
    angles.push_back((*s)[j].orientation->angularDistance(*truth[j].orientation));
  }
  // Per-axis std 5 deg: the rotation angle's RMS is sqrt(3) * 5 deg.
  double ms = 0;
  for (double a : angles) ms += a * a;
  EXPECT_NEAR(std::sqrt(ms / angles.size()), std::sqrt(3.0) * 5.0 * kPi / 180.0, 0.01);
}

TEST(TrackerSkeleton, BiasIsConstantPerAcquisitionTurnsWithTheBodyAndLeavesTheJitterAlone) {
  SimSkeletonOptions o = noAcquisition();
  o.bias_noise = 0.03;
  SimSkeletonOptions jitter_only = noAcquisition();
  const std::size_t spine = static_cast<std::size_t>(KinectJoint::Spine);
  const std::size_t n = trueSkeleton(2.0).size();
  // The same seed with and without the bias: the difference is the bias alone, the same in every
  // frame of one acquisition (the jitter's random sequence is untouched).
  const Skeleton truth = trueSkeleton(2.0);
  TrackerSkeletonSimulator with(o, 5), without(jitter_only, 5);
  std::vector<Eigen::Vector3d> bias0(n);
  for (int i = 0; i < 20; ++i) {
    const auto a = with.observe(truth, allVisible(truth), 1.0, i / 30.0);
    const auto b = without.observe(truth, allVisible(truth), 1.0, i / 30.0);
    ASSERT_TRUE(a && b);
    for (std::size_t j = 0; j < n; ++j) {
      const Eigen::Vector3d d = (*a)[j].position - (*b)[j].position;
      if (i == 0) bias0[j] = d;
      else EXPECT_LT((d - bias0[j]).norm(), 1e-9) << i << " " << j;
    }
  }
  EXPECT_GT(bias0[spine].norm(), 1e-4);
  // Its spread matches the option (per axis, Tracked torso joint at 2 m): over many acquisitions.
  std::vector<double> e;
  TrackerSkeletonSimulator many(o, 9), plain(jitter_only, 9);
  for (int k = 0; k < 2000; ++k) {
    many.reset();
    plain.reset();
    const auto a = many.observe(truth, allVisible(truth), 1.0, 0.0);
    const auto b = plain.observe(truth, allVisible(truth), 1.0, 0.0);
    ASSERT_TRUE(a && b);
    for (int ax = 0; ax < 3; ++ax) e.push_back((*a)[spine].position[ax] - (*b)[spine].position[ax]);
  }
  EXPECT_NEAR(stddev(e), 0.03, 0.003);
  // In the person's root frame: the same person turned by 90 degrees has the bias turned with it.
  const Skeleton turned = trueSkeleton(2.0, 0.0, kPi / 2);
  TrackerSkeletonSimulator t1(o, 11), t2(jitter_only, 11), t3(o, 11), t4(jitter_only, 11);
  const auto a = t1.observe(truth, allVisible(truth), 1.0, 0.0), b = t2.observe(truth, allVisible(truth), 1.0, 0.0);
  const auto c = t3.observe(turned, allVisible(turned), 1.0, 0.0), d = t4.observe(turned, allVisible(turned), 1.0, 0.0);
  ASSERT_TRUE(a && b && c && d);
  const std::size_t root = static_cast<std::size_t>(KinectJoint::HipCenter);
  const Eigen::Matrix3d R0 = truth[root].orientation->toRotationMatrix(), R1 = turned[root].orientation->toRotationMatrix();
  const Eigen::Vector3d local0 = R0.transpose() * ((*a)[spine].position - (*b)[spine].position);
  const Eigen::Vector3d local1 = R1.transpose() * ((*c)[spine].position - (*d)[spine].position);
  EXPECT_LT((local0 - local1).norm(), 1e-9);
  EXPECT_GT((((*a)[spine].position - (*b)[spine].position) - ((*c)[spine].position - (*d)[spine].position)).norm(), 1e-4);
}

TEST(TrackerSkeleton, OccludedAndOutOfViewJointsAreInferredOrNotTracked) {
  const Skeleton truth = trueSkeleton(2.5);
  std::vector<JointVisibility> vis = allVisible(truth);
  using KJ = KinectJoint;
  auto at = [](KJ j) { return static_cast<std::size_t>(j); };
  vis[at(KJ::ElbowLeft)].occluded = true;  // occluded in view
  vis[at(KJ::KneeRight)].in_view = false;   // out of view, parent (HipRight) visible -> Inferred
  vis[at(KJ::AnkleRight)].in_view = false;  // out of view, parent (KneeRight) not visible -> NotTracked
  vis[at(KJ::FootRight)].in_view = false;
  TrackerSkeletonSimulator t(noAcquisition(), 5);
  const auto s = t.observe(truth, vis, 0.9, 0.0);
  ASSERT_TRUE(s);
  EXPECT_EQ((*s)[KJ::ElbowLeft].state, JointState::Inferred);
  EXPECT_EQ((*s)[KJ::KneeRight].state, JointState::Inferred);
  EXPECT_EQ((*s)[KJ::AnkleRight].state, JointState::NotTracked);
  EXPECT_EQ((*s)[KJ::FootRight].state, JointState::NotTracked);
  EXPECT_EQ(s->trackedCount(), 16u);
  EXPECT_EQ((*s)[KJ::HandLeft].state, JointState::Tracked);
  EXPECT_TRUE(s->finite());
  EXPECT_EQ(s->person_id, 3);
  EXPECT_EQ(s->stamp, 12.5);
  EXPECT_EQ(s->frame_id, "camera_optical");
  // Inferred joints carry the larger error (3x).
  const double base = noAcquisition().position_noise * 2.5 / 2.0;
  EXPECT_NEAR(stddev(errors(truth, at(KJ::ElbowLeft), 2000, 1.0, 6, noAcquisition(), vis)), 3 * base, 0.2 * base);
  EXPECT_NEAR(stddev(errors(truth, at(KJ::ElbowRight), 2000, 1.0, 6, noAcquisition(), vis)), base, 0.07 * base);
}

TEST(TrackerSkeleton, NoSkeletonOutOfRangeOccludedOrOutOfView) {
  const SimSkeletonOptions o = noAcquisition();
  auto reported = [&](const Skeleton& truth, double fraction, std::vector<JointVisibility> vis) {
    TrackerSkeletonSimulator t(o, 9);
    int n = 0;
    for (int i = 0; i < 20; ++i) n += t.observe(truth, vis, fraction, i / 30.0) ? 1 : 0;
    return n;
  };
  const Skeleton near = trueSkeleton(3.9), far = trueSkeleton(4.2), close = trueSkeleton(0.7);
  EXPECT_EQ(reported(near, 1.0, allVisible(near)), 20);
  EXPECT_EQ(reported(far, 1.0, allVisible(far)), 0);      // beyond 4 m
  EXPECT_EQ(reported(close, 1.0, allVisible(close)), 0);  // nearer than 0.8 m
  EXPECT_EQ(reported(near, 0.45, allVisible(near)), 20);
  EXPECT_EQ(reported(near, 0.35, allVisible(near)), 0);  // mostly occluded
  std::vector<JointVisibility> half = allVisible(near);
  for (std::size_t j = 0; j < 11; ++j) half[j].in_view = false;  // 9 of 20 joints in view
  EXPECT_EQ(reported(near, 1.0, half), 0);
  half[10].in_view = true;  // 10 of 20
  EXPECT_EQ(reported(near, 1.0, half), 20);
}

TEST(TrackerSkeleton, AcquisitionDelayAfterAppearingAndReappearing) {
  const Skeleton truth = trueSkeleton(2.5), far = trueSkeleton(4.5);
  const SimSkeletonOptions o;  // defaults: 5 frames (Kinect20), 15 frames (Nite15)
  TrackerSkeletonSimulator t(o, 2);
  double stamp = 0;
  for (int i = 0; i < 5; ++i) EXPECT_FALSE(t.observe(truth, allVisible(truth), 1.0, stamp += 0.033)) << i;
  EXPECT_FALSE(t.tracking());
  for (int i = 0; i < 10; ++i) EXPECT_TRUE(t.observe(truth, allVisible(truth), 1.0, stamp += 0.033)) << i;
  EXPECT_TRUE(t.tracking());
  EXPECT_FALSE(t.observe(far, allVisible(far), 1.0, stamp += 0.033));  // lost
  EXPECT_FALSE(t.tracking());
  for (int i = 0; i < 5; ++i) EXPECT_FALSE(t.observe(truth, allVisible(truth), 1.0, stamp += 0.033)) << i;
  EXPECT_TRUE(t.observe(truth, allVisible(truth), 1.0, stamp += 0.033));
  t.reset();
  EXPECT_FALSE(t.observe(truth, allVisible(truth), 1.0, 0.0));  // reset: stamps may restart

  const Skeleton nite = trueSkeleton(2.5, 0.0, kPi, JointSet::Nite15);
  TrackerSkeletonSimulator n(o, 2);
  int first = -1;
  for (int i = 0; i < 30 && first < 0; ++i)
    if (n.observe(nite, allVisible(nite), 1.0, i / 30.0)) first = i;
  EXPECT_EQ(first, 15);
}

TEST(TrackerSkeleton, FacingAwayIsJudgedFromTheTorso) {
  EXPECT_FALSE(facingAway(trueSkeleton(2.5, 0.0, kPi)));
  EXPECT_TRUE(facingAway(trueSkeleton(2.5, 0.0, 0.0)));
  EXPECT_FALSE(facingAway(trueSkeleton(2.5, 0.0, kPi / 2 + 0.2)));  // side on, slightly towards the camera
  EXPECT_TRUE(facingAway(trueSkeleton(2.5, 0.0, kPi / 2 - 0.2)));
  EXPECT_TRUE(facingAway(trueSkeleton(2.5, 0.0, 0.0, JointSet::Nite15)));
  EXPECT_FALSE(facingAway(trueSkeleton(2.5, 0.0, kPi, JointSet::Nite15)));
  // Off-axis: a person at 45 degrees to the left, facing the camera, faces it.
  EXPECT_FALSE(facingAway(trueSkeleton(2.0, 2.0, -3 * kPi / 4)));
  EXPECT_TRUE(facingAway(trueSkeleton(2.0, 2.0, kPi / 4)));
}

TEST(TrackerSkeleton, KinectFlipsLeftAndRightForAPersonFacingAway) {
  SimSkeletonOptions exact = noAcquisition();
  exact.position_noise = 0;
  exact.orientation_noise_deg = 0;
  using KJ = KinectJoint;
  const Skeleton away = trueSkeleton(2.5, 0.0, 0.0), facing = trueSkeleton(2.5, 0.0, kPi);
  std::vector<JointVisibility> vis = allVisible(away);
  vis[static_cast<std::size_t>(KJ::HandRight)].occluded = true;
  {
    TrackerSkeletonSimulator t(exact, 1);
    const auto s = t.observe(away, vis, 1.0, 0.0);
    ASSERT_TRUE(s);
    EXPECT_LT(((*s)[KJ::HandLeft].position - away[KJ::HandRight].position).norm(), 1e-12);
    EXPECT_LT(((*s)[KJ::HandRight].position - away[KJ::HandLeft].position).norm(), 1e-12);
    EXPECT_LT(((*s)[KJ::Head].position - away[KJ::Head].position).norm(), 1e-12);
    EXPECT_EQ((*s)[KJ::HandLeft].state, JointState::Inferred);  // the state travels with the joint
    EXPECT_EQ((*s)[KJ::HandRight].state, JointState::Tracked);
    // Link frames: the right link's, turned 180 degrees about its bone (y kept, x and z negated).
    const Eigen::Matrix3d R = (*s)[KJ::ElbowLeft].orientation->toRotationMatrix();
    const Eigen::Matrix3d T = away[KJ::ElbowRight].orientation->toRotationMatrix();
    EXPECT_LT((R.col(1) - T.col(1)).norm(), 1e-9);
    EXPECT_LT((R.col(0) + T.col(0)).norm(), 1e-9);
    EXPECT_LT((R.col(2) + T.col(2)).norm(), 1e-9);
    // The spine's reported front points at the camera although the person looks away.
    const Eigen::Matrix3d S = (*s)[KJ::Spine].orientation->toRotationMatrix();
    EXPECT_LT(S.col(2).dot((*s)[KJ::Spine].position), 0.0);
    EXPECT_GT(away[KJ::Spine].orientation->toRotationMatrix().col(2).dot(away[KJ::Spine].position), 0.0);
  }
  {
    TrackerSkeletonSimulator t(exact, 1);
    const auto s = t.observe(facing, allVisible(facing), 1.0, 0.0);
    ASSERT_TRUE(s);
    for (std::size_t j = 0; j < s->size(); ++j) {
      EXPECT_LT(((*s)[j].position - facing[j].position).norm(), 1e-12) << j;
      EXPECT_LT((*s)[j].orientation->angularDistance(*facing[j].orientation), 1e-9) << j;
    }
  }
  {
    SimSkeletonOptions off = exact;
    off.flip_facing_away = false;
    TrackerSkeletonSimulator t(off, 1);
    const auto s = t.observe(away, allVisible(away), 1.0, 0.0);
    ASSERT_TRUE(s);
    EXPECT_LT(((*s)[KJ::HandLeft].position - away[KJ::HandLeft].position).norm(), 1e-12);
  }
  {  // With the default noise the flip is still plain: the reported left hand is the true right hand.
    TrackerSkeletonSimulator t(noAcquisition(), 3);
    const auto s = t.observe(away, allVisible(away), 1.0, 0.0);
    ASSERT_TRUE(s);
    const double to_right = ((*s)[KJ::HandLeft].position - away[KJ::HandRight].position).norm();
    const double to_left = ((*s)[KJ::HandLeft].position - away[KJ::HandLeft].position).norm();
    EXPECT_LT(to_right, to_left);
  }
}

TEST(TrackerSkeleton, NiteDoesNotFlip) {
  SimSkeletonOptions exact = noAcquisition();
  exact.position_noise = 0;
  exact.orientation_noise_deg = 0;
  const Skeleton away = trueSkeleton(2.5, 0.0, 0.0, JointSet::Nite15);
  TrackerSkeletonSimulator t(exact, 1);
  const auto s = t.observe(away, allVisible(away), 1.0, 0.0);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->jointSet(), JointSet::Nite15);
  for (std::size_t j = 0; j < s->size(); ++j) EXPECT_LT(((*s)[j].position - away[j].position).norm(), 1e-12) << j;
}

TEST(TrackerSkeleton, NiteNoiseGrowsWhileSomeJointIsNotVisible) {
  const Skeleton truth = trueSkeleton(2.0, 0.0, kPi, JointSet::Nite15);
  const std::size_t torso = static_cast<std::size_t>(NiteJoint::Torso);
  std::vector<JointVisibility> vis = allVisible(truth);
  vis[static_cast<std::size_t>(NiteJoint::LeftFoot)].occluded = true;
  const double base = noAcquisition().position_noise;
  EXPECT_NEAR(stddev(errors(truth, torso, 2000, 1.0, 12)), base, 0.07 * base);
  EXPECT_NEAR(stddev(errors(truth, torso, 2000, 1.0, 12, noAcquisition(), vis)), 2 * base, 0.14 * base);
}

TEST(TrackerSkeleton, FlipTwiceIsTheIdentity) {
  const Skeleton s = trueSkeleton(2.5, 0.3, 1.0);
  const Skeleton back = flipLeftRight(flipLeftRight(s));
  for (std::size_t j = 0; j < s.size(); ++j) {
    EXPECT_LT((back[j].position - s[j].position).norm(), 1e-12);
    EXPECT_LT(back[j].orientation->angularDistance(*s[j].orientation), 1e-9);
  }
}

TEST(TrackerSkeleton, DeterministicBySeed) {
  const Skeleton a = trueSkeleton(2.2, 0.1, 2.5), b = trueSkeleton(3.0, -0.4, 0.3);
  auto run = [&](std::uint64_t seed) {
    TrackerSkeletonSimulator t(SimSkeletonOptions(), seed);
    std::vector<double> out;
    for (int i = 0; i < 40; ++i) {
      const Skeleton& truth = i % 7 == 3 ? b : a;
      const auto s = t.observe(truth, allVisible(truth), i == 20 ? 0.1 : 1.0, i / 30.0);
      out.push_back(s ? 1.0 : 0.0);
      if (s)
        for (const Joint& j : s->joints()) out.insert(out.end(), {j.position.x(), j.position.y(), j.orientation->w()});
    }
    return out;
  };
  const auto r1 = run(42), r2 = run(42), r3 = run(43);
  EXPECT_EQ(r1, r2);
  EXPECT_NE(r1, r3);
  EXPECT_GT(r1.size(), 40u * 2);
}

/// Two people facing the camera: person 1 at 3.5 m, person 2 at 2 m in front of person 1's left side (world -y,
/// image right), and a box (scenery) in front of person 1's right foot.
struct TwoPeople {
  RenderOutput out;
  Skeleton back, front;
  RenderOutput front_alone, box_alone;
};

TwoPeople renderTwoPeople() {
  const BodyShape shape = BodyShape::standard(1.75);
  const Clothing clothes;
  const Pose T = camera();
  TwoPeople r;
  const BodyPose p1 = poseAt(3.5, 0.0, kPi), p2 = poseAt(2.0, -0.25, kPi);
  std::vector<Primitive> prims = bodyPrimitives(shape, clothes, p1, 1);
  const std::vector<Primitive> front = bodyPrimitives(shape, clothes, p2, 2);
  prims.insert(prims.end(), front.begin(), front.end());
  Primitive box;
  box.kind = Primitive::Kind::Box;
  box.box.centre = Eigen::Vector3d(3.0, 0.12, 0.15);  // person 1's right is world +y (facing -x)
  box.box.half = Eigen::Vector3d(0.1, 0.1, 0.15);
  prims.push_back(box);
  render(prims, {}, Light(), K, T, r.out);
  render(front, {}, Light(), K, T, r.front_alone);
  render({box}, {}, Light(), K, T, r.box_alone);
  r.back = toFrame(bodySkeleton(shape, p1, JointSet::Kinect20, 1), T.inverse(), "camera_optical");
  r.front = toFrame(bodySkeleton(shape, p2, JointSet::Kinect20, 2), T.inverse(), "camera_optical");
  return r;
}

/// Pixels of the 5x5 neighbourhood of a joint covered by an image's finite depth.
int covered(const cv::Mat& depth, const Eigen::Vector3d& p) {
  const Eigen::Vector2d px = K.project(p);
  const int u0 = int(std::lround(px.x())), v0 = int(std::lround(px.y()));
  int n = 0;
  for (int v = v0 - 2; v <= v0 + 2; ++v)
    for (int u = u0 - 2; u <= u0 + 2; ++u)
      if (u >= 0 && v >= 0 && u < depth.cols && v < depth.rows && std::isfinite(depth.at<float>(v, u))) ++n;
  return n;
}

TEST(TrackerSkeleton, JointVisibilityOnARenderOfTwoPeopleAndABox) {
  const TwoPeople r = renderTwoPeople();
  const auto front = jointVisibility(r.front, K, r.out.depth, r.out.person, 2);
  int front_in_view = 0;
  for (std::size_t j = 0; j < front.size(); ++j) {
    const Eigen::Vector2d px = K.project(r.front[j].position);  // the ankles and feet are below the image
    EXPECT_EQ(front[j].in_view, K.contains(px.x(), px.y())) << j;
    EXPECT_FALSE(front[j].occluded) << Skeleton::jointName(JointSet::Kinect20, j);  // self-occlusion is not occlusion
    front_in_view += front[j].in_view ? 1 : 0;
  }
  EXPECT_GE(front_in_view, 14);
  const auto back = jointVisibility(r.back, K, r.out.depth, r.out.person, 1);
  int occluded = 0, clear = 0;
  for (std::size_t j = 0; j < back.size(); ++j) {
    EXPECT_TRUE(back[j].in_view) << j;
    const int by_person = covered(r.front_alone.depth, r.back[j].position);
    const int by_box = covered(r.box_alone.depth, r.back[j].position);
    const std::string name = Skeleton::jointName(JointSet::Kinect20, j);
    if (by_person == 25 || by_box == 25) {
      EXPECT_TRUE(back[j].occluded) << name;
      ++occluded;
    } else if (by_person == 0 && by_box == 0) {
      EXPECT_FALSE(back[j].occluded) << name;
      ++clear;
    }
  }
  EXPECT_GE(occluded, 4);  // the scene does what it should
  EXPECT_GE(clear, 4);
  EXPECT_TRUE(back[static_cast<std::size_t>(KinectJoint::AnkleRight)].occluded);  // behind the box
  EXPECT_TRUE(back[static_cast<std::size_t>(KinectJoint::HandLeft)].occluded);  // behind person 2
  EXPECT_FALSE(back[static_cast<std::size_t>(KinectJoint::Head)].occluded);
  EXPECT_FALSE(back[static_cast<std::size_t>(KinectJoint::KneeRight)].occluded);

  // The render's visible fraction and the visibility drive the tracker: person 1 gets Inferred joints.
  double fraction = 0;
  for (const PersonPixels& p : r.out.people)
    if (p.person == 1) fraction = p.visibleFraction();
  ASSERT_GT(fraction, 0.4);
  ASSERT_LT(fraction, 0.9);
  TrackerSkeletonSimulator t(noAcquisition(), 1);
  const auto s = t.observe(r.back, back, fraction, 0.0);
  ASSERT_TRUE(s);
  for (std::size_t j = 0; j < s->size(); ++j)
    EXPECT_EQ((*s)[j].state == JointState::Tracked, !back[j].occluded) << j;
}

TEST(TrackerSkeleton, JointVisibilityOutOfTheImageAndBehindTheCamera) {
  const Pose T = camera();
  const BodyShape shape = BodyShape::standard(1.75);
  // At 1.2 m the camera (1.1 m high, 45 degree vertical field) sees neither the head nor the feet.
  const BodyPose p = poseAt(1.2, 0.0, kPi);
  RenderOutput out;
  render(bodyPrimitives(shape, Clothing(), p, 1), {}, Light(), K, T, out);
  const Skeleton sk = toFrame(bodySkeleton(shape, p, JointSet::Kinect20, 1), T.inverse(), "camera_optical");
  const auto vis = jointVisibility(sk, K, out.depth, out.person, 1);
  for (std::size_t j = 0; j < vis.size(); ++j) {
    const Eigen::Vector2d px = K.project(sk[j].position);
    EXPECT_EQ(vis[j].in_view, K.contains(px.x(), px.y())) << j;
    if (!vis[j].in_view) {
      EXPECT_FALSE(vis[j].occluded);
    }
  }
  EXPECT_FALSE(vis[static_cast<std::size_t>(KinectJoint::FootLeft)].in_view);
  EXPECT_TRUE(vis[static_cast<std::size_t>(KinectJoint::HipCenter)].in_view);
  Skeleton behind = sk;
  for (std::size_t j = 0; j < behind.size(); ++j) behind[j].position.z() = -behind[j].position.z();
  for (const auto& v : jointVisibility(behind, K, out.depth, out.person, 1)) EXPECT_FALSE(v.in_view);
}

void expectOneLineError(const std::function<void()>& f, const std::string& prefix) {
  try {
    f();
    ADD_FAILURE() << "no Error thrown, expected " << prefix;
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(prefix, 0), 0u) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

TEST(TrackerSkeleton, InvalidOptionsAreRejected) {
  const std::vector<std::pair<std::string, std::function<void(SimSkeletonOptions&)>>> bad = {
      {"position_noise", [](SimSkeletonOptions& o) { o.position_noise = -0.01; }},
      {"position_noise", [](SimSkeletonOptions& o) { o.position_noise = NAN; }},
      {"noise_reference_distance", [](SimSkeletonOptions& o) { o.noise_reference_distance = 0; }},
      {"noise_distance_exponent", [](SimSkeletonOptions& o) { o.noise_distance_exponent = INFINITY; }},
      {"extremity_noise_factor", [](SimSkeletonOptions& o) { o.extremity_noise_factor = -1; }},
      {"inferred_noise_factor", [](SimSkeletonOptions& o) { o.inferred_noise_factor = NAN; }},
      {"noise_correlation_time", [](SimSkeletonOptions& o) { o.noise_correlation_time = -0.1; }},
      {"orientation_noise_deg", [](SimSkeletonOptions& o) { o.orientation_noise_deg = 200; }},
      {"bias_noise", [](SimSkeletonOptions& o) { o.bias_noise = -0.01; }},
      {"max_range", [](SimSkeletonOptions& o) { o.max_range = 0.5; }},
      {"min_range", [](SimSkeletonOptions& o) { o.min_range = -1; }},
      {"min_visible_fraction", [](SimSkeletonOptions& o) { o.min_visible_fraction = 1.5; }},
      {"min_in_view_fraction", [](SimSkeletonOptions& o) { o.min_in_view_fraction = -0.1; }},
      {"acquisition_frames", [](SimSkeletonOptions& o) { o.acquisition_frames = -1; }},
      {"nite_acquisition_frames", [](SimSkeletonOptions& o) { o.nite_acquisition_frames = -3; }},
      {"nite_partial_noise_factor", [](SimSkeletonOptions& o) { o.nite_partial_noise_factor = NAN; }},
      {"facing_away_angle_deg", [](SimSkeletonOptions& o) { o.facing_away_angle_deg = 181; }},
      {"visibility_radius_px", [](SimSkeletonOptions& o) { o.visibility_radius_px = -1; }},
      {"occlusion_margin", [](SimSkeletonOptions& o) { o.occlusion_margin = -0.2; }},
  };
  for (const auto& [key, spoil] : bad) {
    SimSkeletonOptions o;
    spoil(o);
    expectOneLineError([&] { TrackerSkeletonSimulator t(o, 1); }, "sim_skeleton: " + key + ": ");
  }
  EXPECT_NO_THROW(SimSkeletonOptions().validate());
}

TEST(TrackerSkeleton, InvalidInputsAreRejected) {
  const Skeleton truth = trueSkeleton(2.5);
  const std::string src = "sim::TrackerSkeletonSimulator: ";
  TrackerSkeletonSimulator t(noAcquisition(), 1);
  expectOneLineError([&] { t.observe(truth, std::vector<JointVisibility>(3), 1.0, 0.0); }, src);
  expectOneLineError([&] { t.observe(truth, allVisible(truth), NAN, 0.0); }, src);
  expectOneLineError([&] { t.observe(truth, allVisible(truth), 1.2, 0.0); }, src);
  expectOneLineError([&] { t.observe(truth, allVisible(truth), 1.0, INFINITY); }, src);
  Skeleton nan = truth;
  nan[KinectJoint::Head].position.x() = NAN;
  expectOneLineError([&] { t.observe(nan, allVisible(nan), 1.0, 0.0); }, src);
  ASSERT_TRUE(t.observe(truth, allVisible(truth), 1.0, 1.0));
  expectOneLineError([&] { t.observe(truth, allVisible(truth), 1.0, 0.5); }, src);  // back in time
  const Skeleton nite = trueSkeleton(2.5, 0, kPi, JointSet::Nite15);
  expectOneLineError([&] { t.observe(nite, allVisible(nite), 1.0, 2.0); }, src);

  const cv::Mat depth(K.height, K.width, CV_32FC1, cv::Scalar(3.0f)), mask(K.height, K.width, CV_16UC1, cv::Scalar(0));
  const std::string vsrc = "sim::jointVisibility: ";
  EXPECT_NO_THROW(jointVisibility(truth, K, depth, mask, 1));
  expectOneLineError([&] { jointVisibility(truth, K, cv::Mat(10, 10, CV_32FC1), mask, 1); }, vsrc);
  expectOneLineError([&] { jointVisibility(truth, K, depth, cv::Mat(K.height, K.width, CV_8UC1), 1); }, vsrc);
  expectOneLineError([&] { jointVisibility(truth, K, depth, mask, 0); }, vsrc);
  expectOneLineError([&] { jointVisibility(nan, K, depth, mask, 1); }, vsrc);
}

TEST(TrackerSkeleton, OptionsAreInTheParameterTable) {
  bool found = false;
  for (const ParameterInfo& p : listParameters())
    if (p.key == "sim_skeleton.max_range") {
      found = true;
      EXPECT_EQ(p.type, "double");
      EXPECT_EQ(std::stod(p.default_value), 4.0);
    }
  EXPECT_TRUE(found);
  Config c;
  setParameter(c, "sim_skeleton.acquisition_frames=7");
  EXPECT_EQ(c.sim_skeleton.acquisition_frames, 7);
}

}  // namespace
}  // namespace rgbd_people::sim
