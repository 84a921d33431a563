// rgbd-people action eval (apps/cmd_action.cpp).
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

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
  EXPECT_DOUBLE_EQ(j["accuracy"].get<double>(), 0.0);  // each action seen once: never in its own training set
  EXPECT_TRUE(std::filesystem::exists(prefix + ".csv"));
  EXPECT_TRUE(std::filesystem::exists(prefix + ".png"));

  const test::CliRun cs = test::runCli("action eval --dataset " + test::sharedData("msr-action3d-sample") +
                                       " --format msr-action3d --method dP");
  EXPECT_EQ(cs.status, 1);
  EXPECT_NE(cs.err.find("no clip to test"), std::string::npos) << cs.err;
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
}

}  // namespace
}  // namespace rgbd_people
