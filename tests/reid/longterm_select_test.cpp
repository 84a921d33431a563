// Long-term re-identification, frame selection (thesis 4.2.7): plausible generated skeletons pass;
// untracked joints, Kinect back views (mirrored), stretched bones, knees bent backwards, crossed or
// interpenetrating legs, flipped hips and frames off their sequence's bone lengths are rejected.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "longterm_fixture.h"
#include "rgbd_people/core/error.h"

namespace rgbd_people::reid {
namespace {

// A generated skeleton in the camera frame (camera 1.1 m up looking along world +x), all tracked.
Skeleton cameraSkeleton(const sim::BodyShape& shape, const sim::JointAngles& a, double heading, JointSet set,
                        double x = 2.6) {
  const Skeleton world = sim::bodySkeleton(shape, test::placed(a, x, 0.1, heading), set, 1);
  Skeleton s = sim::toFrame(world, test::testCamera().inverse(), "camera_optical");
  for (std::size_t j = 0; j < s.size(); ++j) s[j].state = JointState::Tracked;
  return s;
}

TEST(LongTermFrameSelection, AcceptsPlausiblePosesOfBothTrackers) {
  std::mt19937 rng(3);
  int accepted = 0, total = 0;
  for (int i = 0; i < 10; ++i) {
    const sim::BodyShape shape = sim::BodyShape::sample(rng);
    for (double phase : {0.0, 1.5, 3.0}) {
      for (double turn : {-0.6, 0.0, 0.5}) {
        // Facing the camera (heading pi) within +-35 degrees: both trackers.
        for (JointSet set : {JointSet::Kinect20, JointSet::Nite15}) {
          const FrameVerdict v = frameVerdict(cameraSkeleton(shape, test::bentAngles(phase), test::kPi + turn, set));
          accepted += v.ok;
          ++total;
          if (!v.ok) ADD_FAILURE() << "rejected: " << v.reason;
        }
      }
    }
    // NiTE-like skeletons are kept from the back too.
    EXPECT_TRUE(frameVerdict(cameraSkeleton(shape, test::bentAngles(1.0), 0.2, JointSet::Nite15)).ok);
  }
  EXPECT_EQ(accepted, total);
}

TEST(LongTermFrameSelection, RejectsUntrackedJointsAndKinectBackViews) {
  const sim::BodyShape shape = sim::BodyShape::standard(1.75);
  Skeleton s = cameraSkeleton(shape, test::bentAngles(0.5), test::kPi, JointSet::Kinect20);
  ASSERT_TRUE(frameVerdict(s).ok);
  s[std::size_t(KinectJoint::HandLeft)].state = JointState::Inferred;
  EXPECT_FALSE(frameVerdict(s).ok);
  FrameSelectionOptions any;
  any.require_all_tracked = false;
  EXPECT_TRUE(frameVerdict(s, any).ok);

  // Seen from the back, the Kinect-like tracker reports the person mirrored (sim::flipLeftRight):
  // the skeleton then faces the camera, but its feet point away.
  for (double turn : {-0.3, 0.0, 0.4}) {
    const Skeleton back = sim::flipLeftRight(cameraSkeleton(shape, test::bentAngles(0.5), turn, JointSet::Kinect20));
    const FrameVerdict v = frameVerdict(back);
    EXPECT_FALSE(v.ok);
    EXPECT_NE(v.reason.find("feet point away"), std::string::npos) << v.reason;
  }
  // Side views (beyond max_view_angle_deg) are dropped for Kinect20, kept for Nite15.
  EXPECT_FALSE(frameVerdict(cameraSkeleton(shape, sim::JointAngles{}, test::kPi + 1.5, JointSet::Kinect20)).ok);
  EXPECT_TRUE(frameVerdict(cameraSkeleton(shape, sim::JointAngles{}, test::kPi + 1.5, JointSet::Nite15)).ok);
}

TEST(LongTermFrameSelection, RejectsImpossibleNiteLikePoses) {
  const sim::BodyShape shape = sim::BodyShape::standard(1.75);
  const Skeleton good = cameraSkeleton(shape, test::bentAngles(0.0), test::kPi, JointSet::Nite15);
  ASSERT_TRUE(frameVerdict(good).ok);
  using N = NiteJoint;
  auto expectRejected = [](const Skeleton& s, const std::string& why) {
    const FrameVerdict v = frameVerdict(s);
    EXPECT_FALSE(v.ok) << why;
    EXPECT_NE(v.reason.find(why), std::string::npos) << v.reason;
  };
  // A forearm stretched to 0.7 m.
  Skeleton s = good;
  const Eigen::Vector3d e = s[N::LeftElbow].position;
  s[N::LeftHand].position = e + (s[N::LeftHand].position - e).normalized() * 0.7;
  expectRejected(s, "bone LeftElbow-LeftHand");
  // Legs turned backwards: each shank bent 60 degrees forwards off its thigh's line.
  s = good;
  {
    const Eigen::Vector3d up = (s[N::Neck].position - s[N::Torso].position).normalized();
    const Eigen::Vector3d lft = (s[N::LeftShoulder].position - s[N::RightShoulder].position).normalized();
    const Eigen::Vector3d front = lft.cross(up).normalized();
    for (auto [hip, knee, foot] : {std::array<N, 3>{N::LeftHip, N::LeftKnee, N::LeftFoot},
                                   std::array<N, 3>{N::RightHip, N::RightKnee, N::RightFoot}}) {
      const Eigen::Vector3d k = s[knee].position;
      const Eigen::Vector3d t = (k - s[hip].position).normalized();
      const Eigen::Vector3d f = (front - front.dot(t) * t).normalized();
      const double len = (s[foot].position - k).norm();
      s[foot].position = k + len * (std::cos(test::kPi / 3) * t + std::sin(test::kPi / 3) * f);
    }
  }
  expectRejected(s, "knee bent backwards");
  // Crossed legs: the left knee and foot moved 15 cm to the right of the right ones.
  s = good;
  const Eigen::Vector3d left = (s[N::LeftShoulder].position - s[N::RightShoulder].position).normalized();
  const double sep = (s[N::LeftKnee].position - s[N::RightKnee].position).dot(left);
  for (N j : {N::LeftKnee, N::LeftFoot}) s[j].position -= left * (sep + 0.15);
  expectRejected(s, "legs crossed");
  // Interpenetrating shanks: the left shank on the right one.
  s = good;
  s[N::LeftKnee].position = s[N::RightKnee].position + left * 0.01;
  s[N::LeftFoot].position = s[N::RightFoot].position + left * 0.01;
  expectRejected(s, "interpenetrating");
  // Hips flipped against the shoulders.
  s = good;
  std::swap(s[N::LeftHip].position, s[N::RightHip].position);
  std::swap(s[N::LeftKnee].position, s[N::RightKnee].position);
  std::swap(s[N::LeftFoot].position, s[N::RightFoot].position);
  expectRejected(s, "hips flipped");
}

TEST(LongTermFrameSelection, SequenceRejectsFramesOffTheMedianBones) {
  const sim::BodyShape shape = sim::BodyShape::standard(1.75);
  std::vector<Skeleton> seq;
  for (int i = 0; i < 8; ++i)
    seq.push_back(cameraSkeleton(shape, test::bentAngles(0.4 * i), test::kPi + 0.05 * i, JointSet::Nite15));
  // Frame 3: the right thigh 35 % longer (still within the human range).
  Skeleton& bad = seq[3];
  using N = NiteJoint;
  const Eigen::Vector3d h = bad[N::RightHip].position;
  const Eigen::Vector3d shift = (bad[N::RightKnee].position - h) * 0.35;
  bad[N::RightKnee].position += shift;
  bad[N::RightFoot].position += shift;
  const FrameVerdict alone = frameVerdict(bad);
  ASSERT_TRUE(alone.ok) << "on its own the frame is plausible: " << alone.reason;
  const std::vector<FrameVerdict> v = selectFrames(seq);
  ASSERT_EQ(v.size(), seq.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i == 3) {
      EXPECT_FALSE(v[i].ok);
      EXPECT_NE(v[i].reason.find("median"), std::string::npos) << v[i].reason;
    } else {
      EXPECT_TRUE(v[i].ok) << i << ": " << v[i].reason;
    }
  }
}

TEST(LongTermFrameSelection, KinectFramesNeedAFaceWhenFacesWereSearched) {
  // Thesis 4.2.7: Kinect frames are kept only with a face near the head joint.
  const sim::BodyShape shape = sim::BodyShape::standard(1.75);
  const Skeleton front = cameraSkeleton(shape, test::bentAngles(0.5), test::kPi, JointSet::Kinect20);
  const Skeleton back = sim::flipLeftRight(cameraSkeleton(shape, test::bentAngles(0.5), 0.0, JointSet::Kinect20));
  EXPECT_TRUE(frameVerdict(front, {}, FaceCheck::Found).ok);
  const FrameVerdict missing = frameVerdict(front, {}, FaceCheck::Missing);
  EXPECT_FALSE(missing.ok);
  EXPECT_NE(missing.reason.find("no face near the head joint"), std::string::npos) << missing.reason;
  // The face decides, not the feet: a found face keeps even a frame the pose test would drop.
  EXPECT_FALSE(frameVerdict(back).ok);
  EXPECT_TRUE(frameVerdict(back, {}, FaceCheck::Found).ok);
  // "pose": the faces are ignored.
  FrameSelectionOptions pose;
  pose.kinect_view_check = KinectViewCheck::Pose;
  EXPECT_TRUE(frameVerdict(front, pose, FaceCheck::Missing).ok);
  EXPECT_FALSE(frameVerdict(back, pose, FaceCheck::Found).ok);
  // NiTE-like skeletons do not need a face (no flipped back views).
  const Skeleton nite = cameraSkeleton(shape, test::bentAngles(0.5), 0.0, JointSet::Nite15);
  EXPECT_TRUE(frameVerdict(nite, {}, FaceCheck::Missing).ok);
  // Per frame in a sequence; the checks must match the frames.
  const std::vector<FrameVerdict> v = selectFrames({front, front, front}, {}, {FaceCheck::Found, FaceCheck::Missing, FaceCheck::NotSearched});
  ASSERT_EQ(v.size(), 3u);
  EXPECT_TRUE(v[0].ok);
  EXPECT_FALSE(v[1].ok);
  EXPECT_TRUE(v[2].ok);  // not searched: the pose test, which a frontal view passes
  EXPECT_THROW(selectFrames({front, front}, {}, {FaceCheck::Found}), Error);
}

TEST(LongTermFrameSelection, InvalidOptionsThrow) {
  FrameSelectionOptions o;
  o.max_view_angle_deg = 0;
  const Skeleton s = cameraSkeleton(sim::BodyShape::standard(), sim::JointAngles{}, test::kPi, JointSet::Nite15);
  EXPECT_THROW(frameVerdict(s, o), Error);
  o = {};
  o.max_length_deviation = -1;
  EXPECT_THROW(selectFrames({s}, o), Error);
  o = {};
  o.kinect_view_check = static_cast<KinectViewCheck>(99);
  try {
    frameVerdict(s, o);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("kinect_view_check"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rgbd_people::reid
