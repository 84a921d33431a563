// Skeletons with tracks: the "skeleton" member of the tracks' JSON Lines (round trip, strict reader),
// drawing skeletons (viz::drawSkeleton).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "rgbd_people/core/error.h"
#include "rgbd_people/io/jsonl.h"
#include "rgbd_people/viz/draw.h"

namespace rgbd_people {
namespace {

// A standing person 3 m in front of the camera (camera optical frame: y down).
Skeleton standingSkeleton(JointSet set = JointSet::Kinect20) {
  Skeleton s(set);
  for (std::size_t i = 0; i < s.size(); ++i) {
    s[i].position = Eigen::Vector3d(0.01 * double(i) - 0.1, -0.8 + 0.08 * double(i), 3.0 + 0.001 * double(i));
    s[i].state = i % 3 == 0 ? JointState::Inferred : JointState::Tracked;
    if (i % 2 == 0) s[i].orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * double(i), Eigen::Vector3d::UnitY()));
  }
  s[s.size() - 1].state = JointState::NotTracked;
  s[s.size() - 1].position = Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 0, 0);
  return s;
}

TrackFrame frameWithSkeleton(const Skeleton& s) {
  TrackFrame f;
  f.frame = 12;
  f.stamp = 0.4;
  Track a;
  a.id = 3;
  a.state = TrackState::Validated;
  a.skeleton = s;
  f.tracks.push_back(a);
  f.tracks.emplace_back();  // no skeleton: no member
  f.tracks.back().id = 4;
  return f;
}

TEST(TrackSkeletonJson, RoundTripBothJointSets) {
  for (JointSet set : {JointSet::Kinect20, JointSet::Nite15}) {
    const Skeleton s = standingSkeleton(set);
    const std::string line = toJsonLine(frameWithSkeleton(s));
    EXPECT_NE(line.find("\"skeleton\":{\"joint_set\":\"" + std::string(toString(set)) + "\""), std::string::npos);
    EXPECT_NE(line.find(set == JointSet::Kinect20 ? "\"HipCenter\":{\"position\":[" : "\"Head\":{\"position\":["),
              std::string::npos);
    const auto frames = parseTracksJsonl(line, "t.jsonl");
    ASSERT_EQ(frames.size(), 1u);
    ASSERT_EQ(frames[0].tracks.size(), 2u);
    EXPECT_FALSE(frames[0].tracks[1].skeleton);
    ASSERT_TRUE(frames[0].tracks[0].skeleton);
    const Skeleton& r = *frames[0].tracks[0].skeleton;
    EXPECT_EQ(r.jointSet(), set);
    EXPECT_EQ(r.person_id, 3);
    EXPECT_DOUBLE_EQ(r.stamp, 0.4);
    EXPECT_EQ(r.frame_id, s.frame_id);
    for (std::size_t i = 0; i + 1 < s.size(); ++i) {
      EXPECT_EQ(r[i].position, s[i].position) << i;
      EXPECT_EQ(r[i].state, s[i].state) << i;
      ASSERT_EQ(r[i].orientation.has_value(), s[i].orientation.has_value()) << i;
      if (s[i].orientation) {
        EXPECT_EQ(r[i].orientation->coeffs(), s[i].orientation->coeffs()) << i;
      }
    }
    EXPECT_TRUE(std::isnan(r[s.size() - 1].position.x()));
    EXPECT_EQ(r[s.size() - 1].state, JointState::NotTracked);
    // Written again, the same line.
    EXPECT_EQ(toJsonLine(frames[0]), line);
  }
}

std::string errorOf(const std::string& line) {
  try {
    parseTracksJsonl(line, "t.jsonl");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const std::size_t p = s.find(from);
  if (p == std::string::npos) return "pattern not found: " + from;
  return s.replace(p, from.size(), to);
}

TEST(TrackSkeletonJson, StrictReader) {
  const std::string line = toJsonLine(frameWithSkeleton(standingSkeleton()));
  EXPECT_EQ(errorOf(replaced(line, "\"kinect20\"", "\"kinect25\"")),
            "t.jsonl:1: tracks[0].skeleton.joint_set: unknown joint set \"kinect25\" (kinect20, nite15)");
  EXPECT_EQ(errorOf(replaced(line, "\"HipCenter\":", "\"Hip\":")),
            "t.jsonl:1: tracks[0].skeleton.joints: unknown kinect20 joint \"Hip\"");
  EXPECT_EQ(errorOf(replaced(line, "\"state\":\"tracked\"", "\"state\":\"lost\"")),
            "t.jsonl:1: tracks[0].skeleton.joints.Spine.state: unknown joint state \"lost\" (tracked, inferred, not_tracked)");
  EXPECT_EQ(errorOf(replaced(line, "\"joints\":{", "\"joint\":{")),
            "t.jsonl:1: tracks[0].skeleton: unknown member \"joint\"");
  EXPECT_EQ(errorOf(replaced(line, "\"position\":[", "\"position\":[1,")),
            "t.jsonl:1: tracks[0].skeleton.joints.HipCenter.position: expected 3 numbers, got 4");
  // A joint missing: the reader names it.
  std::string no_spine = line;
  const std::size_t a = no_spine.find("\"Spine\":");
  const std::size_t b = no_spine.find("\"ShoulderCenter\":");
  ASSERT_TRUE(a != std::string::npos && b != std::string::npos);
  no_spine.erase(a, b - a);
  EXPECT_EQ(errorOf(no_spine), "t.jsonl:1: tracks[0].skeleton.joints: missing member \"Spine\"");
}

TEST(DrawSkeleton, BonesAndJointStatesAtTheProjections) {
  Intrinsics k{262.5, 262.5, 159.5, 119.5, 320, 240};
  Skeleton s(JointSet::Kinect20);
  for (std::size_t i = 0; i < s.size(); ++i) {
    s[i].position = Eigen::Vector3d(0, -0.5, 3.0);  // all joints at one point, then two apart
    s[i].state = JointState::Tracked;
  }
  s[KinectJoint::HipCenter].position = Eigen::Vector3d(-0.6, 0.0, 3.0);
  s[KinectJoint::Spine].position = Eigen::Vector3d(0.6, 0.0, 3.0);
  s[KinectJoint::Spine].state = JointState::Inferred;
  s[KinectJoint::Head].state = JointState::NotTracked;
  s[KinectJoint::Head].position = Eigen::Vector3d(0.0, 0.6, 3.0);
  cv::Mat img(240, 320, CV_8UC3, cv::Scalar(0, 0, 0));
  const cv::Scalar bone(255, 0, 255);
  drawSkeleton(img, s, k, bone);
  auto at = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector2d uv = k.project(p);
    return img.at<cv::Vec3b>(int(std::lround(uv.y())), int(std::lround(uv.x())));
  };
  EXPECT_EQ(at(s[KinectJoint::HipCenter].position), cv::Vec3b(0, 200, 0));    // tracked: green
  EXPECT_EQ(at(s[KinectJoint::Spine].position), cv::Vec3b(0, 220, 255));      // inferred: yellow
  EXPECT_EQ(at(s[KinectJoint::Head].position), cv::Vec3b(0, 0, 230));         // not tracked: red
  // The hip-spine bone (one end inferred: dashed) is drawn in the bone colour somewhere along it.
  int bone_px = 0;
  for (int u = 120; u < 200; ++u) bone_px += img.at<cv::Vec3b>(120, u) == cv::Vec3b(255, 0, 255);
  EXPECT_GT(bone_px, 10);
  EXPECT_LT(bone_px, 70);  // dashed, not solid
  // No bone towards the not-tracked head (the column between spine-level joints and the head).
  int head_bone = 0;
  for (int v = 130; v < 165; ++v) head_bone += img.at<cv::Vec3b>(v, 160) == cv::Vec3b(255, 0, 255);
  EXPECT_EQ(head_bone, 0);
  // Non-finite and behind-the-camera joints are skipped without error.
  s[KinectJoint::HandLeft].position = Eigen::Vector3d(std::nan(""), 0, 0);
  s[KinectJoint::HandRight].position = Eigen::Vector3d(0, 0, -1);
  EXPECT_NO_THROW(drawSkeleton(img, s, k, bone));
  cv::Mat empty;
  EXPECT_THROW(drawSkeleton(empty, s, k, bone), Error);
}

}  // namespace
}  // namespace rgbd_people
