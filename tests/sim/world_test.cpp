// Scenarios and the world in motion: built-ins, scenario files, determinism, ground-truth consistency.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <cmath>
#include <fstream>
#include <map>
#include <set>

#include "rgbd_people/core/error.h"
#include "rgbd_people/io/recording.h"
#include "rgbd_people/sim/motion.h"
#include "rgbd_people/sim/scenario.h"
#include "rgbd_people/sim/sensor.h"
#include "rgbd_people/sim/tracker_skeleton.h"
#include "rgbd_people/sim/truth.h"
#include "rgbd_people/sim/world.h"
#include "support/test_support.h"

namespace rgbd_people::sim {
namespace {

using test::errorOf;

sim::WorldOptions smallConfig() {
  sim::WorldOptions c;
  c.sensor.resolution_scale = 0.5;  // QVGA: fast tests
  return c;
}

TEST(Scenario, EveryBuiltinIsValidAndListed) {
  const auto list = builtinScenarios();
  EXPECT_EQ(list.size(), 4u + 5u * 4u + 3u + 1u + 4u);  // ktp, situations, reid, actions, mount
  std::set<std::string> names;
  for (const auto& [name, description] : list) {
    EXPECT_FALSE(description.empty());
    names.insert(name);
    const Scenario s = builtinScenario(name, 3);
    EXPECT_EQ(s.name, name);
    EXPECT_GT(s.duration, 3.0) << name;
    EXPECT_FALSE(s.people.empty()) << name;
  }
  for (const char* motion : {"still", "translation", "rotation", "arc"})
    for (const char* sit : {"back-and-forth", "random-walk", "side-by-side", "running", "group"})
      EXPECT_TRUE(names.count(std::string("ktp-") + sit + "-" + motion)) << sit << " " << motion;
  const std::string unknown = errorOf([] { builtinScenario("ktp-dancing-still"); });
  EXPECT_NE(unknown.find("unknown built-in scenario"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("reid-a"), std::string::npos) << "the message lists the names";
}

TEST(Scenario, KtpSituationsHaveTheThesisPeopleCounts) {
  auto count = [](const std::string& n) { return builtinScenario(n, 1).people.size(); };
  EXPECT_EQ(count("ktp-back-and-forth-still"), 1u);
  EXPECT_EQ(count("ktp-random-walk-still"), 3u);
  EXPECT_EQ(count("ktp-side-by-side-still"), 2u);
  EXPECT_EQ(count("ktp-running-still"), 1u);
  EXPECT_EQ(count("ktp-group-still"), 5u);
  EXPECT_EQ(count("ktp-arc"), 12u);
  EXPECT_EQ(builtinScenario("ktp-group-still", 1, 7).people.size(), 7u);
  EXPECT_EQ(builtinScenario("actions", 1, 4).people.size(), 4u);
  EXPECT_NE(errorOf([] { builtinScenario("ktp-running-still", 1, 3); }).find("fixed"), std::string::npos);
  // The robot motion is the suffix; the random walk depends on the seed.
  EXPECT_EQ(builtinScenario("ktp-back-and-forth-arc").robot.motion, RobotScript::Motion::Arc);
  EXPECT_NE(scenarioToYaml(builtinScenario("ktp-random-walk-still", 1)),
            scenarioToYaml(builtinScenario("ktp-random-walk-still", 2)));
  EXPECT_EQ(scenarioToYaml(builtinScenario("ktp-random-walk-still", 2)),
            scenarioToYaml(builtinScenario("ktp-random-walk-still", 2)));
}

TEST(Scenario, YamlRoundTripOfEveryBuiltin) {
  for (const auto& [name, d] : builtinScenarios()) {
    const Scenario s = builtinScenario(name, 5);
    const std::string yaml = scenarioToYaml(s);
    const Scenario back = parseScenario(yaml, name + ".yaml");
    EXPECT_EQ(scenarioToYaml(back), yaml) << name;
    ASSERT_EQ(back.people.size(), s.people.size());
    EXPECT_NEAR(back.duration, s.duration, 1e-4);
    EXPECT_EQ(back.robot.motion, s.robot.motion);
    EXPECT_EQ(back.faces, s.faces) << name;
    for (std::size_t i = 0; i < s.people.size(); ++i) {
      EXPECT_EQ(back.people[i].steps.size(), s.people[i].steps.size());
      EXPECT_EQ(back.people[i].leave, s.people[i].leave);
    }
  }
}

TEST(Scenario, FileErrorsNameTheFileAndTheKey) {
  auto err = [](const std::string& yaml) { return errorOf([&] { parseScenario(yaml, "my.yaml"); }); };
  EXPECT_EQ(err("people: [{script: [{dance: 1}]}]"),
            "my.yaml: people[0].script[0]: needs exactly one of walk, run, stand, turn, action");
  EXPECT_EQ(err("duration: -1"), "my.yaml: duration: must be positive, got -1");
  EXPECT_EQ(err("colour: red"), "my.yaml: colour: unknown key");
  EXPECT_EQ(err("people: [{script: [{action: juggle}]}]"),
            "my.yaml: person 1: step 1 (action): unknown action 'juggle'");
  EXPECT_EQ(err("people: [{id: 2}, {id: 2}]"), "my.yaml: person 2: duplicate id");
  EXPECT_EQ(err("robot: {motion: fly}"), "my.yaml: robot.motion: expected still, translation, rotation or arc, got 'fly'");
  EXPECT_EQ(err("people: [{script: [{walk: [[1, .nan]]}]}]"), "my.yaml: people[0].script[0].walk[0][1]: must be finite, got '.nan'");
  EXPECT_NE(err("people: [").find("not valid YAML"), std::string::npos);
  EXPECT_EQ(err("faces: maybe"), "my.yaml: faces: expected true or false");
  EXPECT_TRUE(parseScenario("faces: true", "my.yaml").faces);
  EXPECT_TRUE(builtinScenario("reid-a", 1).faces);
  EXPECT_EQ(errorOf([] { loadScenario("/nonexistent/x.yaml"); }), "/nonexistent/x.yaml: cannot open scenario file");
  // The example file of docs/simulator.md parses.
  const Scenario ex = loadScenario(test::sourcePath("data/scenarios/example.yaml"));
  EXPECT_EQ(ex.people.size(), 2u);
}

TEST(World, DeterministicBySeed) {
  const Scenario s = builtinScenario("ktp-side-by-side-translation", 1);
  World a(s, smallConfig(), 9, 4), b(s, smallConfig(), 9, 4), c(s, smallConfig(), 10, 4);
  WorldFrame fa, fb, fc;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(a.next(fa));
    ASSERT_TRUE(b.next(fb));
    ASSERT_TRUE(c.next(fc));
  }
  EXPECT_FALSE(a.next(fa));
  cv::Mat diff;
  cv::compare(fa.sensor.frame.depth, fb.sensor.frame.depth, diff, cv::CMP_NE);  // NaN != NaN: compare finite
  cv::Mat finite_a = fa.sensor.frame.depth == fa.sensor.frame.depth;
  cv::Mat finite_b = fb.sensor.frame.depth == fb.sensor.frame.depth;
  EXPECT_EQ(cv::countNonZero(finite_a != finite_b), 0);
  EXPECT_EQ(cv::countNonZero(diff & finite_a), 0);
  EXPECT_EQ(cv::norm(fa.sensor.frame.color, fb.sensor.frame.color, cv::NORM_L1), 0.0);
  EXPECT_GT(cv::norm(fa.sensor.frame.color, fc.sensor.frame.color, cv::NORM_L1), 0.0);
  EXPECT_NE(a.people()[0].shape.height, c.people()[0].shape.height);
  // Rewinding gives the same frames again.
  a.rewind();
  for (int i = 0; i < 4; ++i) a.next(fa);
  EXPECT_EQ(cv::norm(fa.sensor.frame.color, fb.sensor.frame.color, cv::NORM_L1), 0.0);
}

/// Checks the ground truth of one frame against the images it came with.
void checkTruth(const WorldFrame& f, const World& w) {
  const Intrinsics& in = f.sensor.frame.depth_intrinsics;
  const cv::Mat& mask = f.sensor.person;
  const SensorOptions& so = w.config().sensor;
  for (const PersonTruth& p : f.truth.persons) {
    SCOPED_TRACE("frame " + std::to_string(f.truth.index) + " person " + std::to_string(p.id));
    ASSERT_GT(p.box.area(), 0.0);
    // Head and centroid: world and camera agree with the frame's pose.
    const Pose T = *f.sensor.frame.sensor_pose;
    EXPECT_LT((T * p.head_camera - p.head_world).norm(), 1e-9);
    EXPECT_LT((T * p.centroid_camera - p.centroid_world).norm(), 1e-9);
    EXPECT_GT(p.head_world.z() - p.centroid_world.z(), 0.3);
    // The projected head lies inside its box (when in front of the camera and in the image).
    const Eigen::Vector2d h = in.project(p.head_camera);
    if (h.x() >= 0 && h.x() < in.width && h.y() >= 0 && h.y() < in.height) {
      EXPECT_GE(h.x(), p.box.x - 1e-6);
      EXPECT_LE(h.x(), p.box.x + p.box.width + 1e-6);
      EXPECT_NEAR(h.y(), p.box.y, 1e-6);
    }
    // The person mask matches the box: most of the person's visible pixels lie inside it.
    int inside = 0, total = 0;
    double err2 = 0, model2 = 0;
    int depth_n = 0;
    for (int v = 0; v < mask.rows; ++v)
      for (int u = 0; u < mask.cols; ++u) {
        if (mask.at<std::uint16_t>(v, u) != p.id) continue;
        ++total;
        if (p.box.contains(cv::Point2d(u + 0.5, v + 0.5))) ++inside;
        // The measured depth at a visible body pixel is the rendered body's distance within the model.
        const float z = f.sensor.frame.depth.at<float>(v, u), t = f.sensor.true_depth.at<float>(v, u);
        if (std::isfinite(z) && std::isfinite(t)) {
          const double sd = depthErrorStd(t, so);
          err2 += (z - t) * (z - t);
          model2 += sd * sd;
          ++depth_n;
          EXPECT_LT(std::abs(z - t), 6 * sd + 1e-3) << u << "," << v;
        }
      }
    ASSERT_GT(total, 0);
    if (!p.occluded && total > 200) {
      EXPECT_GT(double(inside) / total, 0.85) << "mask outside the KTP box (arms reach out of it a little)";
    }
    if (depth_n > 100) {
      EXPECT_NEAR(std::sqrt(err2 / depth_n), std::sqrt(model2 / depth_n), 0.35 * std::sqrt(model2 / depth_n));
    }
    // Joints lie inside the body (true skeleton, camera frame).
    ASSERT_TRUE(p.skeleton.has_value());
    EXPECT_EQ(p.skeleton->person_id, p.id);
    EXPECT_EQ(p.skeleton->trackedCount(), p.skeleton->size());
  }
}

TEST(World, GroundTruthIsConsistentWithTheImages) {
  for (const char* name : {"ktp-group-still", "ktp-side-by-side-rotation"}) {
    SCOPED_TRACE(name);
    World w(builtinScenario(name, 2), smallConfig(), 2);
    WorldFrame f;
    int checked = 0, occluded = 0;
    while (w.next(f)) {
      if (f.truth.index % 15 != 0) continue;
      checkTruth(f, w);
      checked += int(f.truth.persons.size());
      for (const auto& p : f.truth.persons) occluded += p.occluded;
    }
    EXPECT_GT(checked, 10);
    if (std::string(name) == "ktp-group-still") {
      EXPECT_GT(occluded, 3) << "a group occludes itself";
    }
  }
}

TEST(World, TrackerSkeletonsAsAKinectWouldReportThem) {
  // One person walks up to the robot, turns on the spot and walks away: the reported skeleton exists
  // only within the tracker's range, is noisy, and is mirrored left-right while the person faces away.
  World w(builtinScenario("reid-a", 1, 1), smallConfig(), 1);
  WorldFrame f;
  int near_frames = 0, near_reported = 0, far_reported = 0, away = 0, away_flipped = 0, facing = 0, facing_flipped = 0;
  while (w.next(f)) {
    for (const PersonTruth& p : f.truth.persons) {
      const double z = (*p.skeleton)[KinectJoint::HipCenter].position.z();
      const bool in_image = p.box.x > 1 && p.box.y > 1 && p.box.x + p.box.width < 319 && p.box.y + p.box.height < 239;
      if (z > 4.2) far_reported += p.tracker_skeleton.has_value();
      if (z > 1.5 && z < 3.8 && p.visible_fraction > 0.9 && in_image) {
        ++near_frames;
        near_reported += p.tracker_skeleton.has_value();
      }
      if (!p.tracker_skeleton) continue;
      const auto& truth = *p.skeleton;
      const auto& rep = *p.tracker_skeleton;
      EXPECT_EQ(rep.person_id, p.id);
      const bool flipped = (rep[KinectJoint::ShoulderLeft].position - truth[KinectJoint::ShoulderRight].position).norm() <
                           (rep[KinectJoint::ShoulderLeft].position - truth[KinectJoint::ShoulderLeft].position).norm();
      if (facingAway(truth)) {
        ++away;
        away_flipped += flipped;
      } else {
        ++facing;
        facing_flipped += flipped;
      }
      EXPECT_GT((rep[KinectJoint::Head].position - truth[KinectJoint::Head].position).norm(), 0.0) << "noise";
    }
  }
  EXPECT_GT(near_frames, 30);
  EXPECT_GT(near_reported, 0.8 * near_frames);
  EXPECT_EQ(far_reported, 0);
  EXPECT_GT(away, 10);
  EXPECT_GT(facing, 10);
  EXPECT_GT(away_flipped, 0.9 * away);
  EXPECT_LT(facing_flipped, 0.1 * facing + 1);
}

TEST(World, JointsLieInsideTheBody) {
  World w(builtinScenario("ktp-random-walk-still", 4), smallConfig(), 4, 120);
  WorldFrame f;
  while (w.next(f)) {
    if (f.truth.index % 20 != 5) continue;
    const Pose T = *f.sensor.frame.sensor_pose;
    // Rebuild the bodies to measure the distance of each joint to its own body.
    for (const PersonTruth& p : f.truth.persons) {
      const WorldPerson* wp = nullptr;
      for (const auto& q : w.people())
        if (q.id == p.id) wp = &q;
      ASSERT_NE(wp, nullptr);
      double worst = 0;
      for (std::size_t j = 0; j < p.skeleton->size(); ++j) {
        const Eigen::Vector3d x = T * (*p.skeleton)[j].position;
        // The head top is the highest point; every joint is below it and near the body's axis.
        EXPECT_LT(x.z(), p.head_world.z() + 1e-6);
        const double horizontal = (x - p.centroid_world).head<2>().norm();
        worst = std::max(worst, horizontal);
      }
      EXPECT_LT(worst, 0.6 * wp->shape.height) << "joint far from the body";
    }
  }
}

TEST(World, JointsAreInsideTheRenderedPrimitives) {
  // A standing person: every Kinect joint is inside (or within 2 cm of) one of its primitives.
  const BodyShape shape = BodyShape::standard(1.8);
  std::mt19937 rng(3);
  const Clothing c = Clothing::sample(rng);
  for (double t : {0.0, 0.4, 0.9}) {
    const BodyPose pose = locomotionPose(shape, Gait::forSpeed(shape, 1.3), t);
    const std::vector<Primitive> prims = bodyPrimitives(shape, c, pose, 1);
    const Skeleton sk = skeletonKinect20(shape, pose);
    for (std::size_t j = 0; j < sk.size(); ++j) {
      double best = 1e9;
      for (const Primitive& p : prims) best = std::min(best, distanceToPrimitive(p, sk[j].position));
      EXPECT_LT(best, 0.02) << Skeleton::jointName(JointSet::Kinect20, j) << " at t=" << t;
    }
  }
}

TEST(World, RobotMotionsFollowTheKtpSpeeds) {
  const double dt = 0.1;
  auto speed = [&](const World& w, double t) {
    const Pose a = w.robotPose(t), b = w.robotPose(t + dt);
    const double v = (b.translation() - a.translation()).norm() / dt;
    const Eigen::AngleAxisd r(a.linear().transpose() * b.linear());
    return std::make_pair(v, r.angle() / dt);
  };
  const sim::WorldOptions c = smallConfig();
  World still(builtinScenario("ktp-running-still"), c, 1, 2), tr(builtinScenario("ktp-running-translation"), c, 1, 2),
      rot(builtinScenario("ktp-running-rotation"), c, 1, 2), arc(builtinScenario("ktp-running-arc"), c, 1, 2);
  EXPECT_NEAR(speed(still, 1.0).first, 0.0, 1e-9);
  EXPECT_NEAR(speed(tr, 1.0).first, 0.15, 1e-6);
  EXPECT_NEAR(speed(tr, 1.0).second, 0.0, 1e-6);
  EXPECT_NEAR(speed(rot, 1.0).second, 0.11, 1e-6);
  EXPECT_NEAR(speed(rot, 1.0).first, 0.0, 1e-6);
  EXPECT_NEAR(speed(arc, 1.0).first, 0.15, 1e-3);
  EXPECT_NEAR(speed(arc, 1.0).second, 0.11, 1e-3);
  // Back and forth inside the room: translation never leaves [start, start + 1.5 m].
  for (double t = 0; t < 60; t += 0.5) {
    const double x = tr.robotPose(t).translation().x();
    EXPECT_GE(x, 0.5 - 1e-9);
    EXPECT_LE(x, 2.0 + 1e-9);
    EXPECT_LE(std::abs(Eigen::AngleAxisd(rot.robotPose(t).linear()).angle()), 0.5 + 1e-9);
  }
}

TEST(World, OdometryDriftsAndCameraPoseIsTheTruth) {
  World w(builtinScenario("ktp-back-and-forth-arc"), smallConfig(), 1, 150);
  WorldFrame f;
  double last_drift = 0;
  while (w.next(f)) {
    const Pose expected = cameraPoseOnRobot(f.robot_pose, w.config().sensor);
    EXPECT_LT((f.sensor.frame.sensor_pose->matrix() - expected.matrix()).norm(), 1e-12);
    ASSERT_TRUE(f.sensor.frame.odometry.has_value());
    last_drift = f.sensor.frame.odometry->translation().norm();
  }
  EXPECT_GT(last_drift, 0.0);
}

TEST(World, PeopleAreAbsentBeforeTheyEnterAndAfterTheyLeave) {
  const Scenario s = builtinScenario("ktp-still", 1);
  World w(s, smallConfig(), 1);
  WorldFrame f;
  std::map<int, std::pair<std::int64_t, std::int64_t>> seen;
  while (w.next(f)) {
    if (f.truth.index % 10 != 0) continue;
    for (const auto& p : f.truth.persons) {
      auto it = seen.emplace(p.id, std::make_pair(f.truth.index, f.truth.index)).first;
      it->second.second = f.truth.index;
    }
  }
  for (const auto& p : s.people) {
    ASSERT_TRUE(seen.count(p.id)) << "person " << p.id << " never visible";
    EXPECT_GE(seen[p.id].first / 30.0, p.enter - 1e-9);
  }
  // The back-and-forth person (1) is gone before the side-by-side pair (5, 6) arrive.
  EXPECT_LT(seen[1].second, seen[5].first);
}

TEST(World, ActionsAreLabelledWithTheirFrames) {
  World w(builtinScenario("actions", 3, 2), smallConfig(), 3);
  const auto actions = w.actions();
  ASSERT_EQ(actions.size(), 30u);
  std::map<int, std::set<std::string>> labels;
  std::map<int, std::int64_t> last_end;
  for (const ActionTruth& a : actions) {
    labels[a.person].insert(a.label);
    EXPECT_LE(a.start, a.end);
    EXPECT_LT(a.end, std::int64_t(w.frameCount()));
  }
  for (int person : {1, 2}) {
    EXPECT_EQ(labels[person].size(), 15u);
    std::int64_t prev = -1;
    for (const ActionTruth& a : actions)
      if (a.person == person) {
        EXPECT_GT(a.start, prev) << "actions of one actor do not overlap";
        prev = a.end;
      }
  }
}

TEST(World, ReidSessionsKeepBodiesAndChangeClothesOnlyWhenAsked) {
  const sim::WorldOptions c = smallConfig();
  World a(builtinScenario("reid-a", 8, 3), c, 8, 1), b(builtinScenario("reid-b", 8, 3), c, 8, 1),
      cc(builtinScenario("reid-c", 8, 3), c, 8, 1);
  ASSERT_EQ(a.people().size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(a.people()[i].shape.height, b.people()[i].shape.height);
    EXPECT_EQ(a.people()[i].shape.shoulder_width, cc.people()[i].shape.shoulder_width);
    EXPECT_EQ(a.people()[i].clothing.upper.bgr, b.people()[i].clothing.upper.bgr);
    EXPECT_FALSE(a.people()[i].clothing.upper.bgr == cc.people()[i].clothing.upper.bgr &&
                 a.people()[i].clothing.lower.bgr == cc.people()[i].clothing.lower.bgr);
    // The sessions draw faces (Scenario::faces): skin, hair and face stay the person's in other clothes.
    EXPECT_TRUE(cc.people()[i].clothing.face);
    EXPECT_EQ(a.people()[i].clothing.skin.bgr, cc.people()[i].clothing.skin.bgr);
    EXPECT_EQ(a.people()[i].clothing.hair.bgr, cc.people()[i].clothing.hair.bgr);
    EXPECT_EQ(a.people()[i].clothing.hair_style, cc.people()[i].clothing.hair_style);
  }
  // Without faces every outfit draws skin and hair anew, as before (the short-term suites' worlds).
  Scenario plain = builtinScenario("reid-c", 8, 3);
  plain.faces = false;
  const World p(plain, c, 8, 1);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_FALSE(p.people()[i].clothing.face);
    EXPECT_EQ(p.people()[i].clothing.upper.bgr, cc.people()[i].clothing.upper.bgr);
  }
  EXPECT_NE(a.scene().name, b.scene().name);
  EXPECT_NE(b.scene().light.direction, a.scene().light.direction);
}

TEST(World, SourceAndRecordingRoundTrip) {
  WorldSource src(builtinScenario("ktp-side-by-side-still"), smallConfig(), 4, 12);
  EXPECT_EQ(*src.frameCount(), 12u);
  Frame frame;
  ASSERT_TRUE(src.next(frame));
  EXPECT_EQ(frame.depth.cols, 320);
  src.seek(5);
  ASSERT_TRUE(src.next(frame));
  EXPECT_EQ(frame.index, 5);
  EXPECT_EQ(src.last().truth.index, 5);
  EXPECT_NE(errorOf([&] { src.seek(13); }).find("cannot seek"), std::string::npos);

  const std::string dir = test::tempDir() + "/world_recording";
  World w(builtinScenario("actions", 1, 1), smallConfig(), 1, 45);
  std::size_t calls = 0;
  writeWorldRecording(w, dir, [&](std::size_t done, std::size_t total) {
    ++calls;
    EXPECT_EQ(total, 45u);
    EXPECT_EQ(done, calls);
  });
  RecordingSource rec(dir);
  EXPECT_EQ(*rec.frameCount(), 45u);
  EXPECT_TRUE(rec.info().has_groundtruth);
  EXPECT_EQ(rec.info().metadata.at("scenario"), "actions");
  const FrameTruth* t = rec.truth(30);
  ASSERT_NE(t, nullptr);
  ASSERT_EQ(t->persons.size(), 1u);
  EXPECT_TRUE(t->persons[0].skeleton.has_value());
  const cv::Mat mask = rec.loadTruthImage(t->person_mask);
  EXPECT_EQ(mask.type(), CV_16UC1);
  EXPECT_GT(cv::countNonZero(mask == 1), 100);
  EXPECT_FALSE(rec.actions().empty());
  // A progress callback that throws leaves nothing behind.
  const std::string dir2 = test::tempDir() + "/world_recording_aborted";
  World w2(builtinScenario("actions", 1, 1), smallConfig(), 1, 10);
  EXPECT_THROW(writeWorldRecording(w2, dir2, [](std::size_t done, std::size_t) {
                 if (done == 3) throw Error("test", "stop");
               }),
               Error);
  EXPECT_FALSE(isRecording(dir2));
}

TEST(World, TiltedFloorCarriesPeopleAndRobot) {
  // The corridor's floor is tilted: people's feet stay on it, and the camera height above the floor
  // stays the mount height.
  Scenario s;
  s.name = "tilt";
  s.room = "corridor";
  s.duration = 1.0;
  PersonScript p;
  p.id = 1;
  p.start = Eigen::Vector2d(5.0, 0.8);
  p.steps.push_back(ScriptStep{});
  p.steps.back().duration = 1.0;
  s.people.push_back(p);
  World w(s, smallConfig(), 1, 1);
  WorldFrame f;
  ASSERT_TRUE(w.next(f));
  ASSERT_EQ(f.truth.persons.size(), 1u);
  const PersonTruth& t = f.truth.persons[0];
  const double floor = w.scene().floorHeight(t.head_world.x(), t.head_world.y());
  EXPECT_GT(std::abs(floor), 0.01);
  EXPECT_NEAR(t.head_world.z() - floor, w.people()[0].shape.height, 0.03);
}

}  // namespace
}  // namespace rgbd_people::sim

// A floor that returns no depth (Scenario::floor_reflectivity, issue 27): the image rows that see
// only floor have no depth, and the scenario file keeps the setting.
TEST(World, FloorThatReturnsNoDepth) {
  rgbd_people::sim::Scenario s = rgbd_people::sim::builtinScenario("mount-h0.8-level", 1, 0);
  EXPECT_EQ(s.floor_reflectivity, 0.0);
  rgbd_people::sim::WorldOptions c;
  c.sensor.resolution_scale = 0.25;
  auto bottomRowValid = [&](const rgbd_people::sim::Scenario& sc) {
    rgbd_people::sim::World world(sc, c, 1, 1);
    rgbd_people::sim::WorldFrame f;
    EXPECT_TRUE(world.next(f));
    const cv::Mat& d = f.sensor.frame.depth;
    int valid = 0;
    for (int u = 0; u < d.cols; ++u) valid += std::isfinite(d.at<float>(d.rows - 1, u)) && d.at<float>(d.rows - 1, u) > 0;
    return double(valid) / d.cols;
  };
  EXPECT_LT(bottomRowValid(s), 0.3);  // people's legs only
  rgbd_people::sim::Scenario lit = s;
  lit.floor_reflectivity = 1.0;
  EXPECT_GT(bottomRowValid(lit), 0.9);
  const rgbd_people::sim::Scenario back = rgbd_people::sim::parseScenario(rgbd_people::sim::scenarioToYaml(s), "mount.yaml");
  EXPECT_EQ(back.floor_reflectivity, 0.0);
  EXPECT_NE(rgbd_people::test::errorOf([] { rgbd_people::sim::parseScenario("floor_reflectivity: 2\n", "bad.yaml"); }).find("floor_reflectivity"),
            std::string::npos);
}
