// End-to-end tests of `rgbd-people bench track` on a few generated frames.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_run.h"
#include "support/test_support.h"

using namespace rgbd_people;

namespace {

nlohmann::json runJson(const std::string& args) {
  const test::CliRun r = test::runCli("bench track " + args + " --json");
  EXPECT_EQ(r.status, 0) << r.err;
  return nlohmann::json::parse(r.out);
}

// One resolution's object: the documented keys, positive times, fps = 1000 / total_ms.
void checkResolution(const nlohmann::json& j, const std::string& depth, std::size_t frames) {
  EXPECT_EQ(j.at("depth"), depth);
  EXPECT_EQ(j.at("frames").get<std::size_t>(), frames);
  for (const char* k : {"detect_ms", "track_ms", "total_ms", "fps"}) {
    ASSERT_TRUE(j.at(k).is_number()) << k;
    EXPECT_GT(j.at(k).get<double>(), 0.0) << k;
  }
  EXPECT_NEAR(j.at("fps").get<double>(), 1000.0 / j.at("total_ms").get<double>(), 1e-9);
  EXPECT_TRUE(j.contains("baseline_fps"));
  EXPECT_TRUE(j.contains("ratio"));
}

TEST(BenchTrackCli, JsonPerResolutionInTheGivenOrderWithoutBaseline) {
  const nlohmann::json j = runJson("--frames 3 --start 0 --depth qqvga --depth qvga --depth qqvga --baseline none");
  EXPECT_EQ(j.at("scenario"), "ktp-group-still");
  EXPECT_EQ(j.at("baseline"), "none");
  EXPECT_EQ(j.at("frames").get<int>(), 3);
  const nlohmann::json& res = j.at("resolutions");
  ASSERT_EQ(res.size(), 2u);  // the repeated qqvga is timed once
  checkResolution(res[0], "qqvga", 3);
  checkResolution(res[1], "qvga", 3);
  EXPECT_TRUE(res[0].at("baseline_fps").is_null());
  EXPECT_TRUE(res[0].at("ratio").is_null());
  EXPECT_EQ(res[0].at("thesis_tracking_fps"), "26");
}

TEST(BenchTrackCli, TableNamesTheThesisAndTheMachine) {
  const test::CliRun r = test::runCli("bench track --frames 2 --depth qqvga --baseline none --start 10");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("2 frames of ktp-group-still"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("from frame 10"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| qqvga |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Table 3.11"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("machine: "), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("PCL + our tracker"), std::string::npos) << r.out;  // no baseline column
}

TEST(BenchTrackCli, BadArgumentsFailWithAMessage) {
  for (const char* args : {"--depth hvga", "--frames 0", "--baseline opt", "--frames x"}) {
    const test::CliRun r = test::runCli(std::string("bench track ") + args);
    EXPECT_NE(r.status, 0) << args;
    EXPECT_FALSE(r.err.empty()) << args;
    EXPECT_TRUE(r.out.empty()) << args;
  }
  const test::CliRun r = test::runCli("bench track --frames 2 --start 0 --scenario no-such-scenario --baseline none");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("no-such-scenario"), std::string::npos) << r.err;
  // Past the scenario's end: no frames to time.
  const test::CliRun late = test::runCli("bench track --frames 2 --start 100000 --baseline none");
  EXPECT_NE(late.status, 0);
  EXPECT_NE(late.err.find("has no frames from frame 100000"), std::string::npos) << late.err;
}

TEST(BenchTrackCli, PclBaselineGivesItsFrameRateAndTheRatio) {
  RGBDP_REQUIRE_SHARED(rgbd_people::test::kPclSvm);
  const test::CliRun r =
      test::runCli("bench track --frames 2 --start 0 --depth qqvga --baseline pcl --json --svm " + test::sharedData(rgbd_people::test::kPclSvm));
  if (r.status != 0 && r.err.find("no PCL baseline") != std::string::npos) GTEST_SKIP() << "built without PCL";
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("baseline"), "pcl");
  const nlohmann::json& q = j.at("resolutions").at(0);
  checkResolution(q, "qqvga", 2);
  ASSERT_TRUE(q.at("baseline_fps").is_number());
  EXPECT_GT(q.at("baseline_fps").get<double>(), 0.0);
  EXPECT_NEAR(q.at("ratio").get<double>(), q.at("fps").get<double>() / q.at("baseline_fps").get<double>(), 1e-9);
  EXPECT_NEAR(q.at("baseline_fps").get<double>(), 1000.0 / q.at("baseline_total_ms").get<double>(), 1e-9);
}

}  // namespace
