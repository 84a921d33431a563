// End-to-end tests of `rgbd-people action recognize` and `action detect-eval`: one-line errors naming
// the file, nothing written on failure; segments of a UTKinect sequence as JSON Lines (real data).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli_run.h"
#include "support/test_support.h"

namespace fs = std::filesystem;
using namespace rgbd_people;

namespace {

using test::CliRun;

void expectRunFailsWithOneLine(const std::string& args, const std::string& needle) {
  rgbd_people::test::expectOneLineError(rgbd_people::test::runCli(args), args, needle);
}

// Small classifier settings: few training windows, short sequence descriptors, no PCA.
const char* kFast = "-q --set action.frames=10 --set action.pca_variance=0";

}  // namespace

TEST(ActionRecognizeCli, BadInputGivesOneLineErrors) {
  const std::string dir = test::tempDir();
  const std::string missing = dir + "/nowhere";
  expectRunFailsWithOneLine("action detect-eval --dataset " + missing + " --format utkinect", missing);
  expectRunFailsWithOneLine("action detect-eval --dataset " + missing + " --format recording", missing);
  expectRunFailsWithOneLine("action detect-eval --dataset " + dir + " --format msr", "unknown dataset format 'msr'");
  expectRunFailsWithOneLine("action recognize " + missing + " --train-dataset " + dir, missing);
  // A folder that is not a recording, and a joints file that is not one.
  expectRunFailsWithOneLine("action detect-eval --dataset " + dir + " --format recording", "no recording.yaml");
  const std::string bad = dir + "/joints_s01_e01.txt";
  std::ofstream(bad) << "12 0.1 0.2\n";
  expectRunFailsWithOneLine("action recognize " + bad + " --train-dataset " + dir, bad);
  const std::string good = dir + "/good/joints_s02_e01.txt";
  fs::create_directories(dir + "/good");
  {
    std::ofstream g(good);
    for (int f = 0; f < 3; ++f) {
      g << f * 2;
      for (int j = 0; j < 20; ++j) g << " " << 0.01 * j << " " << 0.05 * j - 0.5 << " " << 2.0 + 0.001 * f;
      g << "\n";
    }
  }
  expectRunFailsWithOneLine("action recognize " + good + " --train-dataset " + missing + " --train-format utkinect", missing);
  expectRunFailsWithOneLine("action recognize " + good + " --train-dataset " + dir + " --train-format recording",
                     "no recording.yaml");
  expectRunFailsWithOneLine("action recognize " + bad + " --train-dataset " + dir + " --skeletons guessed", "--skeletons");
  expectRunFailsWithOneLine("action recognize " + bad + " --train-dataset " + dir + " --method nope", "unknown skeleton method");
  expectRunFailsWithOneLine("action recognize " + bad + " --train-dataset " + dir + " --train-step 0", "--train-step");
  expectRunFailsWithOneLine("--set action.window_s=0 action recognize " + bad + " --train-dataset " + dir, "window_s");
  // An empty UTKinect folder.
  expectRunFailsWithOneLine("action detect-eval --dataset " + dir + " --format utkinect", dir);
}

// Guard of docs/results.md "Action recognition", online detection on UTKinect-Action3D with the
// defaults (the published run itself): frame accuracy 72.9 %, segment F1 59.5 %.
TEST(ActionRecognizeCli, PublishedOnlineDetectionOnUtkinect) {
  RGBDP_REQUIRE_SHARED("utkinect-action3d");
  const CliRun r = rgbd_people::test::runCli("-q action detect-eval --dataset " +
                                             rgbd_people::test::sharedData("utkinect-action3d") +
                                             " --format utkinect --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  // Measured (2026-12-25) with the default ftp: frame accuracy 0.751, F1 0.586 (95 of 125 detections
  // matched); with body 0.7295, F1 0.5946 (99 of 134).
  EXPECT_GE(j["frame_accuracy"].get<double>(), 0.70);
  EXPECT_GE(j["f1"].get<double>(), 0.56);
}

TEST(ActionRecognizeCli, UtkinectSequenceGivesJsonLines) {
  RGBDP_REQUIRE_SHARED("utkinect-action3d/actionLabel.txt");
  const std::string data = test::sharedData("utkinect-action3d");
  const std::string out = test::tempDir() + "/segments.jsonl";
  // A broken joints file as input: error naming it, and no output written.
  const std::string bad = test::tempDir() + "/joints_s09_e09.txt";
  std::ofstream(bad) << "12 0.1 0.2\n";
  expectRunFailsWithOneLine(std::string(kFast) + " action recognize " + bad + " --train-dataset " + data +
                         " --train-format utkinect --train-step 3 -o " + out,
                     bad);
  EXPECT_FALSE(fs::exists(out));
  const std::string args = std::string(kFast) + " action recognize " + data + "/joints_s01_e01.txt --train-dataset " +
                           data + " --train-format utkinect --train-step 3 -o " + out;
  const CliRun r = test::runCli(args);
  ASSERT_EQ(r.status, 0) << args << "\n" << r.err;
  std::ifstream in(out);
  std::string line;
  int n = 0;
  std::int64_t previous_end = -1;
  while (std::getline(in, line)) {
    const nlohmann::json j = nlohmann::json::parse(line);
    for (const char* key : {"person", "label", "start_frame", "end_frame", "start", "end", "score"})
      EXPECT_TRUE(j.contains(key)) << key << " in " << line;
    EXPECT_EQ(j["person"].get<int>(), 1);
    EXPECT_NE(j["label"].get<std::string>(), "none");
    EXPECT_LE(j["start_frame"].get<std::int64_t>(), j["end_frame"].get<std::int64_t>());
    EXPECT_GT(j["start_frame"].get<std::int64_t>(), previous_end);  // in time order, no overlap
    EXPECT_GE(j["start_frame"].get<std::int64_t>(), 190);           // the sequence's frame numbers
    EXPECT_LE(j["end_frame"].get<std::int64_t>(), 2290);
    previous_end = j["end_frame"].get<std::int64_t>();
    ++n;
  }
  // Trained on this very sequence among others: several of its 10 actions come out (the detector
  // over-segments, docs/actions.md).
  EXPECT_GE(n, 3);
  EXPECT_LE(n, 40);
}
