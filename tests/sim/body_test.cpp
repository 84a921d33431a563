// The articulated body: shape statistics, kinematics, skeletons and primitives.
#include "rgbd_people/core/error.h"
#include "rgbd_people/sim/body.h"
#include "rgbd_people/sim/motion.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>

namespace rgbd_people::sim {
namespace {

/// A varied set of poses: rest, gait phases, running, turning, every action clip at a few times.
std::vector<BodyPose> samplePoses(const BodyShape& shape) {
  std::vector<BodyPose> poses{BodyPose()};
  const Gait walk = Gait::forSpeed(shape, 1.3), run = Gait::forSpeed(shape, 3.2, true);
  for (double t = 0; t < 1.2; t += 0.1) {
    poses.push_back(locomotionPose(shape, walk, t));
    poses.push_back(locomotionPose(shape, run, t));
    poses.push_back(turningPose(shape, t, 1.0));
  }
  std::mt19937 rng(5);
  for (const auto& name : actionNames()) {
    const Clip clip = actionClip(name, rng, shape);
    for (double u = 0; u <= 1.0; u += 0.25) poses.push_back(clip.at(shape, u * clip.duration()));
  }
  BodyPose odd;  // an arbitrary placement
  odd.position = Eigen::Vector2d(3.0, -2.0);
  odd.heading = 2.0;
  odd.pelvis_offset = -0.1;
  odd[BodyJoint::Lumbar] = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  odd[BodyJoint::ShoulderLeft] = Eigen::Quaterniond(Eigen::AngleAxisd(1.2, Eigen::Vector3d(0, 1, 1).normalized()));
  poses.push_back(odd);
  return poses;
}

std::vector<BodyShape> sampleShapes() {
  std::vector<BodyShape> shapes{BodyShape::standard(1.75), BodyShape::standard(1.55, true)};
  std::mt19937 rng(11);
  for (int i = 0; i < 3; ++i) shapes.push_back(BodyShape::sample(rng));
  return shapes;
}

TEST(Body, StandardShapeUsesTheTableRatios) {
  const BodyShape s = BodyShape::standard(1.80);
  EXPECT_NEAR(s.upper_arm, 0.186 * 1.80, 1e-12);
  EXPECT_NEAR(s.thigh, 0.245 * 1.80, 1e-12);
  EXPECT_NEAR(s.shank, 0.246 * 1.80, 1e-12);
  EXPECT_NEAR(s.hipHeight(), 0.530 * 1.80, 1e-12);  // Winter's hip (greater trochanter) height
  const Skeleton sk = skeletonKinect20(s, BodyPose());
  EXPECT_NEAR(sk[KinectJoint::ShoulderLeft].position.z(), 0.818 * 1.80, 1e-9);
  EXPECT_NEAR(sk[KinectJoint::ElbowLeft].position.z(), (0.818 - 0.186) * 1.80, 1e-9);
  EXPECT_NEAR(sk[KinectJoint::AnkleRight].position.z(), 0.039 * 1.80, 1e-9);
  EXPECT_NEAR(sk[KinectJoint::Head].position.z(), 0.935 * 1.80, 1e-9);
  EXPECT_GT(sk[KinectJoint::ShoulderLeft].position.y(), 0);  // left is +y when facing +x
  EXPECT_LT(sk[KinectJoint::HipRight].position.y(), 0);
  EXPECT_NO_THROW(s.validate());
}

TEST(Body, RestPoseStandsOnTheFloorAndIsAsTallAsItsStature) {
  for (const BodyShape& s : sampleShapes()) {
    const auto prims = bodyPrimitives(s, Clothing(), BodyPose(), 1);
    ASSERT_EQ(prims.size(), kBodyPrimitiveCount);
    double top = -1e9;
    for (const Primitive& p : prims) {
      EXPECT_EQ(p.person, 1);
      EXPECT_NE(p.part, BodyPart::None);
      if (p.kind == Primitive::Kind::Ellipsoid)
        top = std::max(top, p.ellipsoid.centre.z() + (p.ellipsoid.rotation * p.ellipsoid.radii.asDiagonal()).row(2).cwiseAbs().sum());
    }
    EXPECT_NEAR(top, s.height, 0.012) << "stature " << s.height;
    const auto soles = soleHeights(s, BodyPose());
    EXPECT_NEAR(soles[0], 0.0, 1e-9);
    EXPECT_NEAR(soles[1], 0.0, 1e-9);
  }
}

TEST(Body, JointsLieInsideTheBody) {
  for (const BodyShape& s : sampleShapes()) {
    for (const BodyPose& pose : samplePoses(s)) {
      const auto prims = bodyPrimitives(s, Clothing(), pose, 3);
      for (JointSet set : {JointSet::Kinect20, JointSet::Nite15}) {
        const Skeleton sk = bodySkeleton(s, pose, set);
        for (std::size_t j = 0; j < sk.size(); ++j) {
          double best = std::numeric_limits<double>::infinity();
          for (const Primitive& p : prims) best = std::min(best, distanceToPrimitive(p, sk[j].position));
          EXPECT_LE(best, 0.02) << Skeleton::jointName(set, j) << " of a " << s.height << " m body";
        }
      }
    }
  }
}

TEST(Body, DistanceToPrimitiveIsZeroInsideAndExactOutside) {
  Primitive cap;
  cap.capsule.a = {0, 0, 0};
  cap.capsule.b = {0, 0, 1};
  cap.capsule.radius = 0.1;
  EXPECT_EQ(distanceToPrimitive(cap, {0.05, 0, 0.5}), 0.0);
  EXPECT_NEAR(distanceToPrimitive(cap, {0.3, 0, 0.5}), 0.2, 1e-12);
  EXPECT_NEAR(distanceToPrimitive(cap, {0, 0, 1.5}), 0.4, 1e-12);
  Primitive box;
  box.kind = Primitive::Kind::Box;
  box.box.half = {1, 2, 3};
  EXPECT_EQ(distanceToPrimitive(box, {0.9, 1.9, 2.9}), 0.0);
  EXPECT_NEAR(distanceToPrimitive(box, {2, 0, 0}), 1.0, 1e-12);
  Primitive ell;
  ell.kind = Primitive::Kind::Ellipsoid;
  ell.ellipsoid.radii = {0.1, 0.2, 0.3};
  EXPECT_EQ(distanceToPrimitive(ell, {0, 0, 0.29}), 0.0);
  EXPECT_NEAR(distanceToPrimitive(ell, {0, 0, 0.5}), 0.2, 1e-12);
}

TEST(Body, BoneLengthsAreTheShapesInEveryPose) {
  for (const BodyShape& s : sampleShapes()) {
    for (const BodyPose& pose : samplePoses(s)) {
      for (JointSet set : {JointSet::Kinect20, JointSet::Nite15}) {
        const Skeleton sk = bodySkeleton(s, pose, set);
        const auto& bones = Skeleton::bones(set);
        int rigid = 0;
        for (std::size_t b = 0; b < bones.size(); ++b) {
          const double want = s.boneLength(set, b);
          if (want < 0) continue;
          ++rigid;
          const double got = (sk[bones[b].first].position - sk[bones[b].second].position).norm();
          EXPECT_NEAR(got, want, 1e-9) << toString(set) << " bone " << b;
        }
        EXPECT_EQ(rigid, set == JointSet::Kinect20 ? 19 : 8);
      }
    }
  }
}

TEST(Body, LinkOrientationsHaveYAlongTheBone) {
  const BodyShape s = BodyShape::standard();
  for (const BodyPose& pose : samplePoses(s)) {
    const Skeleton sk = skeletonKinect20(s, pose);
    EXPECT_EQ(sk.frame_id, "world");
    for (const auto& [parent, child] : Skeleton::bones(JointSet::Kinect20)) {
      ASSERT_TRUE(sk[child].orientation.has_value());
      const Eigen::Quaterniond& q = *sk[child].orientation;
      EXPECT_NEAR(q.norm(), 1.0, 1e-9);
      const Eigen::Vector3d bone = (sk[child].position - sk[parent].position).normalized();
      EXPECT_GT((q * Eigen::Vector3d::UnitY()).dot(bone), 1 - 1e-9) << Skeleton::jointName(JointSet::Kinect20, child);
      EXPECT_NEAR(q.toRotationMatrix().determinant(), 1.0, 1e-9);
    }
  }
  // Rest pose: the upper arm's z axis faces forward (+x for heading 0), its y points down.
  const Skeleton rest = skeletonKinect20(s, BodyPose());
  const Eigen::Matrix3d m = rest[KinectJoint::ElbowLeft].orientation->toRotationMatrix();
  EXPECT_NEAR(m(2, 1), -1.0, 1e-9);
  EXPECT_NEAR(m(0, 2), 1.0, 1e-9);
  const Eigen::Matrix3d hc = rest[KinectJoint::HipCenter].orientation->toRotationMatrix();
  EXPECT_NEAR(hc(2, 1), 1.0, 1e-9);  // hip centre: y up
}

TEST(Body, KinectToNiteConversionEqualsTheNiteSkeleton) {
  for (const BodyShape& s : sampleShapes()) {
    for (const BodyPose& pose : samplePoses(s)) {
      const Skeleton converted = skeletonKinect20(s, pose).toJointSet(JointSet::Nite15);
      const Skeleton nite = skeletonNite15(s, pose);
      ASSERT_EQ(nite.size(), 15u);
      for (std::size_t j = 0; j < 15; ++j) {
        EXPECT_LT((converted[j].position - nite[j].position).norm(), 1e-12) << j;
        ASSERT_TRUE(nite[j].orientation && converted[j].orientation);
        EXPECT_GT(std::abs(converted[j].orientation->dot(*nite[j].orientation)), 1 - 1e-12) << j;
        EXPECT_EQ(nite[j].state, JointState::Tracked);
      }
    }
  }
}

TEST(Body, SamplingIsDeterministicBySeed) {
  std::mt19937 a(42), b(42), c(43);
  const BodyShape sa = BodyShape::sample(a), sb = BodyShape::sample(b), sc = BodyShape::sample(c);
  EXPECT_EQ(sa.height, sb.height);
  EXPECT_EQ(sa.chest_width, sb.chest_width);
  EXPECT_EQ(sa.upper_arm, sb.upper_arm);
  EXPECT_NE(sa.height, sc.height);
  const Clothing ca = Clothing::sample(a), cb = Clothing::sample(b);
  EXPECT_EQ(ca.upper.bgr, cb.upper.bgr);
  EXPECT_EQ(ca.lower.bgr, cb.lower.bgr);
  EXPECT_EQ(ca.hair_style, cb.hair_style);
}

TEST(Body, ShapeSpreadIsRealistic) {
  std::mt19937 rng(2024);
  const int n = 1000;
  double sum = 0, sum2 = 0, chest_sum = 0, chest_sum2 = 0;
  int shoulders_wider = 0, female = 0;
  for (int i = 0; i < n; ++i) {
    const BodyShape s = BodyShape::sample(rng);
    ASSERT_NO_THROW(s.validate());
    ASSERT_GE(s.height, 1.5);
    ASSERT_LE(s.height, 2.0);
    sum += s.height;
    sum2 += s.height * s.height;
    const double cw = s.chest_width / s.height;
    chest_sum += cw;
    chest_sum2 += cw * cw;
    shoulders_wider += s.shoulder_width > s.hip_width;
    female += s.female;
    // Leg and trunk still stack up to the shoulder height 0.818 H.
    EXPECT_NEAR(skeletonKinect20(s, BodyPose())[KinectJoint::ShoulderCenter].position.z(), 0.818 * s.height, 1e-9);
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 1.69, 0.03);   // men 1.757, women 1.629
  EXPECT_GT(sd, 0.07);
  EXPECT_LT(sd, 0.11);
  EXPECT_GT(shoulders_wider, 0.9 * n);
  EXPECT_NEAR(female, n / 2, 60);
  const double cmean = chest_sum / n, csd = std::sqrt(chest_sum2 / n - cmean * cmean);
  EXPECT_GT(csd / cmean, 0.06);  // body mass makes people differ
  EXPECT_LT(csd / cmean, 0.2);
}

TEST(Body, SilhouetteHasShouldersWiderThanTheWaist) {
  const BodyShape s = BodyShape::standard();
  const auto prims = bodyPrimitives(s, Clothing(), BodyPose(), 1);
  // Outer breadth at shoulder height (upper arms) and at the waist (abdomen ellipsoid).
  double shoulder = 0, waist = 0;
  for (const Primitive& p : prims) {
    if (p.part == BodyPart::UpperArmLeft) shoulder = p.capsule.a.y() + p.capsule.radius;
    if (p.part == BodyPart::Torso && p.kind == Primitive::Kind::Ellipsoid && p.ellipsoid.centre.z() < 0.7 * s.height)
      waist = p.ellipsoid.radii.y();
  }
  EXPECT_NEAR(2 * shoulder, s.shoulder_width, 1e-9);
  EXPECT_GT(shoulder, 1.4 * waist);
}

TEST(Body, MaterialsFollowTheClothing) {
  std::mt19937 rng(3);
  Clothing c = Clothing::sample(rng);
  c.long_sleeves = false;
  c.upper.bgr = {1, 2, 3};
  c.lower.bgr = {4, 5, 6};
  c.skin.bgr = {7, 8, 9};
  const auto prims = bodyPrimitives(BodyShape::standard(), c, BodyPose(), 2);
  for (const Primitive& p : prims) {
    if (p.part == BodyPart::Torso || p.part == BodyPart::UpperArmLeft) {
      EXPECT_EQ(p.material.bgr, c.upper.bgr);
    }
    if (p.part == BodyPart::Pelvis || p.part == BodyPart::ThighRight) {
      EXPECT_EQ(p.material.bgr, c.lower.bgr);
    }
    if (p.part == BodyPart::ForearmLeft || p.part == BodyPart::HandRight || p.part == BodyPart::Neck) {
      EXPECT_EQ(p.material.bgr, c.skin.bgr);
    }
  }
}

TEST(Body, BadShapesAreRejected) {
  BodyShape s = BodyShape::standard();
  s.thigh = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(s.validate(), Error);
  s = BodyShape::standard(3.0);
  EXPECT_THROW(s.validate(), Error);
  std::mt19937 rng(1);
  EXPECT_THROW(BodyShape::sample(rng, 2.0, 1.5), Error);
}

TEST(Body, BadPosesAreRejected) {
  const BodyShape s = BodyShape::standard();
  BodyPose p;
  p.heading = std::numeric_limits<double>::infinity();
  EXPECT_THROW(bodyPrimitives(s, Clothing(), p, 1), Error);
  p = BodyPose();
  p[BodyJoint::KneeLeft].coeffs().setZero();
  EXPECT_THROW(skeletonKinect20(s, p), Error);
  p = BodyPose();
  p[BodyJoint::Neck].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(forwardKinematics(s, p), Error);
  p = BodyPose();
  p[BodyJoint::Neck] = Eigen::Quaterniond(2, 0, 0, 0);  // not unit: normalised, accepted
  EXPECT_NO_THROW(forwardKinematics(s, p));
}

// Speed of a body pose + primitives: bench/bench_render.cpp (BM_GaitPoseAndBodyPrimitives).

}  // namespace
}  // namespace rgbd_people::sim
