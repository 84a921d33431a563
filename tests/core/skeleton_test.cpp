// Core Skeleton: joint names, the bone tree, symmetric pairs, mirroring, joint-set conversion.
#include "rgbd_people/core/skeleton.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>

namespace rgbd_people {
namespace {

using K = KinectJoint;
using N = NiteJoint;

const JointSet kSets[] = {JointSet::Kinect20, JointSet::Nite15};

bool hasSide(const std::string& name, const char* side) { return name.find(side) != std::string::npos; }
std::string swapSide(std::string name) {
  const auto l = name.find("Left"), r = name.find("Right");
  if (l != std::string::npos) return name.replace(l, 4, "Right");
  if (r != std::string::npos) return name.replace(r, 5, "Left");
  return name;
}

TEST(Skeleton, SizesAndNames) {
  EXPECT_EQ(Skeleton::jointCount(JointSet::Kinect20), 20u);
  EXPECT_EQ(Skeleton::jointCount(JointSet::Nite15), 15u);
  EXPECT_EQ(static_cast<std::size_t>(K::Count), 20u);
  EXPECT_EQ(static_cast<std::size_t>(N::Count), 15u);
  for (JointSet set : kSets) {
    Skeleton s(set);
    EXPECT_EQ(s.jointSet(), set);
    EXPECT_EQ(s.size(), Skeleton::jointCount(set));
    std::set<std::string> names;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const std::string& n = Skeleton::jointName(set, i);
      EXPECT_FALSE(n.empty());
      names.insert(n);
      EXPECT_EQ(Skeleton::jointIndex(set, n), static_cast<int>(i)) << n;
    }
    EXPECT_EQ(names.size(), s.size());  // unique
    EXPECT_EQ(Skeleton::jointIndex(set, "Tail"), -1);
    EXPECT_THROW(Skeleton::jointName(set, s.size()), std::out_of_range);
  }
  EXPECT_EQ(Skeleton::jointName(JointSet::Kinect20, static_cast<std::size_t>(K::HipCenter)), "HipCenter");
  EXPECT_EQ(Skeleton::jointName(JointSet::Kinect20, static_cast<std::size_t>(K::Head)), "Head");
  EXPECT_EQ(Skeleton::jointName(JointSet::Kinect20, static_cast<std::size_t>(K::FootRight)), "FootRight");
  EXPECT_EQ(Skeleton::jointName(JointSet::Nite15, static_cast<std::size_t>(N::Torso)), "Torso");
  EXPECT_EQ(Skeleton::jointName(JointSet::Nite15, static_cast<std::size_t>(N::RightFoot)), "RightFoot");
  EXPECT_STREQ(toString(JointSet::Kinect20), "kinect20");
  EXPECT_STREQ(toString(JointState::Inferred), "inferred");
}

TEST(Skeleton, NamedAccessChecksTheJointSet) {
  Skeleton k(JointSet::Kinect20), n(JointSet::Nite15);
  k[K::Head].position = {1, 2, 3};
  EXPECT_EQ(k[3].position, Eigen::Vector3d(1, 2, 3));
  n[N::Torso].state = JointState::Tracked;
  EXPECT_EQ(n[2].state, JointState::Tracked);
  EXPECT_THROW(k[N::Head], std::logic_error);
  EXPECT_THROW(n[K::Head], std::logic_error);
  EXPECT_THROW(n[15], std::out_of_range);
  const Skeleton& ck = k;
  EXPECT_THROW(ck[N::Torso], std::logic_error);
}

TEST(Skeleton, TrackedCountAndFinite) {
  Skeleton s;
  EXPECT_EQ(s.jointSet(), JointSet::Kinect20);
  EXPECT_EQ(s.trackedCount(), 0u);
  EXPECT_TRUE(s.finite());
  s[K::Head].state = JointState::Tracked;
  s[K::Spine].state = JointState::Inferred;
  EXPECT_EQ(s.trackedCount(), 1u);
  s[K::Spine].position.y() = std::nan("");
  EXPECT_FALSE(s.finite());
  s[K::Spine].position.y() = INFINITY;
  EXPECT_FALSE(s.finite());
}

TEST(Skeleton, BonesFormATreeRootedAtTheHips) {
  for (JointSet set : kSets) {
    SCOPED_TRACE(toString(set));
    const int n = static_cast<int>(Skeleton::jointCount(set));
    const int root = set == JointSet::Kinect20 ? static_cast<int>(K::HipCenter) : static_cast<int>(N::Torso);
    const auto& bones = Skeleton::bones(set);
    ASSERT_EQ(static_cast<int>(bones.size()), n - 1);  // a tree on n nodes has n - 1 edges
    std::vector<int> parent(n, -2);
    for (const auto& [p, c] : bones) {
      ASSERT_GE(p, 0);
      ASSERT_LT(p, n);
      ASSERT_GE(c, 0);
      ASSERT_LT(c, n);
      EXPECT_NE(c, root);
      EXPECT_EQ(parent[c], -2) << "joint " << c << " has two parents";
      parent[c] = p;
    }
    // every joint reaches the root without a cycle
    for (int j = 0; j < n; ++j) {
      int at = j, steps = 0;
      while (at != root && steps <= n) {
        ASSERT_GE(parent[at], 0) << Skeleton::jointName(set, j) << " is not connected";
        at = parent[at];
        ++steps;
      }
      EXPECT_EQ(at, root) << Skeleton::jointName(set, j);
    }
    // bones keep to one side: no left-right bone
    for (const auto& [p, c] : bones) {
      const std::string a = Skeleton::jointName(set, p), b = Skeleton::jointName(set, c);
      EXPECT_FALSE((hasSide(a, "Left") && hasSide(b, "Right")) || (hasSide(a, "Right") && hasSide(b, "Left")))
          << a << "-" << b;
    }
    // the bone set is mirror-symmetric
    std::set<std::pair<int, int>> all(bones.begin(), bones.end());
    for (const auto& [p, c] : bones)
      EXPECT_TRUE(all.count({Skeleton::mirrorJoint(set, p), Skeleton::mirrorJoint(set, c)}))
          << Skeleton::jointName(set, p) << "-" << Skeleton::jointName(set, c);
  }
  // the Kinect chain from the hip centre to the right hand
  const auto& kb = Skeleton::bones(JointSet::Kinect20);
  std::set<std::pair<int, int>> all(kb.begin(), kb.end());
  auto i = [](K j) { return static_cast<int>(j); };
  for (auto [p, c] : {std::pair{K::HipCenter, K::Spine}, {K::Spine, K::ShoulderCenter},
                      {K::ShoulderCenter, K::ShoulderRight}, {K::ShoulderRight, K::ElbowRight},
                      {K::ElbowRight, K::WristRight}, {K::WristRight, K::HandRight},
                      {K::ShoulderCenter, K::Head}, {K::HipCenter, K::HipLeft}, {K::AnkleLeft, K::FootLeft}})
    EXPECT_TRUE(all.count({i(p), i(c)})) << Skeleton::jointName(JointSet::Kinect20, i(c));
}

TEST(Skeleton, SymmetricPairsAndMirror) {
  for (JointSet set : kSets) {
    SCOPED_TRACE(toString(set));
    const int n = static_cast<int>(Skeleton::jointCount(set));
    const auto& pairs = Skeleton::symmetricPairs(set);
    EXPECT_EQ(pairs.size(), set == JointSet::Kinect20 ? 8u : 6u);
    std::set<int> sided;
    for (const auto& [l, r] : pairs) {
      const std::string ln = Skeleton::jointName(set, l), rn = Skeleton::jointName(set, r);
      EXPECT_TRUE(hasSide(ln, "Left")) << ln;
      EXPECT_TRUE(hasSide(rn, "Right")) << rn;
      EXPECT_EQ(swapSide(ln), rn);
      EXPECT_TRUE(sided.insert(l).second);
      EXPECT_TRUE(sided.insert(r).second);
    }
    for (int j = 0; j < n; ++j) {
      const std::string name = Skeleton::jointName(set, j);
      const int m = Skeleton::mirrorJoint(set, j);
      EXPECT_EQ(Skeleton::mirrorJoint(set, m), j);  // an involution
      EXPECT_EQ(Skeleton::jointName(set, m), swapSide(name));
      // every sided joint is in a pair; mid-line joints mirror to themselves
      EXPECT_EQ(sided.count(j) == 1, hasSide(name, "Left") || hasSide(name, "Right")) << name;
    }
  }
  EXPECT_EQ(Skeleton::mirrorJoint(JointSet::Kinect20, static_cast<int>(K::Head)), static_cast<int>(K::Head));
  EXPECT_EQ(Skeleton::mirrorJoint(JointSet::Kinect20, static_cast<int>(K::WristLeft)),
            static_cast<int>(K::WristRight));
  EXPECT_EQ(Skeleton::mirrorJoint(JointSet::Nite15, static_cast<int>(N::RightKnee)), static_cast<int>(N::LeftKnee));
}

TEST(Skeleton, CorrespondingJoints) {
  auto c = [](K j) { return correspondingJoint(JointSet::Kinect20, static_cast<int>(j), JointSet::Nite15); };
  EXPECT_EQ(c(K::Head), static_cast<int>(N::Head));
  EXPECT_EQ(c(K::ShoulderCenter), static_cast<int>(N::Neck));
  EXPECT_EQ(c(K::Spine), static_cast<int>(N::Torso));
  EXPECT_EQ(c(K::HandLeft), static_cast<int>(N::LeftHand));
  EXPECT_EQ(c(K::FootRight), static_cast<int>(N::RightFoot));
  for (K none : {K::HipCenter, K::WristLeft, K::WristRight, K::AnkleLeft, K::AnkleRight}) EXPECT_EQ(c(none), -1);
  // every NiTE joint has a Kinect counterpart and the two maps are inverse
  for (int j = 0; j < 15; ++j) {
    const int kjoint = correspondingJoint(JointSet::Nite15, j, JointSet::Kinect20);
    ASSERT_GE(kjoint, 0) << j;
    EXPECT_EQ(correspondingJoint(JointSet::Kinect20, kjoint, JointSet::Nite15), j);
    EXPECT_EQ(Skeleton::jointName(JointSet::Nite15, j).find("Left") != std::string::npos,
              Skeleton::jointName(JointSet::Kinect20, kjoint).find("Left") != std::string::npos);
  }
  EXPECT_EQ(correspondingJoint(JointSet::Kinect20, 20, JointSet::Nite15), -1);
  EXPECT_EQ(correspondingJoint(JointSet::Nite15, -1, JointSet::Kinect20), -1);
  EXPECT_EQ(correspondingJoint(JointSet::Nite15, 3, JointSet::Nite15), 3);
}

Skeleton makeKinect() {
  Skeleton k(JointSet::Kinect20);
  for (std::size_t j = 0; j < k.size(); ++j) {
    k[j].position = Eigen::Vector3d(0.1 * j, -0.05 * j, 2.0 + 0.01 * j);
    k[j].state = j % 3 == 0 ? JointState::Inferred : JointState::Tracked;
  }
  k[K::Spine].orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()));
  k.person_id = 4;
  k.stamp = 1.5;
  k.frame_id = "world";
  return k;
}

TEST(Skeleton, KinectToNiteAndBack) {
  const Skeleton k = makeKinect();
  const Skeleton n = k.toJointSet(JointSet::Nite15);
  EXPECT_EQ(n.jointSet(), JointSet::Nite15);
  EXPECT_EQ(n.size(), 15u);
  EXPECT_EQ(n.person_id, 4);
  EXPECT_DOUBLE_EQ(n.stamp, 1.5);
  EXPECT_EQ(n.frame_id, "world");
  for (int j = 0; j < 15; ++j) {
    const int src = correspondingJoint(JointSet::Nite15, j, JointSet::Kinect20);
    EXPECT_EQ(n[j].position, k[src].position) << j;
    EXPECT_EQ(n[j].state, k[src].state) << j;
  }
  EXPECT_EQ(n[N::Torso].position, k[K::Spine].position);
  ASSERT_TRUE(n[N::Torso].orientation);
  EXPECT_TRUE(n[N::Torso].orientation->isApprox(*k[K::Spine].orientation));

  const Skeleton back = n.toJointSet(JointSet::Kinect20);
  EXPECT_EQ(back.size(), 20u);
  for (int j = 0; j < 20; ++j) {
    if (correspondingJoint(JointSet::Kinect20, j, JointSet::Nite15) >= 0) {
      EXPECT_EQ(back[j].position, k[j].position) << j;
      EXPECT_EQ(back[j].state, k[j].state) << j;
    }
  }
  // filled joints: hip centre = mean of the hips; wrists = hands; ankles = feet; at most Inferred
  EXPECT_TRUE(back[K::HipCenter].position.isApprox(0.5 * (k[K::HipLeft].position + k[K::HipRight].position)));
  EXPECT_EQ(back[K::WristLeft].position, k[K::HandLeft].position);
  EXPECT_EQ(back[K::WristRight].position, k[K::HandRight].position);
  EXPECT_EQ(back[K::AnkleLeft].position, k[K::FootLeft].position);
  EXPECT_EQ(back[K::AnkleRight].position, k[K::FootRight].position);
  for (K filled : {K::HipCenter, K::WristLeft, K::WristRight, K::AnkleLeft, K::AnkleRight})
    EXPECT_NE(back[filled].state, JointState::Tracked) << static_cast<int>(filled);
  // HandRight (11) is Tracked in the source -> the filled WristRight is Inferred
  EXPECT_EQ(back[K::WristRight].state, JointState::Inferred);
  // same set: a copy
  const Skeleton same = k.toJointSet(JointSet::Kinect20);
  for (int j = 0; j < 20; ++j) EXPECT_EQ(same[j].position, k[j].position);
}

TEST(Skeleton, NiteToKinectToNiteIsIdentity) {
  Skeleton n(JointSet::Nite15);
  for (std::size_t j = 0; j < n.size(); ++j) {
    n[j].position = Eigen::Vector3d(-0.2 * j, 0.1 * j, 3.0 - 0.02 * j);
    n[j].state = j % 2 ? JointState::Tracked : JointState::NotTracked;
  }
  n[N::LeftHip].state = JointState::Tracked;
  n[N::RightHip].state = JointState::NotTracked;
  const Skeleton k = n.toJointSet(JointSet::Kinect20);
  EXPECT_EQ(k[K::HipCenter].state, JointState::NotTracked);  // the weaker hip
  const Skeleton again = k.toJointSet(JointSet::Nite15);
  for (std::size_t j = 0; j < n.size(); ++j) {
    EXPECT_EQ(again[j].position, n[j].position) << j;
    EXPECT_EQ(again[j].state, n[j].state) << j;
  }
}

}  // namespace
}  // namespace rgbd_people
