// End-to-end tests of `rgbd-people track` on a small simulated recording: the four outputs, and bad
// inputs (one-line error, exit status, existing outputs untouched).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "rgbd_people/io/jsonl.h"
#include "rgbd_people/io/mot.h"
#include "rgbd_people/sim/scenario.h"
#include "rgbd_people/sim/world.h"
#include "cli_run.h"
#include "support/test_support.h"

namespace fs = std::filesystem;
using namespace rgbd_people;

namespace {

using test::CliRun;
// 40 QVGA frames of two people walking side by side towards a still robot (they enter at about
// frame 15), written to <dir>/rec.
std::string makeRecording(const std::string& dir) {
  const std::string rec = dir + "/rec";
  sim::WorldOptions config;
  config.sensor.resolution_scale = 0.5;
  sim::World world(sim::builtinScenario("ktp-side-by-side-still", 3), config, 3, 40);
  sim::writeWorldRecording(world, rec);
  return rec;
}

}  // namespace

TEST(TrackCli, WritesTracksMotVideoAndTopView) {
  const std::string rec = makeRecording(test::tempDir());
  const std::string dir = fs::path(rec).parent_path().string() + "/out";
  fs::create_directories(dir);
  const std::string args = "-q track " + rec + " -o " + dir + "/t.jsonl --mot " + dir + "/t.txt --video " + dir +
                           "/t.mp4 --topview " + dir + "/t.png";
  const CliRun r = rgbd_people::test::runCli(args);
  ASSERT_EQ(r.status, 0) << args << "\n" << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;  // with --output nothing goes to standard output

  const std::vector<TrackFrame> frames = readTracksJsonl(dir + "/t.jsonl");
  ASSERT_EQ(frames.size(), 40u);
  std::set<int> validated;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    EXPECT_EQ(frames[k].frame, std::int64_t(k));
    for (const Track& t : frames[k].tracks) {
      EXPECT_TRUE(t.world_xyz.allFinite());
      if (t.state == TrackState::Validated) validated.insert(t.id);
    }
  }
  EXPECT_TRUE(frames.front().tracks.empty());  // nobody in view yet
  EXPECT_EQ(validated.size(), 2u);              // the two people, each with one id

  const std::vector<MotRow> mot = readMot(dir + "/t.txt");
  ASSERT_FALSE(mot.empty());
  std::set<int> mot_ids;
  for (const MotRow& row : mot) {
    mot_ids.insert(row.id);
    EXPECT_GT(row.box.width, 0.0);
    EXPECT_GT(row.box.height, 0.0);
  }
  // The MOT file holds validated tracks (occluded ones too), never the unconfirmed new ones.
  EXPECT_EQ(mot_ids, validated);

  EXPECT_GT(fs::file_size(dir + "/t.mp4"), 1000u);
  ASSERT_GT(fs::file_size(dir + "/t.png"), 1000u);
  const cv::Mat top = cv::imread(dir + "/t.png");
  EXPECT_FALSE(top.empty());
  // No temporary files are left next to the outputs.
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    (void)e;
    ++entries;
  }
  EXPECT_EQ(entries, 4u);

  // The tracker's DET curve (thesis Fig. 3.7) and the MOT metrics against the recording's truth.
  const CliRun det = rgbd_people::test::runCli("-q eval detect --tracks " + dir + "/t.jsonl --truth " + rec + " --json");
  ASSERT_EQ(det.status, 0) << det.err;
  EXPECT_NE(det.out.find("\"label\": \"t\""), std::string::npos) << det.out;
  EXPECT_NE(det.out.find("\"2d\""), std::string::npos) << det.out;
  const CliRun none = rgbd_people::test::runCli("-q eval detect --truth " + rec);
  EXPECT_NE(none.status, 0);
  EXPECT_NE(none.err.find("--detections and/or --tracks"), std::string::npos) << none.err;
}

TEST(TrackCli, WithoutOutputPrintsOneJsonLinePerFrame) {
  const CliRun r = rgbd_people::test::runCli("-q track " + makeRecording(test::tempDir()) + " --max-frames 5");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(rgbd_people::test::lineCount(r.out), 5) << r.out;
}

TEST(TrackCli, BadInputGivesOneLineErrorAndKeepsExistingOutputs) {
  const std::string dir = test::tempDir();
  const std::string rec = makeRecording(dir);
  rgbd_people::test::writeText(dir + "/file.txt", "not a folder");
  const std::string keep = "{\"keep\": true}\n";

  struct Case {
    std::string args, needle;
  } cases[] = {
      {"track " + dir + "/missing -o " + dir + "/old.jsonl --mot " + dir + "/old.txt", "missing"},
      {"track " + rec + " -o " + dir + "/file.txt/t.jsonl", "file.txt/t.jsonl"},
      {"track " + rec + " -o " + dir + "/old.jsonl --mot " + dir + "/file.txt/t.txt", "file.txt/t.txt"},
      {"track " + rec + " -o " + dir + "/old.jsonl --mot " + dir + "/old.txt --video " + dir + "/file.txt/t.mp4",
       "file.txt/t.mp4"},
      {"--set tracker.world_frame=nowhere track " + rec + " -o " + dir + "/old.jsonl --mot " + dir + "/old.txt",
       "world_frame"},
  };
  for (const Case& c : cases) {
    rgbd_people::test::writeText(dir + "/old.jsonl", keep);
    rgbd_people::test::writeText(dir + "/old.txt", keep);
    const CliRun r = rgbd_people::test::runCli(c.args);
    rgbd_people::test::expectOneLineError(r, c.args, c.needle);
    EXPECT_EQ(rgbd_people::test::readText(dir + "/old.jsonl"), keep) << c.args;
    EXPECT_EQ(rgbd_people::test::readText(dir + "/old.txt"), keep) << c.args;
  }
}

// Disabled: apps/cmd_track.cpp commits the JSONL, MOT and video outputs before it writes the top
// view, so a top view that cannot be written fails the run (exit 1) after the existing outputs were
// already replaced. Reported to the lead; enable once runTracking writes the top view before the
// commits (or to a temporary first).
TEST(TrackCli, UnwritableTopViewLeavesExistingOutputsUntouched) {
  const std::string dir = test::tempDir();
  const std::string rec = makeRecording(dir);
  rgbd_people::test::writeText(dir + "/file.txt", "not a folder");
  const std::string keep = "{\"keep\": true}\n";
  rgbd_people::test::writeText(dir + "/old.jsonl", keep);
  rgbd_people::test::writeText(dir + "/old.txt", keep);
  const std::string args =
      "track " + rec + " -o " + dir + "/old.jsonl --mot " + dir + "/old.txt --topview " + dir + "/file.txt/t.png";
  const CliRun r = rgbd_people::test::runCli(args);
  rgbd_people::test::expectOneLineError(r, args, "file.txt/t.png");
  EXPECT_EQ(rgbd_people::test::readText(dir + "/old.jsonl"), keep);
  EXPECT_EQ(rgbd_people::test::readText(dir + "/old.txt"), keep);
}

TEST(TrackCli, CorruptFrameMidwayLeavesExistingOutputsUntouched) {
  const std::string dir = test::tempDir();
  const std::string rec = makeRecording(dir);
  // A frame file gone missing (a truncated PNG would do too, but libpng adds its own lines on stderr).
  fs::remove(rec + "/depth/000020.png");
  const std::string keep = "{\"keep\": true}\n";
  rgbd_people::test::writeText(dir + "/old.jsonl", keep);
  rgbd_people::test::writeText(dir + "/old.txt", keep);
  const std::string args = "-q track " + rec + " -o " + dir + "/old.jsonl --mot " + dir + "/old.txt --video " + dir +
                           "/new.mp4 --topview " + dir + "/new.png";
  const CliRun r = rgbd_people::test::runCli(args);
  rgbd_people::test::expectOneLineError(r, args, "000020.png");
  EXPECT_EQ(rgbd_people::test::readText(dir + "/old.jsonl"), keep);
  EXPECT_EQ(rgbd_people::test::readText(dir + "/old.txt"), keep);
  EXPECT_FALSE(fs::exists(dir + "/new.mp4"));
  EXPECT_FALSE(fs::exists(dir + "/new.png"));
  // Only what was there before (no temporary files).
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  EXPECT_EQ(names, (std::set<std::string>{"old.jsonl", "old.txt", "rec"}));
}

// --reid puts the track linker after the tracker: with nobody lost and found again (two people
// walking in together) it must leave every id as the tracker gave it; invalid reid_track options
// are refused with one line naming the key.
TEST(TrackCli, ReidKeepsIdsWhenNobodyReenters) {
  const std::string dir = test::tempDir();
  const std::string rec = makeRecording(dir);
  const CliRun plain = rgbd_people::test::runCli("-q track " + rec + " -o " + dir + "/plain.jsonl");
  ASSERT_EQ(plain.status, 0) << plain.err;
  const CliRun linked = rgbd_people::test::runCli("-q track " + rec + " --reid -o " + dir + "/linked.jsonl");
  ASSERT_EQ(linked.status, 0) << linked.err;
  const std::string a = rgbd_people::test::readText(dir + "/plain.jsonl"), b = rgbd_people::test::readText(dir + "/linked.jsonl");
  EXPECT_EQ(rgbd_people::test::lineCount(a), 40);
  EXPECT_EQ(a, b);
  const std::string args = "-q --set reid_track.min_frames=0 track " + rec + " --reid -o " + dir + "/bad.jsonl";
  rgbd_people::test::expectOneLineError(rgbd_people::test::runCli(args), args, "min_frames");
  EXPECT_FALSE(fs::exists(dir + "/bad.jsonl"));
}
