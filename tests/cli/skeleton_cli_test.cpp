// End-to-end tests of `rgbd-people skeleton`: a tiny model trained in the test, `skeleton eval --json`
// with every key, bad input (missing / corrupt model, unknown suite) as one-line errors.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "cli_run.h"
#include "support/test_support.h"

namespace fs = std::filesystem;
using namespace rgbd_people;

namespace {

using test::CliRun;

// A tiny forest: 40 views, one tree of depth 6, few candidate features.
const std::string& tinyModel() {
  static const std::string path = [] {
    const std::string dir = test::tempDir() + "/skeleton_cli";
    fs::create_directories(dir);
    const std::string model = dir + "/tiny.rgbf";
    const CliRun r = test::runCli("-q --set skeleton_train.candidate_features=50 --set skeleton_train.pixels_per_image=50 "
                                  "skeleton train --views 40 --trees 1 --depth 6 --validation 5 --jobs 2 -o " + model);
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("skeleton train: 40 images"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("held-out per-pixel accuracy"), std::string::npos) << r.out;
    return model;
  }();
  return path;
}

TEST(SkeletonCli, EvalPrintsJsonWithEveryKey) {
  const std::string& model = tinyModel();
  ASSERT_TRUE(fs::exists(model));
  const CliRun r = test::runCli("-q skeleton eval --suite frontal --clips 2 --frames 3 --seed 3 --json --model " + model);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("suite"), "frontal");
  EXPECT_EQ(j.at("seed"), 3);
  EXPECT_EQ(j.at("views"), 6);
  for (const char* side : {"estimated", "reference"}) {
    const auto& s = j.at(side);
    for (const char* k : {"mean_error_m", "within_10cm", "skeletons", "missing", "per_joint"}) EXPECT_TRUE(s.contains(k)) << side << k;
    EXPECT_EQ(s.at("skeletons").get<int>() + s.at("missing").get<int>(), 6) << side;
    EXPECT_EQ(s.at("per_joint").size(), 20u);
    EXPECT_TRUE(s.at("per_joint").contains("HipCenter"));
    EXPECT_TRUE(s.at("per_joint").at("HandLeft").contains("within_10cm"));
    const double w = s.at("within_10cm");
    EXPECT_GE(w, 0.0);
    EXPECT_LE(w, 1.0);
    // Every finite joint of every skeleton has one state; the states' errors average to the overall one.
    int joints = 0;
    double weighted = 0;
    for (const char* st : {"Tracked", "Inferred", "NotTracked"}) {
      const auto& e = s.at("per_state").at(st);
      const int n = e.at("joints").get<int>();
      joints += n;
      if (n > 0) weighted += n * e.at("mean_error_m").get<double>();
    }
    EXPECT_EQ(joints, 20 * s.at("skeletons").get<int>()) << side;
    if (joints > 0) {
      EXPECT_NEAR(weighted / joints, s.at("mean_error_m").get<double>(), 1e-9) << side;
    }
  }
  // The reference tracker is accurate on frontal people: most joints within 10 cm.
  EXPECT_GT(j.at("reference").at("within_10cm").get<double>(), 0.5);
  EXPECT_GT(j.at("ms_per_skeleton").get<double>(), 0.0);

  // The table names every joint and the overall row.
  const CliRun t = test::runCli("-q skeleton eval --suite back --clips 1 --frames 2 --model " + model);
  ASSERT_EQ(t.status, 0) << t.err;
  EXPECT_NE(t.out.find("| ShoulderLeft |"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("| **all** |"), std::string::npos) << t.out;
}

TEST(SkeletonCli, BadInputGivesOneLineErrors) {
  const std::string dir = test::tempDir() + "/skeleton_cli_bad";
  fs::create_directories(dir);
  const std::string missing = dir + "/missing.rgbf";
  rgbd_people::test::expectOneLineError(test::runCli("skeleton eval --suite frontal --clips 1 --frames 1 --model " + missing), "", missing);
  const std::string corrupt = dir + "/corrupt.rgbf";
  {
    std::ofstream f(corrupt, std::ios::binary);
    f << "not a forest at all";
  }
  rgbd_people::test::expectOneLineError(test::runCli("skeleton eval --suite frontal --clips 1 --frames 1 --model " + corrupt), "", corrupt);
  // Unknown suite: the error lists the suites.
  const CliRun u = test::runCli("skeleton eval --suite nowhere --model " + missing);
  rgbd_people::test::expectOneLineError(u, "", "nowhere");
  EXPECT_NE(u.err.find("frontal"), std::string::npos) << u.err;
  EXPECT_NE(u.err.find("occluded"), std::string::npos) << u.err;
  // Invalid training options are refused before anything is generated or written.
  rgbd_people::test::expectOneLineError(test::runCli("skeleton train --views 5 --validation -1 -o " + dir + "/x.rgbf"), "", "validation");
  EXPECT_FALSE(fs::exists(dir + "/x.rgbf"));
}

}  // namespace
