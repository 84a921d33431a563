// rgbd-people action eval (apps/cmd_action.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "cli/cli_run.h"
#include "support/test_support.h"

namespace rgbd_people {
namespace {

TEST(ActionEvalCli, MsrSampleJsonHasTheKeys) {
  RGBDP_REQUIRE_SHARED("msr-action3d-sample");
  const std::string prefix = test::tempDir() + "/confusion";
  // The sample holds subject 1 only: cross-subject has no test clip, so leave-one-person-out... has one
  // subject too; leave-one-sequence-out tests each clip against the 19 other actions (accuracy 0 by
  // construction: the format and the plumbing are what is checked here).
  const test::CliRun r = test::runCli("action eval --dataset " + test::sharedData("msr-action3d-sample") +
                                      " --format msr-action3d --protocol leave-one-sequence-out --method body"
                                      " --classifier nn --json --confusion " + prefix);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"accuracy", "per_class", "confusion", "protocol", "method", "clips", "classify_ms_per_clip"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["clips"], 20);
  EXPECT_EQ(j["protocol"], "leave-one-sequence-out");
  EXPECT_EQ(j["method"], "body");
  EXPECT_EQ(j["confusion"].size(), 20u);
  EXPECT_EQ(j["per_class"].size(), 20u);
  EXPECT_TRUE(j["per_class"].contains("high arm wave"));
  EXPECT_TRUE(std::filesystem::exists(prefix + ".csv"));
  EXPECT_TRUE(std::filesystem::exists(prefix + ".png"));

  const test::CliRun cs = test::runCli("action eval --dataset " + test::sharedData("msr-action3d-sample") +
                                       " --format msr-action3d --method dP");
  EXPECT_EQ(cs.status, 1);
  EXPECT_NE(cs.err.find("no clip to test"), std::string::npos) << cs.err;
}

// Guards of docs/results.md "Action recognition" on the real skeleton sets, with the defaults (the
// published runs themselves, not reduced; method ftp with the settings MSR Action3D's training
// subjects chose): UTKinect-Action3D leave-one-sequence-out 96.48 % (192 of 199 clips); MSR Action3D,
// all 20 actions, cross-subject (odd subjects train) 80.36 %.
TEST(ActionEvalCli, PublishedAccuracyOnUtkinect) {
  RGBDP_REQUIRE_SHARED("utkinect-action3d");
  const test::CliRun r = test::runCli("-q action eval --dataset " + test::sharedData("utkinect-action3d") +
                                      " --format utkinect --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  std::printf("utkinect accuracy %.4f clips %d\n", j["accuracy"].get<double>(), j["clips"].get<int>());
  EXPECT_EQ(j["clips"], 199);
  EXPECT_EQ(j["method"], "ftp");
  EXPECT_GE(j["accuracy"].get<double>(), 0.94);  // measured 0.9648 (2026-12-25, ftp: 192 of 199 clips)
}

TEST(ActionEvalCli, PublishedAccuracyOnMsrAction3d) {
  RGBDP_REQUIRE_SHARED("msr-action3d");
  const test::CliRun r = test::runCli("-q action eval --dataset " + test::sharedData("msr-action3d") +
                                      " --format msr-action3d --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  std::printf("msr accuracy %.4f clips %d\n", j["accuracy"].get<double>(), j["clips"].get<int>());
  EXPECT_GE(j["accuracy"].get<double>(), 0.77);  // measured 0.8036 (2026-12-25, ftp; body 0.7164)
}

// MSR Action3D with the settings chosen by cross-validation inside the training subjects (issue 23):
// the test subjects are scored once, with what the training subjects chose.
TEST(ActionEvalCli, SelectedSettingsOnMsrAction3d) {
  RGBDP_REQUIRE_SHARED("msr-action3d");
  const test::CliRun r = test::runCli("-q action eval --dataset " + test::sharedData("msr-action3d") +
                                      " --format msr-action3d --select --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["groups"].size(), 1u);
  EXPECT_EQ(j["groups"][0]["excluded_subjects"], nlohmann::json({2, 4, 6, 8, 10}));
  std::printf("msr selected %s cv %.4f accuracy %.4f\n", j["groups"][0]["chosen"].get<std::string>().c_str(),
              j["groups"][0]["cv_accuracy"].get<double>(), j["accuracy"].get<double>());
  EXPECT_GE(j["accuracy"].get<double>(), 0.77);  // measured 0.8036 (2026-12-25): ftp 2 levels, 6 coefficients, rotations; cross-validation 83.2 %
}

/// A small dataset in the generic layout: 3 people, a wave and a raise of the right hand, 2 of each.
std::string writeGenericDataset() {
  const std::string dir = test::tempDir() + "/generic";
  std::filesystem::create_directories(dir);
  std::string labels = "clip,label,subject\n";
  for (int s = 1; s <= 3; ++s)
    for (int a = 0; a < 2; ++a)
      for (int k = 0; k < 2; ++k) {
        const std::string name = "p" + std::to_string(s) + "_" + (a ? "wave" : "raise") + std::to_string(k);
        std::string rows;
        for (int f = 0; f < 20 + 3 * k; ++f) {
          rows += std::to_string(f);
          for (int j = 0; j < 20; ++j) {
            double x = 0.02 * j, y = 0.6 - 0.06 * j;
            if (j == 11) {  // the right hand
              if (a) x += (0.2 + 0.03 * s) * std::sin(0.3 * f);
              else y -= (0.2 + 0.03 * s) * f / 20.0;
            }
            rows += " " + std::to_string(x) + " " + std::to_string(y) + " 2.5";
          }
          rows += "\n";
        }
        test::writeText(dir + "/" + name + ".txt", rows);
        labels += name + "," + (a ? "wave" : "raise") + "," + std::to_string(s) + "\n";
      }
  test::writeText(dir + "/labels.csv", labels);
  return dir;
}

TEST(ActionEvalCli, GenericLayoutAndSelection) {
  const std::string dir = writeGenericDataset();
  const test::CliRun plain = test::runCli("-q action eval --dataset " + dir + " --format generic --protocol leave-one-person-out --method ftp --json");
  ASSERT_EQ(plain.status, 0) << plain.err;
  EXPECT_EQ(nlohmann::json::parse(plain.out)["tested"], 12);
  const test::CliRun r = test::runCli("action eval --dataset " + dir + " --format generic --protocol leave-one-person-out --select --select-small");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("settings chosen by leave-one-subject-out cross-validation inside the training subjects"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("chosen in "), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("selection without subject(s) 3: "), std::string::npos) << r.err;  // the phase lines
  test::expectOneLineError(test::runCli("action eval --dataset " + dir + " --format generic --select --select-methods dP"),
                           "action", "clip-level");
}

// UTD-MHAD's Kinect SDK skeletons (4 people, 27 actions, leave-one-person-out) in the generic layout,
// with a labels file written here (the dataset folder is not ours to write into).
TEST(ActionEvalCli, UtdMhadSdkSkeletonsThroughTheGenericLayout) {
  RGBDP_REQUIRE_SHARED("utd-mhad-depth-dev");
  const char* names[] = {"swipe left", "swipe right", "wave", "clap", "throw", "arm cross", "basketball shoot",
                         "draw x", "draw circle cw", "draw circle ccw", "draw triangle", "bowling", "boxing",
                         "baseball swing", "tennis swing", "arm curl", "tennis serve", "push", "knock", "catch",
                         "pick up and throw", "jog", "walk", "sit to stand", "stand to sit", "lunge", "squat"};
  std::string labels = "clip,label,subject\n";
  for (int a = 1; a <= 27; ++a)
    for (int s : {1, 3, 5, 7})
      labels += "a" + std::to_string(a) + "_s" + std::to_string(s) + "_t1/joints_sdk.txt," + names[a - 1] + "," +
                std::to_string(s) + "\n";
  const std::string file = test::tempDir() + "/utd_labels.csv";
  test::writeText(file, labels);
  const test::CliRun r = test::runCli("-q action eval --dataset " + test::sharedData("utd-mhad-depth-dev") +
                                      " --format generic --labels " + file + " --protocol leave-one-person-out --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["tested"], 108);
  EXPECT_EQ(j["classes"].size(), 27u);
  std::printf("utd-mhad sdk skeletons accuracy %.4f\n", j["accuracy"].get<double>());
  EXPECT_GE(j["accuracy"].get<double>(), 0.84);  // measured 0.8796 (2026-12-25, ftp; body 0.7315)
}

TEST(ActionEvalCli, BadInputGivesOneLineErrors) {
  const std::string missing = test::tempDir() + "/no_dataset_here";
  const test::CliRun r = test::runCli("action eval --dataset " + missing + " --format utkinect");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("no_dataset_here"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  const test::CliRun m = test::runCli("action eval --dataset " + missing + " --method sumflowx");
  EXPECT_EQ(m.status, 1);
  EXPECT_NE(m.err.find("dTOT"), std::string::npos) << m.err;
  const test::CliRun p = test::runCli("action eval --dataset " + missing + " --protocol random");
  EXPECT_EQ(p.status, 1);
  EXPECT_NE(p.err.find("cross-subject"), std::string::npos) << p.err;
  const test::CliRun f = test::runCli("action eval --dataset " + missing + " --format kinetics");
  EXPECT_EQ(f.status, 1);
  EXPECT_NE(f.err.find("msr-action3d"), std::string::npos) << f.err;
  // --train-subjects: a list of subject numbers, with the cross-subject protocol only.
  test::expectOneLineError(test::runCli("action eval --dataset " + missing + " --format msr-action3d --train-subjects 1,x"),
                           "--train-subjects", "'x' is not a subject number");
  test::expectOneLineError(test::runCli("action eval --dataset " + missing + " --format utkinect --train-subjects 1"),
                           "--train-subjects", "goes with --protocol cross-subject");
}

// Two actors doing their first few IAS-Lab actions (simulator scenario `actions`), QVGA at 10 Hz,
// written once for the tests below.
const std::string& actionsRecording() {
  static const std::string dir = [] {
    const std::string out = test::tempDir() + "/actions_rec";
    const test::CliRun r = test::runCli("-q --set sensor.resolution_scale=0.5 --set sensor.frame_rate=10 simulate "
                                        "--scenario actions --people 2 --seed 3 --frames 130 -o " + out);
    EXPECT_EQ(r.status, 0) << r.err;
    return out;
  }();
  return dir;
}

TEST(ActionEvalCli, RecordingWithFlowAndSkeletonMethods) {
  const std::string rec = actionsRecording();
  for (const std::string method : {"sumflow", "dP"}) {
    const test::CliRun r =
        test::runCli("-q action eval --dataset " + rec + " --format recording --method " + method +
                     " --frames 5 --classifier nn --json");
    ASSERT_EQ(r.status, 0) << method << "\n" << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["protocol"], "leave-one-person-out");
    EXPECT_EQ(j["method"], method);
    // 13 s hold a few actions of each actor; those not begun by the last frame are skipped.
    EXPECT_GE(j["clips"].get<int>(), 4) << r.out;
    EXPECT_EQ(j["tested"], j["clips"]);
    EXPECT_GE(j["classes"].size(), 2u);
    const double acc = j["accuracy"].get<double>();
    EXPECT_GE(acc, 0.0);
    EXPECT_LE(acc, 1.0);
  }
  const test::CliRun u = test::runCli("action eval --dataset " + rec + " --format utkinect --method sumflow");
  EXPECT_EQ(u.status, 1);
  EXPECT_NE(u.err.find("only format recording"), std::string::npos) << u.err;
}

TEST(ActionRecognizeCli, EstimatedSkeletonsFromTheTrackingPipeline) {
  // tempDir() empties this test's folder: take it before the recording is written into it.
  const std::string out = test::tempDir() + "/estimated_segments.jsonl";
  const std::string rec = actionsRecording();
  const test::CliRun r =
      test::runCli("-q --set action.frames=10 --set action.pca_variance=0 action recognize " + rec +
                   " --skeletons estimated --train-dataset " + rec + " --train-format recording --train-step 1 -o " +
                   out);
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(out);
  std::string line;
  std::set<int> tracks;
  int n = 0;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);
    tracks.insert(j["person"].get<int>());
    EXPECT_LE(j["start_frame"].get<std::int64_t>(), j["end_frame"].get<std::int64_t>());
    EXPECT_LT(j["end_frame"].get<std::int64_t>(), 130);
    ++n;
  }
  EXPECT_GE(n, 1);
  // Two actors, each followed by its own track (ids are the tracker's).
  EXPECT_GE(tracks.size(), 1u);
  EXPECT_LE(tracks.size(), 4u);
}

}  // namespace
}  // namespace rgbd_people
