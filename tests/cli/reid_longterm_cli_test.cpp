// End-to-end tests of `rgbd-people reid bench` / `reid eval` with the long-term methods (pcm,
// pcm-no-warp, skeleton, pcm+skeleton, face, face+skeleton): JSON shaped like Tables 4.2 / 4.4, the plots, one-line errors;
// `reid model build / view` (body models as PLY / PCD and PNG).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <utility>
#include <vector>
#include <string>

#include "cli_run.h"
#include "support/test_support.h"

namespace fs = std::filesystem;

namespace {

using rgbd_people::test::CliRun;
const char* kSmallLongTerm = "-q --set sensor.resolution_scale=0.5";

TEST(ReidLongTermCli, BenchPrintsTablesAndWritesPlots) {
  const std::string dir = rgbd_people::test::tempDir();
  const std::string cmc = dir + "/cmc.png", rank = dir + "/rank.png";
  const std::string args = std::string(kSmallLongTerm) +
                           " reid bench --suite ias-like-a --method pcm --method pcm-no-warp --method skeleton "
                           "--method pcm+skeleton --method face --method face+skeleton --people 3 --frames 10 --json --cmc-plot " + cmc +
                           " --ranking-plot " + rank;
  const CliRun r = rgbd_people::test::runCli(args);
  ASSERT_EQ(r.status, 0) << args << "\n" << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["suite"], "ias-like-a");
  for (const char* m : {"pcm", "pcm-no-warp", "skeleton", "pcm+skeleton"}) {
    ASSERT_TRUE(j["methods"].contains(m)) << m;
    const auto& t = j["methods"][m]["test"];
    EXPECT_GE(t["rank1"].get<double>(), 0.0);
    EXPECT_LE(t["rank1"].get<double>(), 1.0);
    EXPECT_EQ(t["cmc"].size(), 3u);
    EXPECT_TRUE(j["methods"][m]["cross_validation"].is_object()) << m;
  }
  // The face methods score the selected frames with a face only (at QVGA few or none: the small
  // heads; ReidLongTermSuite.FaceMethodsScoreTheFramesWithAFace runs them at VGA).
  for (const char* m : {"face", "face+skeleton"}) {
    ASSERT_TRUE(j["methods"].contains(m)) << m;
    EXPECT_LE(j["methods"][m]["probe_frames"].get<int>(), j["methods"]["skeleton"]["probe_frames"].get<int>()) << m;
    EXPECT_LE(j["methods"][m]["gallery_frames"].get<int>(), j["methods"]["skeleton"]["gallery_frames"].get<int>()) << m;
  }
  EXPECT_GT(j["timings"]["fps"].get<double>(), 0.0);
  EXPECT_TRUE(fs::exists(cmc));
  EXPECT_TRUE(fs::exists(rank));
}

TEST(ReidLongTermCli, EvalOnRecordingsSelectsKinectFramesByTheirFaces) {
  // Two sessions of the same 2 people (reid-a: lab; reid-c: office, other clothes; Kinect-like
  // skeletons, faces drawn), every long-term method.
  const std::string dir = rgbd_people::test::tempDir();
  for (const char* s : {"reid-a", "reid-c"}) {
    const std::string args = std::string(kSmallLongTerm) + " simulate --scenario " + s + " --people 2 --seed 4 -o " + dir + "/" + s;
    const CliRun r = rgbd_people::test::runCli(args);
    ASSERT_EQ(r.status, 0) << args << "\n" << r.err;
  }
  const std::string eval = " reid eval --gallery " + dir + "/reid-a --probe " + dir + "/reid-c --folds 0 --json";
  std::string args = std::string(kSmallLongTerm) + eval + " --method pcm --method pcm-no-warp --method skeleton --method pcm+skeleton --method face --method face+skeleton";
  CliRun r = rgbd_people::test::runCli(args);
  ASSERT_EQ(r.status, 0) << args << "\n" << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["rejected"].value("no face near the head joint", 0), 0) << j["rejected"].dump();
  EXPECT_EQ(j["rejected"].count("feet point away from the camera"), 0u) << j["rejected"].dump();
  const int frames = j["methods"]["pcm"]["probe_frames"].get<int>();
  EXPECT_GT(frames, 10);
  for (const char* m : {"pcm", "pcm-no-warp", "skeleton", "pcm+skeleton", "face", "face+skeleton"}) {
    // Every selected Kinect frame has a face: all methods score the same frames.
    EXPECT_EQ(j["methods"][m]["probe_frames"].get<int>(), frames) << m;
    EXPECT_GE(j["methods"][m]["test"]["rank1"].get<double>(), 0.0) << m;
  }
  // 2 people, chance 0.5 (measured: pcm 0.95, skeleton 0.86, face 0.81, face + skeleton 0.87; the
  // no-warp ablation 0.36).
  for (const char* m : {"pcm", "skeleton", "face", "face+skeleton"})
    EXPECT_GT(j["methods"][m]["test"]["rank1"].get<double>(), 0.6) << m;
  // The pose test instead of the faces.
  args = std::string(kSmallLongTerm) + " --set reid_frames.kinect_view_check=pose" + eval + " --method skeleton";
  r = rgbd_people::test::runCli(args);
  ASSERT_EQ(r.status, 0) << args << "\n" << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["rejected"].count("no face near the head joint"), 0u) << j["rejected"].dump();
  EXPECT_GT(j["rejected"].value("feet point away from the camera", 0), 0) << j["rejected"].dump();
  // No face found anywhere: one line that says why and how to select without faces.
  args = std::string(kSmallLongTerm) + " --set reid_face.min_face_px=1000" + eval + " --method skeleton";
  r = rgbd_people::test::runCli(args);
  EXPECT_EQ(r.status, 1) << args << "\n" << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("no face near the head joint"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("kinect_view_check=pose"), std::string::npos) << r.err;
}

TEST(ReidLongTermCli, BadArgumentsGiveOneLineErrors) {
  for (const auto& [args, needle] : std::vector<std::pair<std::string, std::string>>{
           {"reid bench --suite nope --method pcm", "unknown long-term suite 'nope'"},
           {"reid bench --suite ias-like-a --method pcm --method sift", "cannot be mixed"},
           {"reid bench --suite ias-like-a --method skeleton --skeleton-classifier knn --people 2 --frames 2", "knn"}}) {
    const CliRun r = rgbd_people::test::runCli(args);
    EXPECT_EQ(r.status, 1) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << args << "\n" << r.err;
  }
}

TEST(ReidLongTermCli, ModelBuildWritesModelsAndViewRendersThem) {
  const std::string dir = rgbd_people::test::tempDir();
  const std::string ply = dir + "/person2.ply", png = dir + "/person2.png", png2 = dir + "/person2_view.png";
  std::string args = std::string(kSmallLongTerm) + " reid model build --suite ias-like-a --people 2 --frames 12 --person 2 --output " +
                     ply + " --view " + png + " --size 120";
  CliRun r = rgbd_people::test::runCli(args);
  ASSERT_EQ(r.status, 0) << args << "\n" << r.err;
  ASSERT_TRUE(fs::exists(ply));
  EXPECT_GT(fs::file_size(ply), 10000u);
  EXPECT_TRUE(fs::exists(png));
  args = "-q reid model view " + ply + " --output " + png2 + " --size 100";
  r = rgbd_people::test::runCli(args);
  ASSERT_EQ(r.status, 0) << args << "\n" << r.err;
  EXPECT_TRUE(fs::exists(png2));
  // All people into a folder as PCD.
  args = std::string(kSmallLongTerm) + " reid model build --suite ias-like-a --people 2 --frames 12 --format pcd --output " + dir + "/models";
  r = rgbd_people::test::runCli(args);
  ASSERT_EQ(r.status, 0) << args << "\n" << r.err;
  EXPECT_TRUE(fs::exists(dir + "/models/person_2.pcd"));
  EXPECT_TRUE(fs::exists(dir + "/models/person_1.pcd"));
  // A truncated model is a one-line error naming the file.
  const std::string cut = dir + "/cut.ply";
  fs::copy_file(ply, cut, fs::copy_options::overwrite_existing);
  fs::resize_file(cut, fs::file_size(ply) / 2);
  for (const auto& [a, needle] : std::vector<std::pair<std::string, std::string>>{
           {"reid model view " + cut + " --output " + dir + "/x.png", "truncated"},
           {"reid model view " + dir + "/none.pcd --output " + dir + "/x.png", "none.pcd"},
           {"reid model build --output " + dir + "/x.ply", "give --suite or --recording"},
           {"reid model build --suite ias-like-a --people 2 --frames 2 --person 7 --output " + dir + "/x.ply", "no view of person 7"}}) {
    r = rgbd_people::test::runCli(a);
    EXPECT_EQ(r.status, 1) << a << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << a << "\n" << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << a << "\n" << r.err;
  }
}

}  // namespace
