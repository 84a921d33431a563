// End-to-end tests of `rgbd-people eval detect` on a small simulated recording.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "rgbd_people/eval/detection_eval.h"
#include "rgbd_people/core/atomic_file.h"
#include "rgbd_people/io/jsonl.h"
#include "rgbd_people/sim/scenario.h"
#include "rgbd_people/sim/world.h"
#include "cli_run.h"
#include "support/test_support.h"

namespace fs = std::filesystem;
using namespace rgbd_people;

namespace {

using test::CliRun;
struct Fixture {
  std::string dir, rec, perfect, corrupted;
  std::size_t required = 0, dropped = 0, extra = 0;
};

// A 40-frame QQVGA recording of two people walking side by side (they appear at frame 15), the
// truth as detections ("perfect"), and a copy with the first person of every third frame dropped
// and a false detection in every fifth frame ("corrupted").
Fixture makeFixture() {
  Fixture f;
  f.dir = test::tempDir();
  f.rec = f.dir + "/rec";
  sim::WorldOptions config;
  config.sensor.resolution_scale = 0.25;
  sim::World world(sim::builtinScenario("ktp-side-by-side-still", 3), config, 3, 40);
  sim::writeWorldRecording(world, f.rec);
  const std::vector<FrameTruth> truth = readRecordingTruth(f.rec);
  f.perfect = f.dir + "/perfect.jsonl";
  f.corrupted = f.dir + "/corrupted.jsonl";
  DetectionsJsonlWriter good(f.perfect), bad(f.corrupted);
  for (const FrameTruth& t : truth) {
    DetectionFrame df;
    df.frame = t.index;
    df.stamp = t.stamp;
    for (const PersonTruth& p : t.persons) {
      f.required += p.visible_fraction >= 0.5;
      Detection d;
      d.box = p.box;
      d.world_xyz = p.centroid_world;
      d.camera_xyz = p.centroid_camera;
      d.confidence = 1.0;
      d.height = p.height;
      df.detections.push_back(d);
    }
    good.write(df);
    if (t.index % 3 == 0 && !df.detections.empty()) {
      f.dropped += t.persons.front().visible_fraction >= 0.5;
      df.detections.erase(df.detections.begin());
    }
    if (t.index % 5 == 0) {
      Detection d;
      d.box = cv::Rect2d(0, 0, 5, 10);
      d.world_xyz = Eigen::Vector3d(1, 0, 0.9);
      d.camera_xyz = Eigen::Vector3d(0, 0, 1);
      d.confidence = 0.2;
      df.detections.push_back(d);
      ++f.extra;
    }
    bad.write(df);
  }
  good.commit();
  bad.commit();
  return f;
}

}  // namespace

TEST(EvalCli, PerfectAndCorruptedDetections) {
  const Fixture f = makeFixture();
  ASSERT_GE(f.required, 40u);
  ASSERT_GT(f.dropped, 0u);

  const CliRun p = rgbd_people::test::runCli("eval detect --detections " + f.perfect + " --truth " + f.rec + " --json");
  ASSERT_EQ(p.status, 0) << p.err;
  const auto j = nlohmann::json::parse(p.out);
  EXPECT_EQ(j["frames"], 40);
  EXPECT_EQ(j["required"], f.required);
  for (const char* m : {"2d", "3d"}) {
    EXPECT_EQ(j[m]["tp"], f.required) << m;
    EXPECT_EQ(j[m]["fp"], 0) << m;
    EXPECT_EQ(j[m]["fn"], 0) << m;
    EXPECT_EQ(j[m]["frr"], 0.0) << m;
    EXPECT_EQ(j[m]["fppf"], 0.0) << m;
    EXPECT_EQ(j[m]["frr_at_fppf_0.01"], 0.0) << m;
  }

  const CliRun c = rgbd_people::test::runCli("eval detect --detections " + f.corrupted + " --truth " + f.rec + " --json --match 3d --frame camera");
  ASSERT_EQ(c.status, 0) << c.err;
  const auto k = nlohmann::json::parse(c.out);
  EXPECT_FALSE(k.contains("2d"));
  EXPECT_EQ(k["3d"]["fn"], f.dropped);
  EXPECT_EQ(k["3d"]["fp"], f.extra);
  EXPECT_DOUBLE_EQ(k["3d"]["fppf"].get<double>(), f.extra / 40.0);
  EXPECT_DOUBLE_EQ(k["3d"]["frr"].get<double>(), double(f.dropped) / double(f.required));
  // Above the false detections' confidence (0.2) only the drops remain.
  const CliRun t = rgbd_people::test::runCli("eval detect --detections " + f.corrupted + " --truth " + f.rec + " --json --threshold 0.5");
  ASSERT_EQ(t.status, 0) << t.err;
  const auto tj = nlohmann::json::parse(t.out);
  EXPECT_EQ(tj["threshold"], 0.5);
  EXPECT_EQ(tj["2d"]["fp"], 0);
  EXPECT_EQ(tj["2d"]["fn"], f.dropped);
  // The staircase: the FPPF of the first accepted false positives (8 / 40) is above 0.01.
  EXPECT_DOUBLE_EQ(tj["2d"]["frr_at_fppf_0.01"].get<double>(), double(f.dropped) / double(f.required));
}

TEST(EvalCli, WritesCsvAndPlot) {
  const Fixture f = makeFixture();
  const std::string out = f.dir + "/out";
  const CliRun one = rgbd_people::test::runCli("-q eval detect --detections " + f.corrupted + " --truth " + f.rec + " --output " + out);
  ASSERT_EQ(one.status, 0) << one.err;
  EXPECT_NE(one.out.find("corrupted: 40 frames"), std::string::npos) << one.out;
  for (const char* file : {"det_2d.csv", "det_3d.csv", "det.png"}) EXPECT_TRUE(fs::exists(out + "/" + file)) << file;
  const std::string csv = readFile(out + "/det_2d.csv");
  EXPECT_EQ(csv.rfind("threshold,fppf,frr,tp,fp,fn\ninf,0,1,0,0," + std::to_string(f.required) + "\n", 0), 0u) << csv;
  EXPECT_EQ(rgbd_people::test::lineCount(csv), 4);  // header, inf, 1.0, 0.2

  const std::string out2 = f.dir + "/out2";
  const CliRun two = rgbd_people::test::runCli("-q eval detect --detections " + f.perfect + " --label perfect --detections " + f.corrupted +
                         " --label 'drop and add' --truth " + f.rec + " --output " + out2 + " --json");
  ASSERT_EQ(two.status, 0) << two.err;
  const auto j = nlohmann::json::parse(two.out);
  ASSERT_EQ(j["runs"].size(), 2u);
  EXPECT_EQ(j["runs"][1]["label"], "drop and add");
  for (const char* file : {"det_2d_perfect.csv", "det_3d_perfect.csv", "det_2d_drop_and_add.csv",
                           "det_3d_drop_and_add.csv", "det.png"})
    EXPECT_TRUE(fs::exists(out2 + "/" + file)) << file;
}

TEST(EvalCli, BadInputGivesOneLineErrorNamingTheFile) {
  const Fixture f = makeFixture();
  std::ofstream(f.dir + "/beyond.jsonl") << "{\"frame\":99,\"stamp\":0,\"detections\":[]}\n";
  std::ofstream(f.dir + "/twice.jsonl") << "{\"frame\":1,\"stamp\":0,\"detections\":[]}\n"
                                        << "{\"frame\":1,\"stamp\":0,\"detections\":[]}\n";
  std::ofstream(f.dir + "/broken.jsonl") << "{\"frame\":1,\n";
  std::ofstream(f.dir + "/empty.jsonl") << "\n";
  fs::create_directories(f.dir + "/notrec");
  const std::string truth = " --truth " + f.rec;
  struct Case {
    std::string args, needle;
  } cases[] = {
      {"--detections " + f.dir + "/missing.jsonl" + truth, "missing.jsonl"},
      {"--detections " + f.dir + "/beyond.jsonl" + truth, "beyond.jsonl: frame 99 has no ground truth in " + f.rec},
      {"--detections " + f.dir + "/twice.jsonl" + truth, "twice.jsonl: frame 1 appears twice"},
      {"--detections " + f.dir + "/broken.jsonl" + truth, "broken.jsonl:1"},
      {"--detections " + f.dir + "/empty.jsonl" + truth, "empty.jsonl: holds no frames"},
      {"--detections " + f.perfect + " --truth " + f.dir + "/notrec", "notrec"},
      {"--detections " + f.perfect + truth + " --match 4d", "--match"},
      {"--detections " + f.perfect + truth + " --frame base", "--frame"},
      {"--detections " + f.perfect + truth + " --min-visible 2", "--min-visible"},
      {"--detections " + f.perfect + truth + " --max-distance -1", "max_distance"},
      {"--detections " + f.perfect + " --detections " + f.perfect + " --label a" + truth, "--label"},
  };
  for (const Case& c : cases) {
    const CliRun r = rgbd_people::test::runCli("eval detect " + c.args + " --output " + f.dir + "/out");
    EXPECT_EQ(r.status, 1) << c.args << "\n" << r.err;
    EXPECT_EQ(rgbd_people::test::lineCount(r.err), 1) << c.args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("rgbd-people: error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << "\n" << r.err;
  }
  EXPECT_FALSE(fs::exists(f.dir + "/out"));
  const CliRun help = rgbd_people::test::runCli("eval detect --help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("--min-visible"), std::string::npos);
}
