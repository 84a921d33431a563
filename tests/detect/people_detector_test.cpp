// People detection end to end: synthetic scenes with known answers, robustness cases, real frames.
#include <gtest/gtest.h>

#include <cstdio>

#include <opencv2/imgproc.hpp>

#include <cmath>

#include "rgbd_people/config/config.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/detect/people_detector.h"
#include "rgbd_people/io/frame_source.h"
#include "rgbd_people/sim/body.h"
#include "rgbd_people/sim/motion.h"
#include "rgbd_people/sim/scene.h"
#include "rgbd_people/sim/sensor.h"
#include "rgbd_people/sim/world.h"
#include "support/test_support.h"

namespace rgbd_people::detect {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

struct Person {
  Vector2d at;
  double heading = M_PI;  // facing the camera at the origin looking along +x
  double height = 1.75;
};

/// One sensor frame of a room (or a bare floor when `room` is empty) with standing people; the
/// camera stands at the origin 1.1 m high looking along +x (tilt `tilt_deg` down).
sim::SimulatedFrame sceneFrame(const std::vector<Person>& people, const std::string& room = "", double tilt_deg = 0,
                               double scale = 0.5, std::vector<sim::Primitive> extra = {}) {
  sim::Scene scene;
  if (room.empty()) {
    sim::Plane floor;
    floor.material.bgr = cv::Vec3b(120, 130, 140);
    floor.material.texture = 3;
    scene.planes.push_back(floor);
  } else {
    scene = sim::scene(room);
  }
  std::vector<sim::Primitive> prims = std::move(extra);
  std::mt19937 rng(11);
  for (std::size_t i = 0; i < people.size(); ++i) {
    const sim::BodyShape shape = sim::BodyShape::sample(rng, people[i].height, people[i].height);
    const sim::Clothing clothes = sim::Clothing::sample(rng);
    const sim::BodyPose pose = sim::placePose(sim::standingPose(shape, 0.3, unsigned(i)), people[i].at, people[i].heading);
    sim::appendBodyPrimitives(shape, clothes, pose, int(i) + 1, prims);
  }
  SensorOptions o;
  o.resolution_scale = scale;
  o.mount_tilt_deg = tilt_deg;
  sim::KinectSensor sensor(o);
  return sensor.capture(scene, prims, sim::cameraPoseOnRobot(Pose::Identity(), o), 0.0);
}

DetectorOptions depthOnly() {
  DetectorOptions d;
  d.classifier = ImageClassifier::None;
  return d;
}

/// Detections matched to the people (ground x, y within 0.25 m of the truth).
int matched(const DetectionResult& r, const std::vector<Person>& people) {
  int n = 0;
  for (const Person& p : people)
    for (const Detection& d : r.frame.detections)
      if ((d.world_xyz.head<2>() - p.at).norm() < 0.25) {
        ++n;
        break;
      }
  return n;
}

TEST(PeopleDetector, TouchingPeopleAreSplitIntoOnePerHead) {
  for (int n : {2, 3, 4}) {
    std::vector<Person> people;
    for (int i = 0; i < n; ++i) people.push_back({Vector2d(3.2, (i - 0.5 * (n - 1)) * 0.45), M_PI, 1.65 + 0.06 * i});
    const auto f = sceneFrame(people);
    PeopleDetector det(depthOnly());
    const DetectionResult r = det.detect(f.frame);
    ASSERT_TRUE(r.ground.plane.has_value()) << r.ground.reason;
    EXPECT_EQ(int(r.frame.detections.size()), n) << n << " people";
    EXPECT_EQ(matched(r, people), n);
    // Without sub-clustering the touching people stay one cluster.
    DetectorOptions no_sub = depthOnly();
    no_sub.subclustering = false;
    PeopleDetector merged(no_sub);
    EXPECT_LT(int(merged.detect(f.frame).frame.detections.size()), n) << n << " people without sub-clustering";
  }
}

TEST(PeopleDetector, XzHeightMapSeparatesPeopleOneBehindTheOther) {
  // A short person 0.5 m in front of a tall one and a little to the side.
  const std::vector<Person> people{{Vector2d(2.6, 0.1), M_PI, 1.55}, {Vector2d(3.2, -0.15), M_PI, 1.90}};
  const auto f = sceneFrame(people);
  DetectorOptions xz = depthOnly();
  xz.height_map = HeightMap::XZ;
  PeopleDetector det(xz);
  EXPECT_EQ(matched(det.detect(f.frame), people), 2);
}

TEST(PeopleDetector, PersonTouchingAWallIsSeparated) {
  sim::Primitive wall;
  wall.kind = sim::Primitive::Kind::Box;
  wall.box.centre = Vector3d(3.5, 0, 1.4);
  wall.box.half = Vector3d(0.06, 3.0, 1.4);
  wall.material.bgr = cv::Vec3b(200, 205, 210);
  const std::vector<Person> people{{Vector2d(3.5 - 0.06 - 0.17, 0.3), M_PI, 1.75}};
  const auto f = sceneFrame(people, "", 0, 0.5, {wall});
  PeopleDetector det(depthOnly());
  const DetectionResult r = det.detect(f.frame);
  EXPECT_EQ(matched(r, people), 1);
  EXPECT_EQ(r.frame.detections.size(), 1u) << "the wall is no person";

  // A table touching the person's side.
  sim::Primitive table;
  table.kind = sim::Primitive::Kind::Box;
  table.box.centre = Vector3d(3.0, -0.75, 0.37);
  table.box.half = Vector3d(0.4, 0.5, 0.37);
  const std::vector<Person> p2{{Vector2d(3.0, 0.0), M_PI, 1.75}};
  const auto f2 = sceneFrame(p2, "", 0, 0.5, {table});
  PeopleDetector det2(depthOnly());
  EXPECT_EQ(matched(det2.detect(f2.frame), p2), 1);
}

TEST(PeopleDetector, OpenCvClassifierAcceptsPeopleAndTheDetectionGeometryIsRight) {
  const std::vector<Person> people{{Vector2d(3.0, 0.6), M_PI, 1.80}, {Vector2d(4.2, -0.7), M_PI * 0.8, 1.62}};
  const auto f = sceneFrame(people, "lab", 0, 1.0);
  PeopleDetector det;  // defaults: OpenCV's Dalal-Triggs
  const DetectionResult r = det.detect(f.frame);
  ASSERT_TRUE(r.image_used);
  ASSERT_EQ(r.frame.detections.size(), 2u);
  EXPECT_EQ(matched(r, people), 2);
  for (const Detection& d : r.frame.detections) {
    EXPECT_TRUE(d.has_image_confidence);
    EXPECT_GE(d.confidence, det.options().min_confidence_opencv);
    const Person& p = (d.world_xyz.head<2>() - people[0].at).norm() < 0.3 ? people[0] : people[1];
    EXPECT_NEAR(d.height, p.height, 0.08);
    EXPECT_NEAR(d.box.height / d.box.width, 2.0, 0.05);
    EXPECT_FALSE(d.occluded);
    // world_xyz comes from the frame's sensor pose: the head's position, about head height.
    EXPECT_NEAR(d.world_xyz.z(), p.height - 0.12, 0.12);
  }
  EXPECT_GT(r.profile.total_ms, 0.0);
}

TEST(PeopleDetector, LowResolutionDepthWithVgaColour) {
  const std::vector<Person> people{{Vector2d(3.0, 0.3), M_PI, 1.75}};
  auto f = sceneFrame(people, "lab", 0, 1.0);
  cv::Mat small;
  cv::resize(f.frame.depth, small, cv::Size(160, 120), 0, 0, cv::INTER_NEAREST);
  f.frame.depth = small;
  f.frame.points.release();
  f.frame.depth_intrinsics = f.frame.color_intrinsics.scaled(0.25);
  PeopleDetector det;
  const DetectionResult r = det.detect(f.frame);
  ASSERT_EQ(r.frame.detections.size(), 1u);
  EXPECT_TRUE(r.image_used);
  EXPECT_GT(r.frame.detections[0].box.height, 150) << "the box is in colour pixels";
}

TEST(PeopleDetector, DepthOnlyModeWhenTheImageIsMissingOrDark) {
  const std::vector<Person> people{{Vector2d(3.0, 0.0), M_PI, 1.75}};
  auto f = sceneFrame(people, "lab", 0, 0.5);
  Frame no_colour = f.frame;
  no_colour.color.release();
  PeopleDetector det;
  DetectionResult r = det.detect(no_colour);

  EXPECT_FALSE(r.image_used);
  EXPECT_EQ(matched(r, people), 1);
  // Shape alone is weaker than HOG: at most one piece of furniture passes for a person here.
  EXPECT_LE(r.frame.detections.size(), 2u);
  for (const Detection& d : r.frame.detections) EXPECT_FALSE(d.has_image_confidence);
  Frame dark = f.frame;
  dark.color = dark.color * 0.05;
  r = det.detect(dark);
  EXPECT_FALSE(r.image_used) << "too dark: the luminance gate switches to depth only";
  EXPECT_EQ(matched(r, people), 1);
}

TEST(PeopleDetector, RobustToEmptyAndDegenerateFrames) {
  PeopleDetector det(depthOnly());
  Frame f;
  f.source = "empty.pcd";
  EXPECT_THROW(det.detect(f), Error);
  // All NaN: no ground, no people, no exception.
  f.depth = cv::Mat(120, 160, CV_32F, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  f.depth_intrinsics = Intrinsics::kinectV1().scaled(0.25);
  DetectionResult r = det.detect(f);
  EXPECT_EQ(r.ground.status, GroundStatus::NotFound);
  EXPECT_TRUE(r.frame.detections.empty());
  // Zero intrinsics: a one-line error naming the frame.
  Frame z = f;
  z.depth_intrinsics.fx = 0;
  try {
    det.detect(z);
    ADD_FAILURE() << "no error for zero intrinsics";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("empty.pcd"), std::string::npos) << e.what();
  }
  // The camera facing a wall at 1 m: no floor, nothing detected.
  sim::Primitive wall;
  wall.kind = sim::Primitive::Kind::Box;
  wall.box.centre = Vector3d(1.0, 0, 1.5);
  wall.box.half = Vector3d(0.05, 5, 1.5);
  sim::Scene empty_scene;
  SensorOptions o;
  o.resolution_scale = 0.25;
  sim::KinectSensor sensor(o);
  const auto w = sensor.capture(empty_scene, {wall}, sim::cameraPoseOnRobot(Pose::Identity(), o), 0);
  PeopleDetector fresh(depthOnly());
  r = fresh.detect(w.frame);
  EXPECT_EQ(r.ground.status, GroundStatus::NotFound);
  EXPECT_TRUE(r.frame.detections.empty());
}

TEST(PeopleDetector, PersonTooCloseForTheHeadIsNotAFalseHead) {
  // At 0.9 m the head of a 1.8 m person is above the image: documented result is "not detected" or
  // detected as occluded; never a crash or a detection elsewhere.
  const std::vector<Person> people{{Vector2d(0.9, 0.0), M_PI, 1.85}};
  const auto f = sceneFrame(people, "lab", 0, 0.5);
  PeopleDetector det;
  const DetectionResult r = det.detect(f.frame);
  for (const Detection& d : r.frame.detections) {
    EXPECT_LT((d.world_xyz.head<2>() - people[0].at).norm(), 0.4);
    EXPECT_TRUE(d.occluded);
  }
}

TEST(PeopleDetector, PeopleOnASlopeAndAMovingRobot) {
  // The corridor's floor is tilted by 1.5 degrees and the robot drives; the ground is tracked.
  sim::Scenario s;
  s.name = "slope";
  s.room = "corridor";
  s.duration = 2.0;
  s.robot.motion = sim::RobotScript::Motion::Translation;
  sim::PersonScript p;
  p.id = 1;
  p.start = Vector2d(6.0, 0.3);
  p.start_heading = M_PI;
  sim::ScriptStep walk;
  walk.kind = sim::ScriptStep::Kind::Walk;
  walk.to = {Vector2d(3.0, 0.3)};
  p.steps.push_back(walk);
  s.people.push_back(p);
  Config c;
  c.sensor.resolution_scale = 0.5;
  sim::World world(s, c, 1, 40);
  PeopleDetector det(c.detector, c.ground);
  sim::WorldFrame f;
  int found = 0, frames = 0, tracked = 0;
  while (world.next(f)) {
    const DetectionResult r = det.detect(f.sensor.frame);
    ++frames;
    tracked += r.ground.status == GroundStatus::Tracked;
    for (const Detection& d : r.frame.detections)
      if (!f.truth.persons.empty() && (d.world_xyz.head<2>() - f.truth.persons[0].centroid_world.head<2>()).norm() < 0.3)
        ++found;
  }
  EXPECT_GT(tracked, frames / 2);
  EXPECT_GT(found, frames * 8 / 10);
}

TEST(PeopleDetector, SyntheticKtpScenarioRecallAndFalsePositives) {
  Config c;
  c.sensor.resolution_scale = 1.0;
  sim::World world(sim::builtinScenario("ktp-side-by-side-still", 1), c, 1);
  PeopleDetector det(c.detector, c.ground);
  sim::WorldFrame f;
  int required = 0, hit = 0, fp = 0, frames = 0;
  while (world.next(f)) {
    if (f.truth.index % 5 != 0) continue;
    ++frames;
    const DetectionResult r = det.detect(f.sensor.frame);
    std::vector<bool> used(r.frame.detections.size(), false);
    for (const PersonTruth& p : f.truth.persons) {
      const double dist = p.centroid_camera.z();
      const bool required_person = p.visible_fraction >= 0.5 && dist < 7.5 && p.box.area() > 0 &&
                                   p.box.height > 0.95 * (p.box.width * 2);  // not cut by the image
      bool found = false;
      for (std::size_t i = 0; i < r.frame.detections.size(); ++i)
        if (!used[i] && (r.frame.detections[i].world_xyz.head<2>() - p.centroid_world.head<2>()).norm() < 0.3) {
          used[i] = found = true;
          break;
        }
      required += required_person;
      hit += required_person && found;
    }
    for (bool u : used) fp += !u;
  }
  ASSERT_GT(required, 20);
  std::printf("found %d of %d required people, %d false positives in %d frames\n", hit, required, fp, frames);
  // Measured (2026-12-25): 60 of 61, no false positive in 52 frames (docs/results.md "People
  // detection" publishes FRR 7.6 % and FPPF 0.0059 on the whole ktp-still run).
  EXPECT_GE(double(hit) / required, 0.95) << hit << "/" << required;
  EXPECT_LE(fp, 1) << fp << " false positives in " << frames << " frames";
}

TEST(PeopleDetector, RealFivePeopleWithGivenAndAutomaticGround) {
  RGBDP_REQUIRE_SHARED("pcl-five-people/five_people.pcd");
  auto src = openFrameSource(test::sharedData("pcl-five-people/five_people.pcd"));
  Frame f;
  ASSERT_TRUE(src->next(f));
  // PCL's unit-test setting through the configuration.
  DetectorOptions pcl;
  pcl.classifier = ImageClassifier::Pcl;
  pcl.svm_file = test::sharedData("pcl-people-svm/trainedLinearSVMForPeopleDetectionWithHOG.yaml");
  GroundOptions given;
  given.mode = GroundMode::Fixed;
  setOption(given, "ground", "coefficients", "-0.0103586,0.997011,0.0765573,-1.26614");
  for (const auto& [d, g, what] : {std::make_tuple(pcl, given, "PCL setting, given ground"),
                                   std::make_tuple(pcl, GroundOptions(), "PCL SVM, automatic ground"),
                                   std::make_tuple(DetectorOptions(), given, "defaults, given ground"),
                                   std::make_tuple(DetectorOptions(), GroundOptions(), "defaults, automatic ground")}) {
    PeopleDetector det(d, g);
    const DetectionResult r = det.detect(f);
    EXPECT_EQ(r.frame.detections.size(), 5u) << what;
  }
}

TEST(PeopleDetector, RealNegativesAndFreiburgDepthOnly) {
  RGBDP_REQUIRE_SHARED("kinect-negatives");
  {
    auto src = openFrameSource(test::sharedData("kinect-negatives"));
    Frame f;
    PeopleDetector det;
    int frames = 0;
    while (src->next(f)) {
      EXPECT_TRUE(det.detect(f).frame.detections.empty()) << f.source;
      ++frames;
    }
    EXPECT_EQ(frames, 3);
    // The camera looks 46 degrees down at the floor: with the tilt limit raised the ground is found,
    // and still nobody is there.
    GroundOptions steep;
    steep.max_tilt_deg = 60;
    PeopleDetector det2(DetectorOptions(), steep);
    auto again = openFrameSource(test::sharedData("kinect-negatives"));
    while (again->next(f)) {
      const DetectionResult r = det2.detect(f);
      ASSERT_TRUE(r.ground.plane.has_value()) << r.ground.reason;
      EXPECT_NEAR(r.ground.plane->offset(), 0.71, 0.05);
      EXPECT_TRUE(r.frame.detections.empty()) << f.source;
    }
  }
  RGBDP_REQUIRE_SHARED("freiburg-rgbd-people/seq0_0000_0.pgm");
  SourceOptions so;
  so.rotate90 = true;
  auto src = openFrameSource(test::sharedData("freiburg-rgbd-people/seq0_0000_0.pgm"), so);
  Frame f;
  ASSERT_TRUE(src->next(f));
  EXPECT_FALSE(f.hasColor());
  PeopleDetector det;
  const DetectionResult r = det.detect(f);
  EXPECT_FALSE(r.image_used);

  ASSERT_TRUE(r.ground.plane.has_value()) << r.ground.reason;
  EXPECT_GE(r.frame.detections.size(), 2u);
  EXPECT_LE(r.frame.detections.size(), 3u);
}

}  // namespace
}  // namespace rgbd_people::detect
