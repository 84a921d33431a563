// End-to-end tests of `rgbd-people eval mot` on small hand-made MOTChallenge files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_run.h"
#include "support/test_support.h"

namespace fs = std::filesystem;
using rgbd_people::test::runCli;

namespace {

// Two people over 4 frames. Tracker: person 1 followed by id 7 all along, person 2 by id 8 then id 9
// (one switch at frame 3), a false track in frame 2, person 2 missed in frame 4.
const char* kGt =
    "1,1,11,11,20,40,1,1.0,2.0,0\n"
    "1,2,101,11,20,40,1,3.0,2.0,0\n"
    "2,1,13,11,20,40,1,1.1,2.0,0\n"
    "2,2,103,11,20,40,1,3.1,2.0,0\n"
    "3,1,15,11,20,40,1,1.2,2.0,0\n"
    "3,2,105,11,20,40,1,3.2,2.0,0\n"
    "4,1,17,11,20,40,1,1.3,2.0,0\n"
    "4,2,107,11,20,40,1,3.3,2.0,0\n";
const char* kPred =
    "1,7,11,11,20,40,1,1.0,2.1,1.7\n"
    "1,8,101,11,20,40,1,3.0,2.0,1.7\n"
    "2,7,13,11,20,40,1,1.1,2.1,1.7\n"
    "2,8,103,11,20,40,1,3.1,2.0,1.7\n"
    "2,5,300,11,20,40,1,8.0,8.0,1.7\n"
    "\n"
    "3,7,15,11,20,40,1,1.2,2.1,1.7\n"
    "3,9,105,11,20,40,1,3.2,2.0,1.7\n"
    "4,7,17,11,20,40,1,1.3,2.1,1.7\n";

}  // namespace

TEST(EvalMotCli, JsonPerSequenceAndOverall) {
  const std::string dir = rgbd_people::test::tempDir();
  rgbd_people::test::writeText(dir + "/SEQ-A/gt/gt.txt", kGt);
  rgbd_people::test::writeText(dir + "/a.txt", kPred);
  rgbd_people::test::writeText(dir + "/other_gt.txt", kGt);
  rgbd_people::test::writeText(dir + "/b.txt", kGt);  // a perfect tracker
  const auto r = runCli("eval mot --gt " + dir + "/SEQ-A/gt/gt.txt --pred " + dir + "/a.txt --gt " + dir +
                        "/other_gt.txt --pred " + dir + "/b.txt --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j["sequences"].contains("SEQ-A")) << r.out;
  ASSERT_TRUE(j["sequences"].contains("other_gt")) << r.out;
  const auto& a = j["sequences"]["SEQ-A"];
  for (const char* key : {"mota", "motp", "fp", "fn", "idsw", "mt", "pt", "ml", "frag", "idf1", "idp", "idr", "recall",
                          "precision", "motp_iou", "idsw_swap", "idsw_reentry"}) {
    EXPECT_TRUE(a.contains(key)) << key;
    EXPECT_TRUE(j["overall"].contains(key)) << key;
  }
  EXPECT_EQ(a["fp"], 1);
  EXPECT_EQ(a["fn"], 1);
  EXPECT_EQ(a["idsw"], 1);
  EXPECT_EQ(a["idsw_swap"], 1);
  EXPECT_EQ(a["objects"], 8);
  EXPECT_NEAR(a["mota"].get<double>(), 1.0 - 3.0 / 8.0, 1e-12);
  EXPECT_NEAR(a["motp"].get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(a["motp_iou"].get<double>(), 1.0, 1e-12);
  // Identity: 1-7 share 4 frames, 2-8 share 2 (or 2-9 1): idtp 6 of 8 objects and 8 predictions.
  EXPECT_EQ(a["idtp"], 6);
  EXPECT_NEAR(a["idf1"].get<double>(), 12.0 / 16.0, 1e-12);
  const auto& b = j["sequences"]["other_gt"];
  EXPECT_NEAR(b["mota"].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(b["idf1"].get<double>(), 1.0, 1e-12);
  const auto& o = j["overall"];
  EXPECT_EQ(o["fp"], 1);
  EXPECT_EQ(o["objects"], 16);
  EXPECT_NEAR(o["mota"].get<double>(), 1.0 - 3.0 / 16.0, 1e-12);
  EXPECT_EQ(o["mt"], 3);  // person 2 of SEQ-A is tracked 3 of 4 frames (0.75): PT
  EXPECT_EQ(o["pt"], 1);
  EXPECT_EQ(j["mt_rule"], "motmetrics");

  // HOTA, worked out by hand (docs/evaluation.md, "HOTA"; every matched IoU is 1). SEQ-A: TP 7 (person 1
  // in 4 frames, person 2 in 3), FN 1, FP 1 -> DetA 7/9; AssA: person 1 - track 7 share all 4 frames (1
  // per TP), person 2 - track 8 share 2 of 4 + 2 (0.5 per TP), person 2 - track 9 1 of 4 + 1 (0.25):
  // (4 + 2 x 0.5 + 0.25) / 7 = 0.75; HOTA = sqrt(7/9 x 0.75). The perfect tracker: 1. Both: TP 15, FN 1,
  // FP 1, AssA (0.75 x 7 + 8) / 15.
  const auto& ha = a["hota"];
  EXPECT_NEAR(ha["deta"].get<double>(), 7.0 / 9.0, 1e-12);
  EXPECT_NEAR(ha["assa"].get<double>(), 0.75, 1e-12);
  EXPECT_NEAR(ha["hota"].get<double>(), std::sqrt(7.0 / 9.0 * 0.75), 1e-12);
  EXPECT_NEAR(ha["loca"].get<double>(), 1.0, 1e-12);
  EXPECT_EQ(ha["per_alpha"].size(), 19u);
  EXPECT_NEAR(b["hota"]["hota"].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(o["hota"]["deta"].get<double>(), 15.0 / 17.0, 1e-12);
  EXPECT_NEAR(o["hota"]["assa"].get<double>(), (0.75 * 7 + 8) / 15.0, 1e-12);
  const auto devkit = runCli("eval mot --gt " + dir + "/SEQ-A/gt/gt.txt --pred " + dir + "/a.txt --mt-rule devkit --json");
  ASSERT_EQ(devkit.status, 0) << devkit.err;
  EXPECT_EQ(nlohmann::json::parse(devkit.out)["mt_rule"], "devkit");

  // The Markdown table: one row per sequence and OVERALL.
  const auto t = runCli("eval mot --gt " + dir + "/SEQ-A/gt/gt.txt --pred " + dir + "/a.txt");
  ASSERT_EQ(t.status, 0) << t.err;
  EXPECT_NE(t.out.find("| SEQ-A |"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("| OVERALL |"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("MOTP (IoU)"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("| sequence | HOTA | DetA | AssA |"), std::string::npos) << t.out;
}

TEST(EvalMotCli, ThreeDComparesTheWorldColumns) {
  const std::string dir = rgbd_people::test::tempDir();
  rgbd_people::test::writeText(dir + "/gt.txt", kGt);
  rgbd_people::test::writeText(dir + "/a.txt", kPred);
  auto r = runCli("eval mot --gt " + dir + "/gt.txt --pred " + dir + "/a.txt --3d --json");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["mode"], "3d");
  const auto& a = j["sequences"]["gt"];
  EXPECT_FALSE(a.contains("motp_iou"));
  EXPECT_EQ(a["idsw"], 1);
  EXPECT_NEAR(a["motp"].get<double>(), 0.1 * 4 / 7, 1e-9);  // person 1's track is 0.1 m off (y), 7 matches
  // A tighter threshold: person 1's track (0.1 m off) no longer matches.
  r = runCli("eval mot --gt " + dir + "/gt.txt --pred " + dir + "/a.txt --3d --max-distance 0.05 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["sequences"]["gt"]["fn"], 5);
  EXPECT_EQ(j["sequences"]["gt"]["fp"], 5);

  // Unknown world coordinates are an error naming the file and the line (blank lines counted).
  std::string bad = kPred;
  bad.replace(bad.find("3,9,105,11,20,40,1,3.2,2.0,1.7"), 30, "3,9,105,11,20,40,1,-1,-1,-1");
  rgbd_people::test::writeText(dir + "/bad.txt", bad);
  r = runCli("eval mot --gt " + dir + "/gt.txt --pred " + dir + "/bad.txt --3d");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find(dir + "/bad.txt:8"), std::string::npos) << r.err;
  // ... but fine in 2D.
  EXPECT_EQ(runCli("eval mot --gt " + dir + "/gt.txt --pred " + dir + "/bad.txt").status, 0);
}

TEST(EvalMotCli, BadInputGivesOneLineErrorNamingTheFile) {
  const std::string dir = rgbd_people::test::tempDir();
  rgbd_people::test::writeText(dir + "/gt.txt", kGt);
  rgbd_people::test::writeText(dir + "/a.txt", kPred);
  rgbd_people::test::writeText(dir + "/broken.txt", "1,7,11,11,20,40,1,1.0,2.1,1.7\n2,7,abc,11,20,40,1,1.0,2.1,1.7\n");
  auto one_line = [](const std::string& s) { return std::count(s.begin(), s.end(), '\n') <= 1; };

  auto r = runCli("eval mot --gt " + dir + "/gt.txt --pred " + dir + "/a.txt --gt " + dir + "/gt.txt");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("--pred"), std::string::npos) << r.err;
  EXPECT_TRUE(one_line(r.err)) << r.err;

  r = runCli("eval mot --gt " + dir + "/missing.txt --pred " + dir + "/a.txt");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find(dir + "/missing.txt"), std::string::npos) << r.err;
  EXPECT_TRUE(one_line(r.err)) << r.err;

  r = runCli("eval mot --gt " + dir + "/gt.txt --pred " + dir + "/broken.txt");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find(dir + "/broken.txt:2"), std::string::npos) << r.err;
  EXPECT_TRUE(one_line(r.err)) << r.err;

  r = runCli("eval mot --gt " + dir + "/gt.txt --pred " + dir + "/a.txt --devkit-preprocess");
  EXPECT_NE(r.status, 0);  // 10-column gt
  EXPECT_NE(r.err.find(dir + "/gt.txt"), std::string::npos) << r.err;

  r = runCli("eval mot --gt " + dir + "/gt.txt --pred " + dir + "/a.txt --min-iou 1.5");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("min_iou"), std::string::npos) << r.err;
}
