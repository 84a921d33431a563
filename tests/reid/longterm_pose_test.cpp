// Long-term re-identification: body segmentation from the skeleton and the transformation to the
// standard pose (thesis 4.2.3, eqs. 4.9-4.10) on generated bodies.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <vector>

#include "longterm_fixture.h"
#include "rgbd_people/core/error.h"

namespace rgbd_people::reid {
namespace {

using sim::BodyPart;
using test::BodyView;

// Coarse part of a true label: head (head, neck), torso (torso, pelvis), else the limb part itself.
int group(BodyPart p) {
  switch (p) {
    case BodyPart::Head: case BodyPart::Neck: return 1;
    case BodyPart::Torso: case BodyPart::Pelvis: return 2;
    default: return 10 + static_cast<int>(p);
  }
}
// The same grouping for a Kinect20 link.
int group(const BodyLink& l) {
  using K = KinectJoint;
  if (l.torso) return 2;
  switch (static_cast<K>(l.child)) {
    case K::Head: return 1;
    case K::ElbowLeft: return group(BodyPart::UpperArmLeft);
    case K::WristLeft: return group(BodyPart::ForearmLeft);
    case K::HandLeft: return group(BodyPart::HandLeft);
    case K::ElbowRight: return group(BodyPart::UpperArmRight);
    case K::WristRight: return group(BodyPart::ForearmRight);
    case K::HandRight: return group(BodyPart::HandRight);
    case K::KneeLeft: return group(BodyPart::ThighLeft);
    case K::AnkleLeft: return group(BodyPart::ShinLeft);
    case K::FootLeft: return group(BodyPart::FootLeft);
    case K::KneeRight: return group(BodyPart::ThighRight);
    case K::AnkleRight: return group(BodyPart::ShinRight);
    case K::FootRight: return group(BodyPart::FootRight);
    default: return -1;
  }
}

double agreement(const BodyView& v, const std::vector<int>& labels) {
  const auto& links = bodyLinks(JointSet::Kinect20);
  std::size_t right = 0, total = 0;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (v.parts[i] == BodyPart::None) continue;
    ++total;
    if (labels[i] >= 0 && group(links[static_cast<std::size_t>(labels[i])]) == group(v.parts[i])) ++right;
  }
  return total ? double(right) / double(total) : 0.0;
}

TEST(LongTermLinks, TwoFictitiousHipToShoulderLinksAfterTheBones) {
  for (JointSet set : {JointSet::Kinect20, JointSet::Nite15}) {
    const auto& links = bodyLinks(set);
    ASSERT_EQ(links.size(), Skeleton::bones(set).size() + 2);
    const auto& l = links[links.size() - 2];
    const auto& r = links.back();
    EXPECT_TRUE(l.fictitious && r.fictitious && l.torso && r.torso);
    EXPECT_EQ(Skeleton::jointName(set, static_cast<std::size_t>(l.parent)).find("Hip") != std::string::npos, true);
    EXPECT_EQ(Skeleton::jointName(set, static_cast<std::size_t>(l.child)).find("Shoulder") != std::string::npos, true);
    EXPECT_NE(Skeleton::jointName(set, static_cast<std::size_t>(r.child)).find("Right"), std::string::npos);
    int torso = 0;
    for (const auto& x : links) torso += x.torso ? 1 : 0;
    EXPECT_EQ(torso, set == JointSet::Kinect20 ? 8 : 7);
  }
  EXPECT_EQ(rootJoint(JointSet::Kinect20), static_cast<int>(KinectJoint::HipCenter));
  EXPECT_EQ(rootJoint(JointSet::Nite15), static_cast<int>(NiteJoint::Torso));
  EXPECT_DOUBLE_EQ(pointSegmentDistance({0, 1, 0}, {0, 0, 0}, {2, 0, 0}), 1.0);
  EXPECT_DOUBLE_EQ(pointSegmentDistance({3, 0, 0}, {0, 0, 0}, {2, 0, 0}), 1.0);
  EXPECT_DOUBLE_EQ(pointSegmentDistance({0, 0, 2}, {0, 0, 0}, {0, 0, 0}), 2.0);
}

TEST(LongTermSegmentation, AgreesWithTheTruePartLabels) {
  const LongTermReidOptions o;
  const sim::BodyShape shape = sim::BodyShape::standard(1.75);
  double worst = 1.0;
  for (double heading : {test::kPi, test::kPi + 0.6}) {
    for (const auto& angles : {test::standardAngles(o), test::bentAngles(0.0), test::bentAngles(1.5)}) {
      const BodyView v = test::renderBody(shape, test::placed(angles, 2.6, 0.0, heading));
      ASSERT_GT(v.points.size(), 2000u);
      const std::vector<int> labels = segmentBody(v.points, v.skeleton, o);
      ASSERT_EQ(labels.size(), v.points.size());
      const double a = agreement(v, labels);
      std::cout << "segmentation agreement (heading " << heading << "): " << a << "\n";
      worst = std::min(worst, a);
    }
  }
  // Measured: 0.89-0.92 (the misses are near the joints, where two parts meet).
  EXPECT_GT(worst, 0.85);
}

TEST(LongTermSegmentation, FictitiousLinksTakeTheTorsoSides) {
  const LongTermReidOptions o;
  const sim::BodyShape shape = sim::BodyShape::standard(1.75);
  const BodyView v = test::renderBody(shape, test::placed(test::standardAngles(o), 2.6, 0.0, test::kPi));
  const std::vector<int> labels = segmentBody(v.points, v.skeleton, o);
  const auto& links = bodyLinks(JointSet::Kinect20);
  std::size_t fictitious = 0;
  for (int l : labels) fictitious += (l >= 0 && links[static_cast<std::size_t>(l)].fictitious) ? 1 : 0;
  EXPECT_GT(fictitious, v.points.size() / 20);
}

TEST(LongTermSegmentation, UntrackedLinksAndFarPointsAndBadInput) {
  LongTermReidOptions o;
  const sim::BodyShape shape = sim::BodyShape::standard(1.75);
  BodyView v = test::renderBody(shape, test::placed(test::bentAngles(), 2.6, 0.0, test::kPi));
  v.skeleton[KinectJoint::HandLeft].state = JointState::NotTracked;
  Cloud pts = v.points;
  pts.push_back(Eigen::Vector3f(0, 0, 100));                       // far away
  pts.push_back(Eigen::Vector3f(std::nanf(""), 0, 2));              // not finite
  const auto labels = segmentBody(pts, v.skeleton, o);
  EXPECT_EQ(labels[labels.size() - 2], -1);
  EXPECT_EQ(labels.back(), -1);
  const int hand_link = 6;  // WristLeft-HandLeft
  ASSERT_EQ(bodyLinks(JointSet::Kinect20)[hand_link].child, static_cast<int>(KinectJoint::HandLeft));
  EXPECT_EQ(std::count(labels.begin(), labels.end(), hand_link), 0);
  Skeleton bad = v.skeleton;
  bad[KinectJoint::HipCenter].position.x() = std::nan("");
  EXPECT_THROW(segmentBody(pts, bad, o), Error);
  Skeleton none = v.skeleton;
  for (std::size_t j = 0; j < none.size(); ++j) none[j].state = JointState::NotTracked;
  EXPECT_THROW(segmentBody(pts, none, o), Error);
}

TEST(LongTermStandardPose, OrientationsFromBonesMatchTheSimulatorsAtRest) {
  // The simulator's link frames follow the trackers' convention; at rest (and for the torso, in
  // any pose without trunk bending) the frames computed from the joints are the same.
  LongTermReidOptions o;
  o.orientations = LinkOrientations::Bones;
  const sim::BodyShape shape = sim::BodyShape::standard(1.75);
  sim::JointAngles straight;  // the rest pose (JointAngles' defaults turn the arms out and bend the elbows)
  straight.arm_left = {0, 0, 0, 0, 0};
  straight.arm_right = {0, 0, 0, 0, 0};
  const sim::BodyPose pose = test::placed(straight, 1.0, 2.0, 0.7);
  const Skeleton truth = sim::bodySkeleton(shape, pose, JointSet::Kinect20);
  const Skeleton computed = withLinkOrientations(truth, o);
  for (std::size_t j = 0; j < truth.size(); ++j) {
    const auto name = Skeleton::jointName(JointSet::Kinect20, j);
    if (name.find("Hip") == 0 || name.find("Shoulder") == 0 || name.find("Spine") == 0 || name == "Head") {
      // torso/head links: same bone direction
      const Eigen::Vector3d yt = truth[j].orientation->toRotationMatrix().col(1);
      const Eigen::Vector3d yc = computed[j].orientation->toRotationMatrix().col(1);
      if (name != "HipLeft" && name != "HipRight") {
        EXPECT_GT(yt.dot(yc), 0.999) << name;
      }
      continue;
    }
    EXPECT_LT(truth[j].orientation->angularDistance(*computed[j].orientation), 1e-6) << name;
  }
  // Standard orientations reproduce the simulator's rest frames in the root's frame.
  const auto qs = standardLinkOrientations(JointSet::Kinect20, [] {
    LongTermReidOptions z;
    z.arm_abduction_deg = 0;
    return z;
  }());
  const Eigen::Quaterniond root = *truth[KinectJoint::HipCenter].orientation;
  for (KinectJoint j : {KinectJoint::ElbowLeft, KinectJoint::WristRight, KinectJoint::KneeLeft, KinectJoint::AnkleRight}) {
    const Eigen::Quaterniond rel = root.conjugate() * *truth[j].orientation;
    EXPECT_LT(rel.angularDistance(qs[static_cast<std::size_t>(j)]), 1e-6) << static_cast<int>(j);
  }
  const Eigen::Quaterniond foot = root.conjugate() * *truth[KinectJoint::FootLeft].orientation;
  EXPECT_LT(foot.angularDistance(qs[static_cast<std::size_t>(KinectJoint::FootLeft)]), 0.01);
}

TEST(LongTermStandardPose, LengthsFromTheReferenceFrame) {
  const LongTermReidOptions o;
  const sim::BodyShape shape = sim::BodyShape::standard(1.8);
  const Skeleton ref = sim::bodySkeleton(shape, test::placed(test::bentAngles(), 0, 0, 0.3), JointSet::Kinect20);
  const StandardPose sp = StandardPose::fromSkeleton(ref, o);
  ASSERT_EQ(sp.joints.size(), 20u);
  EXPECT_LT(sp.joints[0].norm(), 1e-12);
  for (const auto& [a, b] : Skeleton::bones(JointSet::Kinect20)) {
    const double want = (ref[static_cast<std::size_t>(b)].position - ref[static_cast<std::size_t>(a)].position).norm();
    const double got = (sp.joints[static_cast<std::size_t>(b)] - sp.joints[static_cast<std::size_t>(a)]).norm();
    EXPECT_NEAR(got, want, 1e-9);
  }
  // frontal rest pose: head above the root, left joints at +x, feet below, hands below the shoulders
  using K = KinectJoint;
  auto at = [&](K j) { return sp.joints[static_cast<std::size_t>(j)]; };
  EXPECT_GT(at(K::Head).y(), 0.5);
  EXPECT_GT(at(K::ShoulderLeft).x(), 0.1);
  EXPECT_LT(at(K::ShoulderRight).x(), -0.1);
  EXPECT_LT(at(K::FootLeft).y(), -0.8);
  EXPECT_GT(at(K::FootLeft).z(), at(K::AnkleLeft).z());
  EXPECT_LT(at(K::HandLeft).y(), at(K::ShoulderLeft).y() - 0.5);
  EXPECT_GT(at(K::HandLeft).x(), at(K::ShoulderLeft).x());  // arms turned out
  Skeleton bad = ref;
  bad[K::ElbowLeft].position = bad[K::ShoulderLeft].position;
  EXPECT_THROW(StandardPose::fromSkeleton(bad, o), Error);
}

// Warps a posed body to the standard pose and measures each point's distance to the surface of the
// same body generated in the standard pose (placed with its root on the standard frame).
struct WarpError {
  double median = 0, p90 = 0, within_1cm = 0;
};
WarpError warpError(const Cloud& standard_frame, const sim::BodyShape& shape, const LongTermReidOptions& o) {
  const sim::BodyPose rest = test::placed(test::standardAngles(o), 0, 0, 0);
  const auto body = sim::bodyPrimitives(shape, sim::Clothing(), rest, 1);
  const Skeleton sk = sim::bodySkeleton(shape, rest, JointSet::Kinect20);
  const Eigen::Quaterniond q = *sk[KinectJoint::HipCenter].orientation;
  const Eigen::Vector3d h = sk[KinectJoint::HipCenter].position;
  std::vector<double> d;
  for (const auto& p : standard_frame) d.push_back(test::distanceToBody(body, h + q * p.cast<double>()));
  std::sort(d.begin(), d.end());
  WarpError e;
  e.median = d[d.size() / 2];
  e.p90 = d[d.size() * 9 / 10];
  e.within_1cm = double(std::lower_bound(d.begin(), d.end(), 0.01) - d.begin()) / double(d.size());
  return e;
}

TEST(LongTermStandardPose, WarpedBodyReproducesItsRestPoseCloud) {
  const LongTermReidOptions o;
  const sim::BodyShape shape = sim::BodyShape::standard(1.75);
  const BodyView ref_view = test::renderBody(shape, test::placed(test::standardAngles(o), 2.5, 0.0, test::kPi));
  const StandardPose sp = StandardPose::fromSkeleton(ref_view.skeleton, o);
  for (double phase : {0.0, 2.0}) {
    const BodyView v = test::renderBody(shape, test::placed(test::bentAngles(phase), 2.5, 0.3, test::kPi + 0.4));
    const auto labels = segmentBody(v.points, v.skeleton, o);
    const Cloud warped = toStandardPose(v.points, labels, v.skeleton, sp, o);
    ASSERT_GT(warped.size(), v.points.size() * 9 / 10);
    const WarpError e = warpError(warped, shape, o);
    const WarpError rigid = warpError(toRootFrame(v.points, v.skeleton, o), shape, o);
    std::cout << "warp: median " << e.median << " m, p90 " << e.p90 << " m, within 1 cm " << e.within_1cm
              << "; rigid only: median " << rigid.median << " p90 " << rigid.p90 << " within 1 cm " << rigid.within_1cm
              << "\n";
    // Measured: median 0 (on the surface), p90 < 1 cm; the rigid alignment alone leaves the limbs off.
    EXPECT_LT(e.median, 0.002);
    EXPECT_LT(e.p90, 0.02);
    EXPECT_GT(e.within_1cm, 0.85);
    EXPECT_LT(rigid.within_1cm, e.within_1cm - 0.15);
    EXPECT_GT(rigid.p90, 3 * e.p90);
  }
}

TEST(LongTermStandardPose, TrackerAndBoneOrientationsGiveTheSameWarpUpToTwist) {
  LongTermReidOptions tracker, bones;
  bones.orientations = LinkOrientations::Bones;
  const sim::BodyShape shape = sim::BodyShape::standard(1.7);
  const BodyView v = test::renderBody(shape, test::placed(test::bentAngles(1.0), 2.5, 0.0, test::kPi));
  const auto labels = segmentBody(v.points, v.skeleton, tracker);
  const StandardPose sp = StandardPose::fromSkeleton(v.skeleton, tracker);
  const WarpError a = warpError(toStandardPose(v.points, labels, v.skeleton, sp, tracker), shape, tracker);
  const WarpError b = warpError(toStandardPose(v.points, labels, v.skeleton, sp, bones), shape, bones);
  std::cout << "warp p90: tracker orientations " << a.p90 << " m, bone orientations " << b.p90 << " m\n";
  EXPECT_LT(b.p90, 0.03);
  EXPECT_LT(std::abs(a.within_1cm - b.within_1cm), 0.1);
}

TEST(LongTermStandardPose, RejectsMismatchedInput) {
  const LongTermReidOptions o;
  const sim::BodyShape shape = sim::BodyShape::standard(1.75);
  const BodyView v = test::renderBody(shape, test::placed(test::bentAngles(), 2.5, 0.0, test::kPi));
  const StandardPose sp = StandardPose::fromSkeleton(v.skeleton, o);
  std::vector<int> labels(v.points.size() - 1, 0);
  EXPECT_THROW(toStandardPose(v.points, labels, v.skeleton, sp, o), Error);
  labels.assign(v.points.size(), 99);
  EXPECT_THROW(toStandardPose(v.points, labels, v.skeleton, sp, o), Error);
  const Skeleton nite = v.skeleton.toJointSet(JointSet::Nite15);
  labels.assign(v.points.size(), 0);
  EXPECT_THROW(toStandardPose(v.points, labels, nite, sp, o), Error);
  // Nite15 works the same way on its own standard pose
  const auto nl = segmentBody(v.points, nite, o);
  const StandardPose nsp = StandardPose::fromSkeleton(nite, o);
  EXPECT_GT(toStandardPose(v.points, nl, nite, nsp, o).size(), v.points.size() * 9 / 10);
}

TEST(LongTermOptions, DefaultsValidateAndBadValuesThrow) {
  LongTermReidOptions o;
  EXPECT_NO_THROW(o.validate());
  o.orientations = static_cast<LinkOrientations>(99);
  EXPECT_THROW(o.validate(), Error);
  o = LongTermReidOptions();
  o.grid_cell_m = std::nan("");
  EXPECT_THROW(o.validate(), Error);
  o = LongTermReidOptions();
  o.icp_max_iterations = -1;
  EXPECT_THROW(o.validate(), Error);
}

}  // namespace
}  // namespace rgbd_people::reid
