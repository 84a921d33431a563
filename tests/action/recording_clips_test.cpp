// Recordings with labelled actions as clip datasets (src/pipeline/action_datasets.cpp): a small generated
// recording of two actors doing two actions each.
#include "rgbd_people/pipeline/action_datasets.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <cmath>
#include <filesystem>
#include <set>

#include "rgbd_people/action/flow_methods.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/sim/motion.h"
#include "rgbd_people/sim/scenario.h"
#include "rgbd_people/sim/world.h"
#include "support/test_support.h"

namespace rgbd_people::action {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

using test::errorOf;

// Two actors 3 m in front of the camera: stand, wave, stand, kick (10 Hz, QQVGA), written once.
const std::string& recording() {
  static const std::string dir = [] {
    sim::Scenario s;
    s.name = "two-actors";
    s.room = "lab";
    s.skeleton = JointSet::Kinect20;
    for (int k = 0; k < 2; ++k) {
      sim::PersonScript p;
      p.id = k + 1;
      p.start = Eigen::Vector2d(3.0, k == 0 ? -0.55 : 0.55);
      p.start_heading = kPi;
      sim::ScriptStep stand;
      stand.kind = sim::ScriptStep::Kind::Stand;
      stand.duration = 0.6;
      sim::ScriptStep act;
      act.kind = sim::ScriptStep::Kind::Action;
      act.action = "wave";
      sim::ScriptStep act2 = act;
      act2.action = "kick";
      p.steps = {stand, act, stand, act2, stand};
      s.people.push_back(p);
    }
    s.duration = 12.0;
    s.validate();
    sim::WorldOptions config;
    config.sensor.resolution_scale = 0.25;
    config.sensor.frame_rate = 10.0;
    sim::World world(s, config, 7);
    const std::string out = test::tempDir() + "/actions_dataset/rec_a";
    sim::writeWorldRecording(world, out);
    return out;
  }();
  return dir;
}

TEST(RecordingClips, SkeletonClipsPerActionAndPerson) {
  const SkeletonDataset d = readRecordingClips(recording());
  EXPECT_EQ(d.format, "recording");
  ASSERT_EQ(d.classes, (std::vector<std::string>{"kick", "wave"}));
  ASSERT_EQ(d.clips.size(), 4u);
  std::set<int> subjects;
  for (const SkeletonClip& c : d.clips) {
    subjects.insert(c.subject);
    EXPECT_EQ(c.sequence, 0);
    EXPECT_GE(c.frames.size(), 5u) << c.name;
    for (std::size_t i = 1; i < c.frames.size(); ++i) EXPECT_GT(c.frames[i].stamp, c.frames[i - 1].stamp);
  }
  EXPECT_EQ(subjects, (std::set<int>{1, 2}));
  // Per person in time order: wave first, then kick.
  EXPECT_EQ(d.clips[0].label, 1);
  EXPECT_EQ(d.clips[1].label, 0);
  EXPECT_NE(d.clips[0].name.find("person1:wave"), std::string::npos);
  // The same through the dataset dispatcher, and a folder of recordings (two copies: other actors).
  EXPECT_EQ(readSkeletonDataset(recording(), "recording").clips.size(), 4u);
  const std::string parent = fs::path(recording()).parent_path().string();
  fs::copy(recording(), parent + "/rec_b", fs::copy_options::recursive | fs::copy_options::skip_existing);
  ASSERT_EQ(recordingFolders(parent).size(), 2u);
  const SkeletonDataset two = readRecordingClips(parent);
  ASSERT_EQ(two.clips.size(), 8u);
  std::set<int> s2;
  for (const SkeletonClip& c : two.clips) s2.insert(c.subject);
  EXPECT_EQ(s2, (std::set<int>{1, 2, 1001, 1002}));
}

TEST(RecordingClips, FlowClipsFromMasks) {
  ActionOptions o;
  std::vector<std::string> classes;
  const std::vector<ClipFeatures> clips = recordingFlowClips(recording(), "sumflow", 5, o, classes);
  ASSERT_EQ(classes, (std::vector<std::string>{"kick", "wave"}));
  ASSERT_EQ(clips.size(), 4u);
  for (const ClipFeatures& c : clips) {
    EXPECT_EQ(c.frames.rows, 5) << c.name;
    EXPECT_EQ(c.frames.cols, 3 * o.grid_x * o.grid_y * o.grid_z);
    ASSERT_EQ(c.stamps.size(), 5u);
    // The actor moves during the action: some frames have flow (rows are L2-normalized).
    int moving = 0;
    for (int r = 0; r < c.frames.rows; ++r) moving += cv::norm(c.frames.row(r)) > 0.5;
    EXPECT_GE(moving, 1) << c.name;
  }
  EXPECT_NE(errorOf([&] { recordingFlowClips(recording(), "dP", 5, o, classes); }).find("unknown flow method"),
            std::string::npos);
}

TEST(RecordingClips, ClearErrors) {
  const std::string empty = test::tempDir() + "/no_recordings";
  fs::create_directories(empty);
  EXPECT_NE(errorOf([&] { readRecordingClips(empty); }).find("neither a recording"), std::string::npos);
  EXPECT_NE(errorOf([&] { readRecordingClips(empty + "/missing"); }).find("no such dataset folder"),
            std::string::npos);
  EXPECT_TRUE(isFlowMethod("meanflow"));
  EXPECT_FALSE(isFlowMethod("body"));
}

}  // namespace
}  // namespace rgbd_people::action
