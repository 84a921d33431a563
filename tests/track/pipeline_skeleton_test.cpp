// Skeletons with tracks: TrackingPipeline::enableSkeletons on generated people (a tiny forest trained
// here; the shipped model when present), the "skeleton" member of the tracks' JSON Lines (round
// trip, strict reader), drawing skeletons (viz::drawSkeleton).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <string>

#include "rgbd_people/config/config.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/detect/people_detector.h"
#include "rgbd_people/pose/person_mask.h"
#include "rgbd_people/io/frame_source.h"
#include "rgbd_people/sim/body.h"
#include "support/test_support.h"
#include "rgbd_people/io/jsonl.h"
#include "rgbd_people/pose/forest.h"
#include "rgbd_people/sim/scenario.h"
#include "rgbd_people/sim/world.h"
#include "rgbd_people/suites/skeleton_data.h"
#include "rgbd_people/pipeline/tracking_pipeline.h"
#include "rgbd_people/viz/draw.h"

namespace rgbd_people {
namespace {

// Two people standing 3-4 m from a still camera, a third walking across behind them.
const char* kPeople = R"(
name: skeleton-people
room: lab
duration: 1.2
robot: {start: [0.5, 0.0, 0], motion: still}
people:
  - id: 1
    body: 3
    start: [3.3, -0.6, 180]
    script:
      - {stand: 1.2}
  - id: 2
    body: 8
    start: [3.6, 0.7, 0]
    script:
      - {stand: 1.2}
  - id: 3
    body: 12
    start: [5.0, 1.8, -90]
    script:
      - {walk: [[5.0, -1.8]], speed: 1.2}
)";

Config smallConfig() {
  Config c;
  c.sensor.resolution_scale = 0.5;
  return c;
}

// A forest trained in a fraction of a second: poor skeletons, but skeletons.
const pose::BodyPartForest& tinyForest() {
  static const pose::BodyPartForest forest = [] {
    SkeletonTrainOptions o;
    o.images = 24;
    o.pixels_per_image = 60;
    o.trees = 1;
    o.max_depth = 8;
    o.candidate_features = 30;
    o.candidate_thresholds = 8;
    o.max_offset = 30;
    o.min_samples_leaf = 5;
    o.threads = 2;
    const Config c = smallConfig();
    return pose::trainForest(suites::generateTrainingSet(o, c, 5), o, c.skeleton, 5);
  }();
  return forest;
}

struct PipelineRun {
  std::vector<track::PipelineResult> results;
  std::vector<FrameTruth> truth;
};

PipelineRun runPipeline(track::TrackingPipeline& pipeline, std::size_t frames) {
  const Config c = smallConfig();
  sim::World world(sim::parseScenario(kPeople, "skeleton-people.yaml"), c, 3, frames);
  sim::WorldFrame wf;
  PipelineRun run;
  while (world.next(wf)) {
    track::PipelineResult r = pipeline.process(wf.sensor.frame);
    r.detection.candidates.clear();
    run.results.push_back(std::move(r));
    run.truth.push_back(wf.truth);
  }
  return run;
}

TEST(PipelineSkeletons, OffByDefaultAndWithoutAModel) {
  Config c = smallConfig();
  c.skeleton.model = "/nonexistent/skeleton_forest.rgbf";
  track::TrackingPipeline pipeline(c);  // no model needed while skeletons are off
  EXPECT_FALSE(pipeline.skeletonsEnabled());
  EXPECT_EQ(pipeline.skeletonEstimator(), nullptr);
  const PipelineRun run = runPipeline(pipeline, 8);
  for (const auto& r : run.results) {
    EXPECT_EQ(r.skeleton_ms, 0.0);
    EXPECT_EQ(r.skeletons, 0);
    for (const Track& t : r.tracks.tracks) EXPECT_FALSE(t.skeleton);
  }
  try {
    pipeline.enableSkeletons(true);
    ADD_FAILURE() << "no error for a missing model";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/skeleton_forest.rgbf"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(pipeline.skeletonsEnabled());
}

TEST(PipelineSkeletons, EveryAssociatedTrackGetsItsSkeleton) {
  track::TrackingPipeline pipeline(smallConfig());
  pipeline.enableSkeletons(tinyForest());
  ASSERT_TRUE(pipeline.skeletonsEnabled());
  const PipelineRun run = runPipeline(pipeline, 16);
  int associated = 0, with_skeleton = 0, frames_with_skeletons = 0;
  for (const auto& r : run.results) {
    int n = 0;
    for (const Track& t : r.tracks.tracks) {
      if (!t.visible || t.detection < 0) {
        EXPECT_FALSE(t.skeleton) << "track " << t.id << " without a detection in frame " << r.tracks.frame;
        continue;
      }
      ++associated;
      if (!t.skeleton) continue;
      ++with_skeleton;
      ++n;
      const Skeleton& s = *t.skeleton;
      EXPECT_EQ(s.jointSet(), JointSet::Kinect20);
      EXPECT_EQ(s.person_id, t.id);
      EXPECT_DOUBLE_EQ(s.stamp, r.tracks.stamp);
      // In the camera frame, near the detection the track was associated with.
      const Detection& d = r.input->detections.detections[std::size_t(t.detection)];
      const Eigen::Vector3d hip = s[KinectJoint::HipCenter].position;
      ASSERT_TRUE(hip.allFinite());
      EXPECT_LT((hip - d.camera_xyz).norm(), d.height) << "frame " << r.tracks.frame;
    }
    EXPECT_EQ(r.skeletons, n);
    if (n > 0) {
      ++frames_with_skeletons;
      EXPECT_GT(r.skeleton_ms, 0.0);
    }
  }
  EXPECT_GT(associated, 20);
  EXPECT_GE(with_skeleton, associated * 9 / 10);
  EXPECT_GT(frames_with_skeletons, 8);
  // The tracks' JSON Lines carry them.
  const std::string line = toJsonLine(run.results.back().tracks);
  EXPECT_NE(line.find("\"skeleton\":{\"joint_set\":\"kinect20\""), std::string::npos);
}

// With the shipped model (helper E trains it; absent in a tree without models/), the skeletons of
// the two people standing in front are close to the truth.
TEST(PipelineSkeletons, ShippedModelJointErrors) {
  if (!std::filesystem::exists(pose::defaultModelPath())) GTEST_SKIP() << "no shipped model at " << pose::defaultModelPath();
  track::TrackingPipeline pipeline(smallConfig());
  pipeline.enableSkeletons(true);
  const PipelineRun run = runPipeline(pipeline, 20);
  double sum = 0;
  int joints = 0;
  for (std::size_t k = 0; k < run.results.size(); ++k) {
    const auto& r = run.results[k];
    for (const Track& t : r.tracks.tracks) {
      if (!t.skeleton) continue;
      // The true person nearest to the track (on the floor).
      const PersonTruth* best = nullptr;
      double best_d = 0.4;
      for (const PersonTruth& p : run.truth[k].persons) {
        const double dist = (Eigen::Vector3d(r.world_from_camera * p.centroid_camera).head<2>() - t.world_xyz.head<2>()).norm();
        if (p.skeleton && !p.occluded && dist < best_d) {
          best_d = dist;
          best = &p;
        }
      }
      if (!best) continue;
      for (std::size_t j = 0; j < t.skeleton->size(); ++j) {
        if ((*t.skeleton)[j].state != JointState::Tracked) continue;
        sum += ((*t.skeleton)[j].position - (*best->skeleton)[j].position).norm();
        ++joints;
      }
    }
  }
  ASSERT_GT(joints, 100);
  const double mean = sum / joints;
  std::printf("[ skel    ] shipped model in tracking: %d tracked joints, mean error %.3f m\n", joints, mean);
  // Measured with the shipped forest (15000 views, 45.5 % held-out pixel accuracy) and the estimator
  // of commit a153785: 0.086 m over 740 Tracked joints (0.164 m before the side-agnostic proposals,
  // the region-centre offsets and the root choice); the bound guards against regressions of the
  // model, the estimator or the pipeline's masks.
  EXPECT_LT(mean, 0.12);
}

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

// The shipped model on real Kinect frames: one negative (whatever the detector reports, no crash) and
// the five people seen from the back; every skeleton's bones within [0.5, 2] x the standard body's.
TEST(PipelineSkeletons, ShippedModelOnRealFramesGivesPlausibleBones) {
  RGBDP_REQUIRE_SHARED("kinect-negatives");
  RGBDP_REQUIRE_SHARED("pcl-five-people/five_people.pcd");
  if (!std::filesystem::exists(pose::defaultModelPath())) GTEST_SKIP() << "no shipped model at " << pose::defaultModelPath();
  pose::SkeletonEstimator estimator;
  int skeletons = 0;
  for (const std::string& input : {test::sharedData("kinect-negatives/frame_20121214T142255.814212.pcd"),
                                  test::sharedData("pcl-five-people/five_people.pcd")}) {
    auto source = openFrameSource(input);
    Frame f;
    ASSERT_TRUE(source->next(f));
    detect::PeopleDetector detector;
    const detect::DetectionResult r = detector.detect(f);
    if (!r.ground.plane) continue;
    for (const Detection& d : r.frame.detections) {
      const cv::Mat mask = pose::personMask(f, d, *r.ground.plane);
      const std::optional<Skeleton> s = estimator.estimate(f, mask, -1, std::nullopt, d.height);
      if (!s) continue;
      ++skeletons;
      ASSERT_TRUE(s->finite()) << input;
      const sim::BodyShape body = sim::BodyShape::standard(std::clamp(d.height, 1.0, 2.5));
      const auto& bones = Skeleton::bones(s->jointSet());
      for (std::size_t b = 0; b < bones.size(); ++b) {
        const double standard = body.boneLength(s->jointSet(), b);
        const double len = ((*s)[std::size_t(bones[b].second)].position - (*s)[std::size_t(bones[b].first)].position).norm();
        EXPECT_GE(len, 0.5 * standard) << input << " bone " << b;
        EXPECT_LE(len, 2.0 * standard) << input << " bone " << b;
      }
    }
  }
  EXPECT_EQ(skeletons, 5);  // the five people of PCL's frame, as docs/results.md publishes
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
