// End-to-end tests of the rgbd-people tool: exit codes, one-line errors, outputs.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_run.h"
#include "support/test_support.h"

namespace fs = std::filesystem;
using namespace rgbd_people;

namespace {

using test::CliRun;
}  // namespace

TEST(Cli, HelpForEverySubcommand) {
  for (const char* sub : {"", "info", "config", "config dump", "convert", "demo", "simulate", "detect", "track", "eval detect",
                          "eval mot", "eval tracking", "bench detect"}) {
    const CliRun r = rgbd_people::test::runCli(std::string(sub) + " --help");
    EXPECT_EQ(r.status, 0) << sub;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << sub << ": " << r.out;
  }
  EXPECT_NE(rgbd_people::test::runCli("--version").out.find("rgbd-people "), std::string::npos);
  EXPECT_NE(rgbd_people::test::runCli("").status, 0);  // a subcommand is required
}

TEST(Cli, ConfigDumpLoadsBack) {
  const std::string dir = test::tempDir();
  const CliRun dump = rgbd_people::test::runCli("--set io.kinect_fx=580 config dump");
  ASSERT_EQ(dump.status, 0) << dump.err;
  EXPECT_NE(dump.out.find("kinect_fx: 580"), std::string::npos);
  rgbd_people::test::writeText(dir + "/c.yaml", dump.out);
  const CliRun check = rgbd_people::test::runCli("config check " + dir + "/c.yaml");
  EXPECT_EQ(check.status, 0) << check.err;
  rgbd_people::test::writeText(dir + "/bad.yaml", "io:\n  kinect_fx: abc\n  bogus: 3\n");
  const CliRun bad = rgbd_people::test::runCli("config check " + dir + "/bad.yaml");
  EXPECT_EQ(bad.status, 1);
  EXPECT_EQ(rgbd_people::test::lineCount(bad.err), 1) << bad.err;
  EXPECT_NE(bad.err.find("bad.yaml (io."), std::string::npos) << bad.err;
  // Values out of range: every one named with its key and the range it must lie in.
  rgbd_people::test::writeText(dir + "/range.yaml", "detector:\n  voxel_size: 0\n  use_image: always\nground:\n  mode: fixed\ntracker:\n  gate_probability: 2\n");
  const CliRun range = rgbd_people::test::runCli("config check " + dir + "/range.yaml");
  EXPECT_EQ(range.status, 1);
  EXPECT_EQ(rgbd_people::test::lineCount(range.err), 3) << range.err;
  EXPECT_NE(range.err.find("range.yaml (detector.voxel_size): must lie in [0.005, 0.5] m"), std::string::npos) << range.err;
  EXPECT_NE(range.err.find("range.yaml (ground.coefficients): mode fixed needs a,b,c,d"), std::string::npos) << range.err;
  EXPECT_NE(range.err.find("range.yaml (tracker.gate_probability): "), std::string::npos) << range.err;
  // An enumeration takes its names only, and says which.
  rgbd_people::test::writeText(dir + "/enum.yaml", "detector:\n  use_image: sometimes\n");
  const CliRun e = rgbd_people::test::runCli("config check " + dir + "/enum.yaml");
  EXPECT_EQ(e.status, 1);
  EXPECT_NE(e.err.find("enum.yaml (detector.use_image): 'sometimes': must be auto, never or always"), std::string::npos)
      << e.err;
}

TEST(Cli, BadInputGivesOneLineErrorNamingTheFile) {
  const std::string dir = test::tempDir();
  fs::create_directories(dir + "/empty");
  rgbd_people::test::writeText(dir + "/trunc.pcd", "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                            "WIDTH 4\nHEIGHT 2\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 8\nDATA binary\nabc");
  rgbd_people::test::writeText(dir + "/x.unknown", "hello");
  struct Case {
    std::string args, needle;
  } cases[] = {
      {"info " + dir + "/missing.pcd", "missing.pcd"},
      {"info " + dir + "/empty", "empty"},
      {"info " + dir + "/trunc.pcd", "trunc.pcd"},
      {"info " + dir + "/x.unknown", "x.unknown"},
      {"info --intrinsics 0,525,319.5,239.5 " + dir + "/trunc.pcd", "fx"},
      {"convert " + dir + "/trunc.pcd -o " + dir + "/out", "trunc.pcd"},
      {"--config " + dir + "/nope.yaml info " + dir, "nope.yaml"},
      {"simulate --scenario " + dir + "/nope.yaml -o " + dir + "/out", "nope.yaml"},
      {"simulate --scenario ktp-nothing -o " + dir + "/out", "ktp-nothing"},
      {"simulate --scenario " + dir + "/bad_scenario.yaml -o " + dir + "/out", "bad_scenario.yaml: people[0].script[0]"},
      {"simulate --scenario ktp-still", "--output"},
  };
  rgbd_people::test::writeText(dir + "/bad_scenario.yaml", "people: [{script: [{fly: 1}]}]\n");
  for (const Case& c : cases) {
    const CliRun r = rgbd_people::test::runCli(c.args);
    EXPECT_EQ(r.status, 1) << c.args << "\n" << r.err;
    EXPECT_EQ(rgbd_people::test::lineCount(r.err), 1) << c.args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("rgbd-people: error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << "\n" << r.err;
  }
  EXPECT_FALSE(fs::exists(dir + "/out"));
}

TEST(Cli, DemoWritesEveryOutput) {
  const std::string dir = test::tempDir() + "/demo";
  const CliRun r = rgbd_people::test::runCli("demo --frames 4 --scenario actions --output " + dir);
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"recording/recording.yaml", "tracks.jsonl", "tracks_mot.txt", "detections.jsonl", "annotated.png",
                        "demo.mp4", "topview.png"})
    EXPECT_TRUE(fs::exists(fs::path(dir) / f)) << f;
  // It tracks and scores the tracks against the ground truth, and says so.
  EXPECT_NE(r.out.find("detected and tracked"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("2D MOTA"), std::string::npos) << r.out;
  const CliRun info = rgbd_people::test::runCli("info --json " + dir + "/recording");
  ASSERT_EQ(info.status, 0) << info.err;
  const auto j = nlohmann::json::parse(info.out);
  EXPECT_EQ(j["kind"], "recording");
  EXPECT_EQ(j["frames_read"], 4);
  EXPECT_EQ(j["depth_resolution"], "640x480");
  EXPECT_EQ(j["ground_truth"]["frames"], 4);
  EXPECT_EQ(j["ground_truth"]["person_instances"].get<int>(), 4);  // one actor in each frame
  EXPECT_NEAR(j["time_span"]["mean_rate_hz"].get<double>(), 30.0, 1e-6);
}

TEST(Cli, InfoOnRealKinectFrames) {
  RGBDP_REQUIRE_SHARED("kinect-negatives");
  const CliRun r = rgbd_people::test::runCli("info --json " + test::sharedData("kinect-negatives"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["kind"], "pcd");
  EXPECT_EQ(j["frames_read"], 3);
  EXPECT_EQ(j["depth_resolution"], "640x480");
  EXPECT_NEAR(j["depth_intrinsics"]["fx"].get<double>(), 525.0, 5.0);
  EXPECT_GT(j["depth"]["min_m"].get<double>(), 0.4);
  EXPECT_LT(j["depth"]["max_m"].get<double>(), 3.0);
  EXPECT_NEAR(j["time_span"]["duration"].get<double>(), 0.518, 0.01);  // stamps from the file names
}

// `--intrinsics fx,fy,cx,cy` are the images' own (issue 21: they were rescaled as if calibrated at
// 640x480, halving fx on a 320x240 clip); with a size, they are scaled to the images.
TEST(Cli, IntrinsicsWithoutASizeAreTheImagesOwn) {
  RGBDP_REQUIRE_SHARED("utd-mhad-depth-dev/a10_s1_t1");
  const std::string clip = test::sharedData("utd-mhad-depth-dev/a10_s1_t1");
  for (const std::string& given : {std::string("285.63,285.63,159.5,119.5"), std::string("571.26,571.26,319.5,239.5,640,480")}) {
    const CliRun r = rgbd_people::test::runCli("info --json --intrinsics " + given + " " + clip);
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["depth_resolution"], "320x240") << given;
    EXPECT_NEAR(j["depth_intrinsics"]["fx"].get<double>(), 285.63, 1e-9) << given;
    EXPECT_NEAR(j["depth_intrinsics"]["cx"].get<double>(), 159.5, 1e-9) << given;
    EXPECT_NEAR(j["depth_intrinsics"]["cy"].get<double>(), 119.5, 1e-9) << given;
  }
}

// -o of simulate and convert replaces an earlier recording or an empty folder, never a folder with
// other files unless --force (issue 21: a notes.txt in it was deleted, exit 0).
TEST(Cli, OutputFolderThatIsNotARecordingIsKept) {
  const std::string dir = test::tempDir();
  rgbd_people::test::writeText(dir + "/mine/notes.txt", "keep me");
  const std::string args = "-q --set sensor.resolution_scale=0.25 simulate --scenario ktp-random-walk-still --frames 2 -o " + dir + "/mine";
  rgbd_people::test::expectOneLineError(rgbd_people::test::runCli(args), args, "is not a recording");
  EXPECT_EQ(rgbd_people::test::readText(dir + "/mine/notes.txt"), "keep me");
  if (test::haveSharedData("kinect-negatives/tiff")) {
    const std::string c = "-q convert " + test::sharedData("kinect-negatives/tiff") + " -o " + dir + "/mine";
    rgbd_people::test::expectOneLineError(rgbd_people::test::runCli(c), c, "is not a recording");
    EXPECT_EQ(rgbd_people::test::readText(dir + "/mine/notes.txt"), "keep me");
  }
  // --force replaces it.
  const CliRun forced = rgbd_people::test::runCli(args + " --force");
  EXPECT_EQ(forced.status, 0) << forced.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/mine/notes.txt"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/mine/recording.yaml"));
  // An earlier recording is replaced.
  const std::string again = "-q --set sensor.resolution_scale=0.25 simulate --scenario ktp-random-walk-still --frames 2 -o " + dir + "/rec";
  ASSERT_EQ(rgbd_people::test::runCli(again).status, 0);
  const CliRun r = rgbd_people::test::runCli(again);
  EXPECT_EQ(r.status, 0) << r.err;
}

// Command-line mistakes: one line naming the command, a suggestion, exit status 2 (issue 21).
TEST(Cli, CommandLineMistakesGiveOneLineWithASuggestion) {
  auto expectUsage = [](const std::string& args, const std::string& needle) {
    const CliRun r = rgbd_people::test::runCli(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_EQ(rgbd_people::test::lineCount(r.err), 1) << args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("rgbd-people: error: ", 0), 0u) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << args << "\n" << r.err;
  };
  expectUsage("trak x.pcd", "unknown command 'trak' (did you mean 'track'?)");
  expectUsage("eval mott", "unknown command 'mott' (did you mean 'mot'?)");
  expectUsage("-q --set a.b=1 simulat", "did you mean 'simulate'?");
  expectUsage("track --bogus x", "unknown option --bogus");
  expectUsage("detect --max-frame 3 x.pcd", "unknown option --max-frame (did you mean --max-frames?)");
  expectUsage("detect --max-frames abc x.pcd", "--max-frames");
  expectUsage("", "rgbd-people --help");
  const CliRun help = rgbd_people::test::runCli("track --help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("Usage"), std::string::npos);
}

TEST(Cli, InfoOnSkeletonFiles) {
  RGBDP_REQUIRE_SHARED("utkinect-action3d");
  const CliRun r = rgbd_people::test::runCli("info --json " + test::sharedData("utkinect-action3d/joints_s01_e01.txt"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["kind"], "utkinect-action3d");
  EXPECT_EQ(j["frames"], 545);  // 560 rows, repeated frame numbers removed
  const CliRun d = rgbd_people::test::runCli("info --json " + test::sharedData("utkinect-action3d"));
  ASSERT_EQ(d.status, 0) << d.err;
  EXPECT_EQ(nlohmann::json::parse(d.out)["sequences"], 20);
}

TEST(Cli, ConvertToRecording) {
  RGBDP_REQUIRE_SHARED("kinect-negatives/tiff");
  const std::string dir = test::tempDir() + "/rec";
  const CliRun r = rgbd_people::test::runCli("-q convert " + test::sharedData("kinect-negatives/tiff") + " -o " + dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const CliRun info = rgbd_people::test::runCli("info --json " + dir);
  ASSERT_EQ(info.status, 0) << info.err;
  EXPECT_EQ(nlohmann::json::parse(info.out)["frames_read"], 3);
}

TEST(Cli, InterruptLeavesNoPartialOutput) {
  const std::string dir = test::tempDir();
  const std::string out = dir + "/demo";
  // A long demo, interrupted after a moment: exit 130, nothing at the output path, no temporaries.
  // The signal is sent once the run is under way (its temporary recording folder exists), so the
  // handlers are installed; a slow (sanitizer) build just takes longer to get there.
  const std::string cmd = std::string(RGBDP_CLI) + " -q demo --frames 3000 --output " + out + " & pid=$!; " +
                          "for i in $(seq 600); do ls " + out + " 2>/dev/null | grep -q tmp && break; sleep 0.1; done; " +
                          "kill -INT $pid; wait $pid; echo $? > " + dir + "/status";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream status(dir + "/status");
  int code = -1;
  status >> code;
  EXPECT_EQ(code, 130);
  EXPECT_FALSE(fs::exists(out + "/recording"));
  if (fs::exists(out))
    for (const auto& e : fs::recursive_directory_iterator(out)) ADD_FAILURE() << "left behind: " << e.path();
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

TEST(Cli, SimulateListsPrintsAndWritesScenarios) {
  const CliRun list = rgbd_people::test::runCli("simulate --list");
  ASSERT_EQ(list.status, 0) << list.err;
  EXPECT_EQ(rgbd_people::test::lineCount(list.out), 32) << list.out;  // 24 ktp, 3 reid, actions, 4 mount
  EXPECT_NE(list.out.find("ktp-group-rotation"), std::string::npos);
  const std::string dir = test::tempDir();
  // --print gives a scenario file that simulate takes back.
  const CliRun print = rgbd_people::test::runCli("simulate --scenario ktp-random-walk-still --seed 4 --print");
  ASSERT_EQ(print.status, 0) << print.err;
  rgbd_people::test::writeText(dir + "/rw.yaml", print.out);
  const CliRun a = rgbd_people::test::runCli("-q --set sensor.resolution_scale=0.25 simulate --scenario " + dir + "/rw.yaml --seed 4 --frames 6 -o " + dir + "/a");
  ASSERT_EQ(a.status, 0) << a.err;
  const CliRun b = rgbd_people::test::runCli("-q --set sensor.resolution_scale=0.25 simulate --scenario ktp-random-walk-still --seed 4 --frames 6 -o " + dir + "/b");
  ASSERT_EQ(b.status, 0) << b.err;
  // Same scenario, same seed: the same recording, byte for byte.
  for (const char* f : {"frames.jsonl", "groundtruth.jsonl", "depth/000005.png", "color/000005.png", "mask/000005.png"}) {
    std::ifstream fa(dir + "/a/" + f, std::ios::binary), fb(dir + "/b/" + f, std::ios::binary);
    const std::string sa((std::istreambuf_iterator<char>(fa)), {}), sb((std::istreambuf_iterator<char>(fb)), {});
    EXPECT_FALSE(sa.empty()) << f;
    EXPECT_EQ(sa, sb) << f;
  }
  const CliRun info = rgbd_people::test::runCli("info --json " + dir + "/b");
  ASSERT_EQ(info.status, 0) << info.err;
  const auto j = nlohmann::json::parse(info.out);
  EXPECT_EQ(j["frames_read"], 6);
  EXPECT_EQ(j["depth_resolution"], "160x120");
}

TEST(Cli, DetectFindsTheFivePeopleAndWritesJsonLines) {
  RGBDP_REQUIRE_SHARED("pcl-five-people/five_people.pcd");
  const std::string dir = test::tempDir();
  const CliRun r = rgbd_people::test::runCli("-q detect " + test::sharedData("pcl-five-people/five_people.pcd") + " -o " + dir + "/d.jsonl --images " +
                       dir + "/img");
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(dir + "/d.jsonl");
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  const auto j = nlohmann::json::parse(line);
  EXPECT_EQ(j["frame"], 0);
  ASSERT_EQ(j["detections"].size(), 5u);
  for (const auto& d : j["detections"]) {
    for (const char* k : {"confidence", "camera_xyz", "world_xyz", "box", "height", "occluded"}) EXPECT_TRUE(d.contains(k)) << k;
    EXPECT_GT(d["height"].get<double>(), 1.3);
  }
  EXPECT_TRUE(fs::exists(dir + "/img/000000.png"));
  // PCL's unit-test setting through the flags: given ground, PCL's SVM, threshold -1.5.
  const CliRun p = rgbd_people::test::runCli("-q --set detector.voxel_size=0.06 detect " + test::sharedData("pcl-five-people/five_people.pcd") +
                       " --ground -0.0103586,0.997011,0.0765573,-1.26614 --svm " +
                       test::sharedData("pcl-people-svm/trainedLinearSVMForPeopleDetectionWithHOG.yaml") + " --min-confidence -1.5");
  ASSERT_EQ(p.status, 0) << p.err;
  EXPECT_EQ(nlohmann::json::parse(p.out)["detections"].size(), 5u);
  // Bad input: a one-line error naming the problem.
  const CliRun bad = rgbd_people::test::runCli("detect " + test::sharedData("pcl-five-people/five_people.pcd") + " --ground 1,2,x,4");
  EXPECT_EQ(bad.status, 1);
  EXPECT_EQ(rgbd_people::test::lineCount(bad.err), 1) << bad.err;
  EXPECT_NE(bad.err.find("ground"), std::string::npos) << bad.err;
}

TEST(Cli, BenchDetectAgainstPcl) {
  RGBDP_REQUIRE_SHARED("pcl-five-people/five_people.pcd");
  const std::string svm = test::sharedData("pcl-people-svm/trainedLinearSVMForPeopleDetectionWithHOG.yaml");
  const CliRun ours = rgbd_people::test::runCli("bench detect --baseline none --frames 1 --repeat 1 --json " +
                          test::sharedData("pcl-five-people/five_people.pcd"));
  ASSERT_EQ(ours.status, 0) << ours.err;
  EXPECT_GT(nlohmann::json::parse(ours.out)["ours_ms_median"].get<double>(), 0.0);
  const CliRun r = rgbd_people::test::runCli("bench detect --svm " + svm + " --frames 1 --repeat 1 --json --depth qvga " +
                       test::sharedData("pcl-five-people/five_people.pcd"));
  if (r.status != 0 && r.err.find("no PCL baseline") != std::string::npos) GTEST_SKIP() << "built without PCL";
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"ours_ms_median", "pcl_ms_median", "speedup", "peak_rss_mb", "profile_ms_median"}) EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["ours_detections"], 5);
  EXPECT_EQ(j["pcl_detections"], 5);
  EXPECT_EQ(j["matched_detections"], 5);
  const CliRun nosvm = rgbd_people::test::runCli("bench detect --frames 1 " + test::sharedData("pcl-five-people/five_people.pcd"));
  EXPECT_EQ(nosvm.status, 1);
  EXPECT_NE(nosvm.err.find("--svm"), std::string::npos) << nosvm.err;
}
