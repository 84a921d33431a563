// Detection + tracking on generated scenes (track::TrackingPipeline on sim::World): identities
// through a crossing, the world frame of a moving robot, bad input through the pipeline, and the
// MOT evaluation of the tracker's output against the ground truth. QVGA (resolution_scale 0.5).
#include "rgbd_people/config/config.h"
#include "rgbd_people/pipeline/tracking_pipeline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "rgbd_people/eval/mot_eval.h"
#include "rgbd_people/sim/scenario.h"
#include "rgbd_people/sim/world.h"

namespace rgbd_people::track {
namespace {

Config smallConfig() {
  Config c;
  c.sensor.resolution_scale = 0.5;
  return c;
}

struct SceneRun {
  std::vector<TrackFrame> tracks;
  std::vector<FrameTruth> truth;
  std::vector<PipelineResult> results;  // without the detection images
  std::vector<std::string> log;
};

// Runs a scenario (YAML text) through the world and the pipeline.
SceneRun runScenario(const std::string& yaml, const Config& config, std::uint64_t seed) {
  SceneRun run;
  sim::World world(sim::parseScenario(yaml, "test.yaml"), config, seed);
  TrackingPipeline pipeline(config);
  pipeline.setLogger([&run](const std::string& m) { run.log.push_back(m); });
  sim::WorldFrame wf;
  while (world.next(wf)) {
    PipelineResult r = pipeline.process(wf.sensor.frame);
    wf.truth.index = wf.sensor.frame.index;
    run.tracks.push_back(r.tracks);
    run.truth.push_back(wf.truth);
    r.detection.candidates.clear();
    run.results.push_back(std::move(r));
  }
  return run;
}

// The validated (or occluded) track nearest to a ground-plane point, within max_distance; -1 if none.
int nearestTrack(const TrackFrame& f, const Eigen::Vector2d& xy, double max_distance) {
  int id = -1;
  double best = max_distance;
  for (const Track& t : f.tracks) {
    if (t.state != TrackState::Validated && t.state != TrackState::Occluded) continue;
    const double d = (t.world_xyz.head<2>() - xy).norm();
    if (d <= best) {
      best = d;
      id = t.id;
    }
  }
  return id;
}

const PersonTruth* person(const FrameTruth& t, int id) {
  for (const PersonTruth& p : t.persons)
    if (p.id == id) return &p;
  return nullptr;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const std::string& l : lines) s += "  " + l + "\n";
  return s;
}

// Two people in different clothes walk towards each other on paths crossing in an X in front of a
// still robot (at (0.5, 0) looking along +x); the second starts 0.7 s later, so their centres pass
// 0.41 m apart (shoulders nearly touching) and each hides the other for a moment.
const char* kCrossing = R"(
name: crossing
room: lab
duration: 4.4
robot: {start: [0.5, 0.0, 0], motion: still}
people:
  - id: 1
    body: 11
    start: [3.4, -1.3, 60]
    script:
      - {walk: [[4.9, 1.4]], speed: 1.2}
  - id: 2
    body: 12
    start: [3.4, 1.3, -60]
    script:
      - {stand: 0.7}
      - {walk: [[4.9, -1.4]], speed: 1.2}
)";

TEST(TrackingPipeline, TwoPeopleCrossingKeepTheirIds) {
  const SceneRun run = runScenario(kCrossing, smallConfig(), 5);
  ASSERT_GT(run.tracks.size(), 120u);
  // The crossing: the frame where both are seen and closest to each other.
  std::size_t cross = 0;
  double closest = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < run.truth.size(); ++k) {
    const PersonTruth *a = person(run.truth[k], 1), *b = person(run.truth[k], 2);
    if (!a || !b) continue;
    const double d = (a->centroid_world.head<2>() - b->centroid_world.head<2>()).norm();
    if (d < closest) {
      closest = d;
      cross = k;
    }
  }
  ASSERT_GT(cross, 30u);
  EXPECT_LT(closest, 0.5);  // they really come close
  const std::size_t margin = 15;  // 0.5 s either side of the closest approach
  ASSERT_LT(cross + margin, run.truth.size());

  std::map<int, int> before, after;  // person -> id of the last match before / after the crossing
  std::ostringstream history;
  for (std::size_t k = 0; k < run.truth.size(); ++k) {
    history << k << ":";
    for (int pid : {1, 2}) {
      const PersonTruth* p = person(run.truth[k], pid);
      const int id = p ? nearestTrack(run.tracks[k], p->centroid_world.head<2>(), 0.4) : -2;
      history << " " << id;
      if (id < 0) continue;
      if (k + margin < cross) before[pid] = id;
      if (k > cross + margin) after[pid] = id;
    }
    history << " |";
    for (const Track& t : run.tracks[k].tracks)
      history << " " << t.id << toString(t.state)[0] << "(" << t.world_xyz.x() << "," << t.world_xyz.y() << ")";
    history << "\n";
  }
  std::set<int> validated;
  for (const TrackFrame& f : run.tracks)
    for (const Track& t : f.tracks)
      if (t.state == TrackState::Validated) validated.insert(t.id);
  const std::string detail = "crossing at frame " + std::to_string(cross) + " (" + std::to_string(closest) +
                             " m)\nframe: person1 person2 | tracks\n" + history.str();
  ASSERT_EQ(before.count(1), 1u) << detail;
  ASSERT_EQ(before.count(2), 1u) << detail;
  ASSERT_EQ(after.count(1), 1u) << detail;
  ASSERT_EQ(after.count(2), 1u) << detail;
  EXPECT_NE(before[1], before[2]) << detail;
  EXPECT_EQ(after[1], before[1]) << detail;
  EXPECT_EQ(after[2], before[2]) << detail;
  EXPECT_EQ(validated.size(), 2u) << detail;
}

// A person stands 4 m ahead of a robot that drives 1.5 m towards it at 0.5 m/s.
const char* kApproach = R"(
name: approach
room: lab
duration: 3.0
robot: {start: [0.5, 0.0, 0], motion: translation, speed: 0.5}
people:
  - id: 1
    start: [4.5, 0.3, 180]
    script:
      - {stand: 3.0}
)";

TEST(TrackingPipeline, MovingRobotTracksInTheWorldFrame) {
  Config odo = smallConfig();
  odo.tracker.world_frame = WorldFrameMode::Odometry;
  const SceneRun a = runScenario(kApproach, odo, 2);
  ASSERT_EQ(a.truth.size(), 90u);
  // The robot did move: 1.3 m or more over the run.
  const double driven = (a.results.back().world_from_camera.translation() - a.results.front().world_from_camera.translation())
                            .head<2>()
                            .norm();
  EXPECT_GT(driven, 1.3);
  std::size_t checked = 0;
  double worst = 0;
  std::set<int> ids;
  for (std::size_t k = 0; k < a.truth.size(); ++k) {
    EXPECT_EQ(a.results[k].world_source, WorldSource::Odometry);
    const PersonTruth* p = person(a.truth[k], 1);
    ASSERT_NE(p, nullptr) << "frame " << k;
    for (const Track& t : a.tracks[k].tracks) {
      if (t.state != TrackState::Validated) continue;
      ids.insert(t.id);
      worst = std::max(worst, (t.world_xyz.head<2>() - p->centroid_world.head<2>()).norm());
      ++checked;
    }
  }
  EXPECT_GT(checked, 80u);
  EXPECT_LT(worst, 0.3);
  EXPECT_EQ(ids.size(), 1u);

  // In the ground frame (the floor below the camera of each frame) the same person seems to come
  // towards the robot by about the distance driven.
  Config ground = smallConfig();
  ground.tracker.world_frame = WorldFrameMode::Ground;
  const SceneRun g = runScenario(kApproach, ground, 2);
  std::vector<Eigen::Vector2d> path;
  for (const TrackFrame& f : g.tracks)
    for (const Track& t : f.tracks)
      if (t.state == TrackState::Validated) path.push_back(t.world_xyz.head<2>());
  ASSERT_GT(path.size(), 80u);
  EXPECT_GT((path.back() - path.front()).norm(), 1.0);
  EXPECT_EQ(g.results.back().world_source, WorldSource::Ground);
}

// One person walks across the room in front of a still robot.
const char* kWalkAcross = R"(
name: walk-across
room: lab
duration: 3.0
robot: {start: [0.5, 0.0, 0], motion: still}
people:
  - id: 1
    start: [4.0, -1.5, 90]
    script:
      - {walk: [[4.0, 1.6]], speed: 1.2}
)";

TEST(TrackingPipeline, MotEvaluationOfAnEasySceneIsGood) {
  const SceneRun run = runScenario(kWalkAcross, smallConfig(), 3);
  const std::vector<eval::MotFrame> frames = eval::motFramesFromTracks(run.tracks, run.truth, 0.3);
  ASSERT_EQ(frames.size(), run.truth.size());
  eval::MotOptions o2, o3;
  o3.mode = eval::MotMode::Position3D;
  const eval::MotMetrics m2 = eval::computeMetrics(eval::accumulate(frames, o2, "walk-across"));
  const eval::MotMetrics m3 = eval::computeMetrics(eval::accumulate(frames, o3, "walk-across"));
  EXPECT_GT(m2.objects, 60u);
  EXPECT_GT(m2.mota, 0.5) << "fp " << m2.fp << " fn " << m2.fn << " idsw " << m2.idsw;
  EXPECT_GT(m3.mota, 0.5) << "fp " << m3.fp << " fn " << m3.fn << " idsw " << m3.idsw;
  EXPECT_LT(m3.motp, 0.2);
  EXPECT_EQ(m3.idsw, 0u);
  EXPECT_GT(m2.motp_iou, 0.5);
}

// A person standing 3 m ahead; the frames are generated once and then corrupted one by one.
const char* kStanding = R"(
name: standing
room: lab
duration: 1.0
robot: {start: [0.5, 0.0, 0], motion: still}
people:
  - id: 1
    start: [3.5, 0.0, 180]
    script:
      - {stand: 1.0}
)";

std::vector<Frame> standingFrames(const Config& config) {
  sim::World world(sim::parseScenario(kStanding, "standing.yaml"), config, 4);
  std::vector<Frame> frames;
  sim::WorldFrame wf;
  while (world.next(wf)) {
    Frame f = wf.sensor.frame;
    f.color = f.color.clone();
    f.depth = f.depth.clone();
    f.points = f.points.clone();
    frames.push_back(std::move(f));
  }
  return frames;
}

Frame emptied(const Frame& f) {
  Frame e = f;
  e.depth = cv::Mat(f.depth.size(), f.depth.type(), cv::Scalar::all(std::numeric_limits<double>::quiet_NaN()));
  e.points = cv::Mat();
  e.color = cv::Mat(f.color.size(), f.color.type(), cv::Scalar::all(0));
  return e;
}

int onlyValidatedId(const TrackFrame& f) {
  int id = -1, n = 0;
  for (const Track& t : f.tracks)
    if (t.state == TrackState::Validated || t.state == TrackState::Occluded) {
      id = t.id;
      ++n;
    }
  return n == 1 ? id : -n - 1;
}

TEST(TrackingPipeline, EmptyFirstFrameHasNoGroundAndIsLogged) {
  Config c = smallConfig();
  c.tracker.world_frame = WorldFrameMode::Ground;
  const std::vector<Frame> frames = standingFrames(c);
  ASSERT_GE(frames.size(), 20u);
  TrackingPipeline pipeline(c);
  std::vector<std::string> log;
  pipeline.setLogger([&log](const std::string& m) { log.push_back(m); });
  Frame e = emptied(frames[0]);
  e.source = "bag/frame_000000";
  const PipelineResult r = pipeline.process(e);
  EXPECT_FALSE(r.world_known);
  EXPECT_TRUE(r.tracks.tracks.empty());
  EXPECT_TRUE(r.detection.frame.detections.empty());
  // The missing ground is in r.detection.ground (the commands' GroundReport says it), not logged twice.
  ASSERT_EQ(log.size(), 1u) << joined(log);
  EXPECT_EQ(log[0], "bag/frame_000000: no valid depth in this frame (empty frame)");
  EXPECT_EQ(r.detection.ground.status, detect::GroundStatus::NotFound);
  // The stream goes on normally afterwards.
  for (std::size_t k = 1; k < frames.size(); ++k) pipeline.process(frames[k]);
  EXPECT_EQ(pipeline.tracker().stats().tracks_created, 1u);
  EXPECT_EQ(log.size(), 1u) << joined(log);
}

TEST(TrackingPipeline, BadInputIsLoggedAndTracksSurvive) {
  Config c = smallConfig();
  c.tracker.world_frame = WorldFrameMode::SensorPose;
  const std::vector<Frame> frames = standingFrames(c);
  ASSERT_GE(frames.size(), 25u);
  TrackingPipeline pipeline(c);
  std::vector<std::string> log;
  pipeline.setLogger([&log](const std::string& m) { log.push_back(m); });
  const Tracker& tracker = pipeline.tracker();

  std::size_t k = 0;
  for (; k < 8; ++k) pipeline.process(frames[k]);
  const int id = onlyValidatedId(pipeline.tracker().predicted(frames[k].stamp));
  ASSERT_GT(id, 0) << "no single validated track after 8 frames";
  ASSERT_TRUE(log.empty()) << joined(log);

  // An empty frame (all depth NaN, nobody): the track is only predicted, not seen.
  {
    const PipelineResult r = pipeline.process(emptied(frames[k++]));
    EXPECT_TRUE(r.world_known);
    EXPECT_TRUE(r.detection.frame.detections.empty());
    EXPECT_EQ(onlyValidatedId(r.tracks), id);
    ASSERT_EQ(r.tracks.tracks.size(), 1u);
    EXPECT_FALSE(r.tracks.tracks[0].visible);
    // At most one line for it. Today there is none when the frame has a pose (an empty view is not
    // an error for the tracker); issue 5 asks for one, so a line is allowed here.
    EXPECT_LE(log.size(), 1u) << joined(log);
    log.clear();
  }
  pipeline.process(frames[k++]);

  // A frame without sensor pose and odometry under world_frame sensor_pose.
  {
    Frame f = frames[k++];
    f.sensor_pose.reset();
    f.odometry.reset();
    f.source = "bag/frame_000010";
    const PipelineResult r = pipeline.process(f);
    EXPECT_FALSE(r.world_known);
    EXPECT_FALSE(r.input.has_value());
    EXPECT_EQ(onlyValidatedId(r.tracks), id);
    EXPECT_EQ(r.tracks.frame, f.index);
    ASSERT_EQ(log.size(), 1u) << joined(log);
    EXPECT_EQ(log[0], "bag/frame_000010: the frame has no sensor pose (tracker.world_frame is sensor_pose); tracks only predicted (not repeated for later frames)");
    log.clear();
  }
  pipeline.process(frames[k++]);

  // Detections with NaN in a TrackerInput: dropped one by one, the good one still associated.
  {
    PipelineResult r = pipeline.process(frames[k++]);
    ASSERT_TRUE(r.input.has_value());
    TrackerInput in = *r.input;
    ASSERT_EQ(in.detections.detections.size(), 1u);
    const Detection good = in.detections.detections[0];
    Detection bad_position = good, bad_confidence = good;
    bad_position.camera_xyz.x() = std::numeric_limits<double>::quiet_NaN();
    bad_confidence.confidence = std::numeric_limits<double>::infinity();
    in.detections.detections = {bad_position, good, bad_confidence};
    in.detections.stamp = frames[k].stamp - 0.5 / 30.0;
    in.detections.frame = 1000;
    const TrackFrame out = pipeline.tracker().update(in);
    EXPECT_EQ(tracker.stats().invalid_detections, 2u);
    EXPECT_EQ(onlyValidatedId(out), id);
    ASSERT_EQ(out.tracks.size(), 1u);
    EXPECT_TRUE(out.tracks[0].visible);
    ASSERT_EQ(log.size(), 2u) << joined(log);
    EXPECT_EQ(log[0], "frame 1000: detection 0 has a non-finite position or confidence; dropped");
    EXPECT_EQ(log[1], "frame 1000: detection 2 has a non-finite position or confidence; dropped");
    log.clear();
  }

  // Time going backwards: the older frame is dropped, the tracks come back unchanged.
  {
    pipeline.process(frames[k]);
    const std::vector<Track> before = tracker.tracks();
    const double last = tracker.lastStamp();
    const PipelineResult r = pipeline.process(frames[k - 3]);
    EXPECT_EQ(tracker.stats().late_frames, 1u);
    EXPECT_EQ(tracker.lastStamp(), last);
    ASSERT_EQ(r.tracks.tracks.size(), before.size());
    EXPECT_EQ(r.tracks.tracks[0].id, id);
    EXPECT_EQ(r.tracks.tracks[0].world_xyz, before[0].world_xyz);
    ASSERT_EQ(log.size(), 1u) << joined(log);
    std::ostringstream expected;
    expected << "frame " << frames[k - 3].index << ": time stamp " << frames[k - 3].stamp
             << " s is older than the last processed " << last;
    EXPECT_EQ(log[0].rfind(expected.str(), 0), 0u) << log[0];
    EXPECT_NE(log[0].find("frame dropped"), std::string::npos) << log[0];
    log.clear();
    ++k;
  }

  // The sensor stops for 5 s and comes back: the gap is logged, the tracks are predicted across it.
  {
    Frame f = frames[k++];
    f.stamp += 5.0;
    const double gap = f.stamp - tracker.lastStamp();
    const PipelineResult r = pipeline.process(f);
    EXPECT_EQ(tracker.stats().gaps, 1u);
    ASSERT_EQ(log.size(), 1u) << joined(log);
    std::ostringstream expected;
    expected << "frame " << f.index << ": no input for " << gap << " s (a sensor stopped sending?)";
    EXPECT_EQ(log[0].rfind(expected.str(), 0), 0u) << log[0];
    log.clear();
    // The person never moved: after the gap the same track is found again.
    EXPECT_EQ(onlyValidatedId(r.tracks), id);
    for (; k < frames.size(); ++k) {
      Frame g = frames[k];
      g.stamp += 5.0;
      pipeline.process(g);
    }
    EXPECT_EQ(onlyValidatedId(pipeline.tracker().predicted(tracker.lastStamp())), id);
    EXPECT_TRUE(log.empty()) << joined(log);
  }
  EXPECT_EQ(tracker.stats().tracks_created, 1u);
}

}  // namespace
}  // namespace rgbd_people::track
