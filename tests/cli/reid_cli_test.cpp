// End-to-end tests of `rgbd-people reid`: bad input (one-line error, exit 1, nothing written), an
// enroll + identify round trip and eval on tiny simulated re-identification sessions.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "rgbd_people/io/recording.h"
#include "rgbd_people/sim/scenario.h"
#include "rgbd_people/sim/world.h"
#include "cli_run.h"
#include "support/test_support.h"

namespace fs = std::filesystem;
using namespace rgbd_people;

namespace {

using test::CliRun;
// Small, short sessions: QVGA at 2 frames per second (about 50 frames for two people), the
// skeletal tracker acquiring within a frame.
const char* kSmall = "-q --set sensor.resolution_scale=0.5 --set sensor.frame_rate=2 --set sim_skeleton.acquisition_frames=1";

std::string simulate(const std::string& dir, const std::string& scenario) {
  const std::string out = dir + "/" + scenario;
  const std::string args = std::string(kSmall) + " simulate --scenario " + scenario + " --people 2 --seed 4 -o " + out;
  const CliRun r = rgbd_people::test::runCli(args);
  EXPECT_EQ(r.status, 0) << args << "\n" << r.err;
  return out;
}

std::vector<nlohmann::json> jsonLines(const std::string& text) {
  std::vector<nlohmann::json> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) out.push_back(nlohmann::json::parse(line));
  return out;
}

}  // namespace

TEST(ReidCli, BadArgumentsGiveOneLineErrors) {
  const std::string dir = test::tempDir();
  rgbd_people::test::expectOneLineError(rgbd_people::test::runCli("reid bench --suite nope --method sift"), "unknown suite", "unknown suite 'nope'");
  rgbd_people::test::expectOneLineError(rgbd_people::test::runCli("reid bench --suite biwi-like --method nope --people 2 --frames 2"), "unknown method", "nope");
  const std::string missing = dir + "/missing";
  rgbd_people::test::expectOneLineError(rgbd_people::test::runCli("reid eval --gallery " + missing + " --probe " + missing + " --method global-hist"),
                     "missing recording", missing);
  const std::string out = dir + "/g.rgbg";
  rgbd_people::test::expectOneLineError(rgbd_people::test::runCli("reid enroll " + missing + " -o " + out), "enroll missing", missing);
  EXPECT_FALSE(fs::exists(out));
  // A corrupt gallery file.
  std::ofstream(dir + "/bad.rgbg", std::ios::binary) << "not a gallery";
  rgbd_people::test::expectOneLineError(rgbd_people::test::runCli("reid identify " + missing + " --gallery " + dir + "/bad.rgbg -o " + dir + "/out.jsonl"),
                     "corrupt gallery", "bad.rgbg");
  EXPECT_FALSE(fs::exists(dir + "/out.jsonl"));
}

TEST(ReidCli, RecordingWithoutTrackerSkeletonsIsRejected) {
  const std::string dir = test::tempDir();
  sim::WorldOptions c;
  c.sensor.resolution_scale = 0.5;
  c.sensor.frame_rate = 2;
  sim::World world(sim::builtinScenario("reid-a", 4, 1), c, 4, 12);
  const std::string rec = dir + "/noskel";
  {
    RecordingWriter w(rec, world.recordingInfo());
    sim::WorldFrame f;
    while (world.next(f)) {
      for (PersonTruth& p : f.truth.persons) p.tracker_skeleton.reset();
      w.write(f.sensor.frame, &f.truth, &f.sensor.person, &f.sensor.part);
    }
    w.commit();
  }
  const std::string out = dir + "/g.rgbg";
  rgbd_people::test::expectOneLineError(rgbd_people::test::runCli("reid enroll " + rec + " -o " + out + " --method global-hist"), "no skeletons",
                     "no frame has a tracker skeleton");
  EXPECT_FALSE(fs::exists(out));
}

TEST(ReidCli, EnrollIdentifyRoundTripAndEval) {
  const std::string dir = test::tempDir();
  const std::string a = simulate(dir, "reid-a");
  const std::string b = simulate(dir, "reid-b");
  const std::string gallery = dir + "/a.rgbg";
  CliRun r = rgbd_people::test::runCli(std::string(kSmall) + " reid enroll " + a + " -o " + gallery + " --method global-hist");
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_TRUE(fs::exists(gallery));

  // The gallery's own recording: every frame finds itself (distance 0), every person is voted right.
  const std::string out = dir + "/id.jsonl";
  r = rgbd_people::test::runCli(std::string(kSmall) + " reid identify " + a + " --gallery " + gallery + " -o " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(out);
  std::stringstream text;
  text << in.rdbuf();
  const std::vector<nlohmann::json> l = jsonLines(text.str());
  std::size_t frames = 0;
  std::map<int, int> voted;
  for (const auto& j : l) {
    if (j["type"] == "frame") {
      ++frames;
      EXPECT_EQ(j["identity"], j["person"]) << j.dump();
      ASSERT_EQ(j["ranking"].size(), 2u);
      EXPECT_DOUBLE_EQ(j["ranking"][0]["distance"].get<double>(), 0.0);
    } else {
      ASSERT_EQ(j["type"], "sequence");
      voted[j["person"].get<int>()] = j["identity"].get<int>();
    }
  }
  EXPECT_GT(frames, 10u);
  ASSERT_EQ(voted.size(), 2u);
  for (const auto& [person, identity] : voted) EXPECT_EQ(person, identity);
  // --json prints the same lines; without it a table.
  r = rgbd_people::test::runCli(std::string(kSmall) + " reid identify " + a + " --gallery " + gallery + " --json --top 1");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(jsonLines(r.out).size(), l.size());
  EXPECT_EQ(jsonLines(r.out).front()["ranking"].size(), 1u);

  // Session b (the same people in the office) against session a: the JSON keys of issue 8.
  r = rgbd_people::test::runCli(std::string(kSmall) + " reid eval --gallery " + a + " --probe " + b + " --method global-hist --json --cmc-plot " +
          dir + "/cmc.png");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* k : {"rank1", "nauc", "rank1_multi", "cmc"}) EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["cmc"].size(), 2u);
  EXPECT_TRUE(fs::exists(dir + "/cmc.png"));
  // Two methods: keyed by method.
  r = rgbd_people::test::runCli(std::string(kSmall) + " reid eval --gallery " + a + " --probe " + b + " --method global-hist --method brief --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json two = nlohmann::json::parse(r.out);
  ASSERT_TRUE(two.contains("methods"));
  EXPECT_TRUE(two["methods"].contains("global-hist"));
  EXPECT_TRUE(two["methods"].contains("brief"));
}
