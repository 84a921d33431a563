// The CLI as users meet it (issue 21): one option vocabulary, ground warnings that name the fix,
// output folders that appear whole, simulated runs scored by eval mot, demo's next steps.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "cli_run.h"
#include "support/test_support.h"

namespace fs = std::filesystem;
using rgbd_people::test::CliRun;
using rgbd_people::test::runCli;

namespace {

// A small simulated recording, made once: QVGA, 60 frames; one person walks in and is detected from
// about frame 35 on.
const std::string& usabilityRecording() {
  static const std::string dir = [] {
    const std::string d = fs::temp_directory_path().string() + "/rgbdp_usability_" + std::to_string(::getpid());
    const CliRun r = runCli("-q --set sensor.resolution_scale=0.5 simulate --scenario ktp-back-and-forth-still --frames 60 -o " +
                            d + "/rec");
    EXPECT_EQ(r.status, 0) << r.err;
    return d + "/rec";
  }();
  return dir;
}

// The floor can never be found: the minimum support is larger than any QVGA cloud.
const char* kNoFloor = "--set ground.min_inliers=1000000";

std::vector<nlohmann::json> jsonLinesOfFile(const std::string& path) {
  std::vector<nlohmann::json> out;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(nlohmann::json::parse(line));
  return out;
}

std::size_t pngsIn(const std::string& dir) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().extension() == ".png";
  return n;
}

std::size_t timesFound(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

}  // namespace

// One vocabulary: every command that detects takes the detector, ground and input options by the
// same names (docs/cli.md).
TEST(Usability, EveryDetectingCommandTakesTheDetectorAndGroundOptions) {
  for (const char* cmd : {"detect", "track", "skeleton draw", "bench detect", "action recognize"}) {
    const CliRun help = runCli(std::string(cmd) + " --help");
    ASSERT_EQ(help.status, 0) << cmd;
    for (const char* option : {"--ground", "--camera-height", "--camera-pitch", "--camera-roll", "--svm",
                               "--min-confidence", "--intrinsics", "--intrinsics-file", "--topics"})
      EXPECT_NE(help.out.find(option), std::string::npos) << cmd << " lacks " << option;
    if (std::string(cmd) != "bench detect") {  // its --frames counts the frames per input
      EXPECT_NE(help.out.find("--max-frames"), std::string::npos) << cmd;
    }
  }
  // And they act: with no floor to be found, the mount gives the ground and the person is found.
  const std::string rec = usabilityRecording(), dir = rgbd_people::test::tempDir();
  const std::string mount = " --camera-height 1.1 --camera-pitch 0 --camera-roll 0";
  const CliRun d = runCli(std::string("-q ") + kNoFloor + " detect " + rec + mount + " -o " + dir + "/d.jsonl");
  ASSERT_EQ(d.status, 0) << d.err;
  std::size_t people = 0;
  for (const auto& j : jsonLinesOfFile(dir + "/d.jsonl")) {
    EXPECT_EQ(j["ground"], "mount");
    people += j["detections"].size();
  }
  EXPECT_GE(people, 15u);  // 26 with the floor estimated
  const CliRun t = runCli(std::string("-q ") + kNoFloor + " track " + rec + mount + " -o " + dir + "/t.jsonl --detections " +
                          dir + "/td.jsonl");
  ASSERT_EQ(t.status, 0) << t.err;
  EXPECT_EQ(jsonLinesOfFile(dir + "/td.jsonl").front()["ground"], "mount");
  const CliRun s = runCli(std::string("-q ") + kNoFloor + " skeleton draw " + rec + mount + " --images " + dir + "/sk");
  ASSERT_EQ(s.status, 0) << s.err;
  std::size_t skeletons = 0;
  for (const auto& j : jsonLinesOfFile(dir + "/sk/skeletons.jsonl")) skeletons += j["skeletons"].size();
  EXPECT_GE(skeletons, 5u);
  // Both a plane and a mount, or a pitch without a height: one line saying so.
  rgbd_people::test::expectOneLineError(runCli("detect " + rec + " --ground 0,-1,0,1 --camera-height 1"), "--ground",
                                        "not both");
  rgbd_people::test::expectOneLineError(runCli("track " + rec + " --camera-pitch -10"), "--camera-pitch",
                                        "needs --camera-height");
}

// A run without ground says so once, with the fix; the JSON Lines and the summary say it per frame.
TEST(Usability, NoGroundSaysWhyOnceAndNamesTheFix) {
  const std::string rec = usabilityRecording(), dir = rgbd_people::test::tempDir();
  for (const std::string& cmd : {"detect " + rec + " -o " + dir + "/d.jsonl", "track " + rec + " -o " + dir + "/t.jsonl",
                                 "skeleton draw " + rec + " --max-frames 8 --images " + dir + "/sk"}) {
    const CliRun r = runCli(std::string(kNoFloor) + " " + cmd);
    ASSERT_EQ(r.status, 0) << cmd << "\n" << r.err;
    EXPECT_EQ(timesFound(r.err, "no ground plane"), 1u) << cmd << "\n" << r.err;  // the first frame only
    EXPECT_NE(r.err.find("frame 0: no ground plane"), std::string::npos) << cmd << "\n" << r.err;
    EXPECT_NE(r.err.find("--camera-height H"), std::string::npos) << cmd << "\n" << r.err;
    // The end of the run: nobody detected, because of the ground.
    EXPECT_NE(r.err.find("nobody detected: no frame had a ground plane"), std::string::npos) << cmd << "\n" << r.err;
  }
  for (const auto& j : jsonLinesOfFile(dir + "/d.jsonl")) EXPECT_EQ(j["ground"], "not_found");
  const CliRun r = runCli(std::string(kNoFloor) + " detect " + rec + " -o " + dir + "/d2.jsonl");
  EXPECT_NE(r.err.find("ground: not_found 60 (60 frames without ground)"), std::string::npos) << r.err;
  // With ground, a frame range without people says that instead.
  const CliRun empty = runCli("detect " + rec + " --max-frames 5 -o " + dir + "/d3.jsonl");
  ASSERT_EQ(empty.status, 0) << empty.err;
  EXPECT_EQ(empty.err.find("no ground plane"), std::string::npos) << empty.err;
  EXPECT_NE(empty.err.find("nobody detected in the 5 frames with a ground plane"), std::string::npos) << empty.err;
}

// --images appears whole or not at all; a re-run replaces it; a folder it did not write is refused.
TEST(Usability, ImagesFolderIsWholeAndReplacedNotMixed) {
  const std::string rec = usabilityRecording(), dir = rgbd_people::test::tempDir();
  const std::string img = dir + "/img";
  ASSERT_EQ(runCli("-q detect " + rec + " --max-frames 6 -o " + dir + "/d.jsonl --images " + img).status, 0);
  EXPECT_EQ(pngsIn(img), 6u);
  ASSERT_EQ(runCli("-q detect " + rec + " --max-frames 3 -o " + dir + "/d.jsonl --images " + img).status, 0);
  EXPECT_EQ(pngsIn(img), 3u);  // the shorter re-run's pictures only
  ASSERT_EQ(runCli("-q track " + rec + " --max-frames 4 -o " + dir + "/t.jsonl --images " + img).status, 0);
  EXPECT_EQ(pngsIn(img), 4u);
  // A folder of the user's own is kept, with a one-line error naming --force.
  const std::string mine = dir + "/mine";
  rgbd_people::test::writeText(mine + "/notes.txt", "mine");
  for (const std::string& cmd : {"detect " + rec + " -o " + dir + "/x.jsonl --images " + mine,
                                 "skeleton draw " + rec + " --images " + mine, "track " + rec + " -o " + dir + "/y.jsonl --images " + mine}) {
    const CliRun r = runCli(cmd + " --max-frames 2");
    rgbd_people::test::expectOneLineError(r, cmd, "--force");
    EXPECT_EQ(rgbd_people::test::readText(mine + "/notes.txt"), "mine") << cmd;
  }
  ASSERT_EQ(runCli("-q detect " + rec + " --max-frames 2 -o " + dir + "/x.jsonl --force --images " + mine).status, 0);
  EXPECT_FALSE(fs::exists(mine + "/notes.txt"));
  EXPECT_EQ(pngsIn(mine), 2u);
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << e.path();
}

// simulate writes MOTChallenge gt.txt; eval mot takes the recording folder itself too.
TEST(Usability, SimulatedRunsAreScoredByEvalMot) {
  const std::string rec = usabilityRecording(), dir = rgbd_people::test::tempDir();
  ASSERT_TRUE(fs::exists(rec + "/gt/gt.txt"));
  std::ifstream gt(rec + "/gt/gt.txt");
  std::string first;
  ASSERT_TRUE(std::getline(gt, first));
  EXPECT_EQ(std::count(first.begin(), first.end(), ','), 8) << first;  // MOT16/17's 9 columns
  ASSERT_EQ(runCli("-q track " + rec + " --mot " + dir + "/m.txt -o " + dir + "/t.jsonl").status, 0);
  const CliRun folder = runCli("eval mot --json --gt " + rec + " --pred " + dir + "/m.txt");
  ASSERT_EQ(folder.status, 0) << folder.err;
  const auto j = nlohmann::json::parse(folder.out);
  ASSERT_TRUE(j["sequences"].contains("rec")) << folder.out;
  const double mota = j["overall"]["mota"].get<double>();
  EXPECT_GT(mota, 0.0);
  const CliRun three_d = runCli("eval mot --3d --json --gt " + rec + " --pred " + dir + "/m.txt");
  ASSERT_EQ(three_d.status, 0) << three_d.err;
  const CliRun file = runCli("eval mot --json --gt " + rec + "/gt/gt.txt --pred " + dir + "/m.txt");
  ASSERT_EQ(file.status, 0) << file.err;
  // gt.txt marks the same people don't care (consider 0) as the folder's truth below --min-visible.
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(file.out)["overall"]["mota"].get<double>(), mota);
  // A folder that is not a recording: one line that says what is expected.
  fs::create_directories(dir + "/empty");
  rgbd_people::test::expectOneLineError(runCli("eval mot --gt " + dir + "/empty --pred " + dir + "/m.txt"), "eval mot",
                                        "not a recording");
}

// demo prints its next steps; each runs as printed (eval tracking with fewer frames, for time).
TEST(Usability, DemosNextStepsAllWork) {
  const std::string dir = rgbd_people::test::tempDir() + "/demo";
  const CliRun demo = runCli("-q --set sensor.resolution_scale=0.5 demo --frames 40 --scenario ktp-back-and-forth-still --output " + dir);
  ASSERT_EQ(demo.status, 0) << demo.err;
  std::istringstream lines(demo.out.substr(demo.out.find("Next")));
  std::string line;
  std::getline(lines, line);
  int steps = 0;
  while (std::getline(lines, line)) {
    const std::size_t at = line.find("rgbd-people ");
    if (at == std::string::npos) continue;
    std::string cmd = line.substr(at + 12, line.find("    #") - at - 12);
    if (cmd.find("eval tracking") == 0) cmd += " --frames 3 --no-stress";
    const CliRun r = runCli("-q --set sensor.resolution_scale=0.5 " + cmd);
    EXPECT_EQ(r.status, 0) << cmd << "\n" << r.err;
    ++steps;
  }
  EXPECT_EQ(steps, 3) << demo.out;
  EXPECT_TRUE(fs::exists(dir + "/tracks.mp4"));
}

// The scenario list counts each scenario's frames with people; a run with few says so.
TEST(Usability, ScenarioListCountsFramesWithPeople) {
  const CliRun list = runCli("simulate --list");
  ASSERT_EQ(list.status, 0) << list.err;
  const std::regex count(R"(ktp-back-and-forth-still .*\[377 frames, (\d+) with people in view\])");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(list.out, m, count)) << list.out;
  EXPECT_GT(std::stoi(m[1]), 200);
  const std::string dir = rgbd_people::test::tempDir();
  const CliRun few = runCli("--set sensor.resolution_scale=0.25 simulate --scenario ktp-back-and-forth-still --frames 20 -o " + dir + "/r");
  ASSERT_EQ(few.status, 0) << few.err;
  EXPECT_NE(few.err.find("frames with people in view"), std::string::npos) << few.err;
  EXPECT_NE(few.err.find("only 0 of the 20 frames show a person"), std::string::npos) << few.err;
}

// info names the size the intrinsics were calibrated at, whichever way they were given.
TEST(Usability, InfoPrintsTheCalibratedSizeOfTheIntrinsics) {
  const std::string rec = usabilityRecording(), dir = rgbd_people::test::tempDir();
  // A folder of image pairs: the recording's depth PNGs read as pairs need intrinsics.
  const CliRun six = runCli("info --json --max-frames 1 --intrinsics 525,525,319.5,239.5,640,480 " + rec);
  ASSERT_EQ(six.status, 0) << six.err;
  const auto j6 = nlohmann::json::parse(six.out)["intrinsics_given"];
  EXPECT_EQ(j6["calibrated_at"], "640x480");
  EXPECT_EQ(j6["rescaled_to"], "320x240");
  const CliRun four = runCli("info --json --max-frames 1 --intrinsics 262.5,262.5,159.5,119.5 " + rec);
  ASSERT_EQ(four.status, 0) << four.err;
  const auto j4 = nlohmann::json::parse(four.out);
  EXPECT_EQ(j4["intrinsics_given"]["calibrated_at"], "the input's own size (four numbers)");
  EXPECT_FALSE(j4["intrinsics_given"].contains("rescaled_to"));
  EXPECT_EQ(j4["depth_intrinsics"]["fx"], 262.5);
  rgbd_people::test::writeText(dir + "/k.yaml", "fx: 262.5\nfy: 262.5\ncx: 159.5\ncy: 119.5\n");
  rgbd_people::test::expectOneLineError(runCli("info --intrinsics-file " + dir + "/k.yaml " + rec), "k.yaml",
                                        "give width and height");
}

// Frame limits: --max-frames 0 means all, as --frames 0 does elsewhere.
TEST(Usability, MaxFramesZeroMeansAll) {
  const std::string rec = usabilityRecording(), dir = rgbd_people::test::tempDir();
  ASSERT_EQ(runCli("-q detect " + rec + " --max-frames 0 -o " + dir + "/d.jsonl").status, 0);
  EXPECT_EQ(jsonLinesOfFile(dir + "/d.jsonl").size(), 60u);
  const CliRun info = runCli("info --json --max-frames 0 " + rec);
  ASSERT_EQ(info.status, 0) << info.err;
  EXPECT_EQ(nlohmann::json::parse(info.out)["frames_read"], 60);
}

// Skeleton sources have one set of names; renamed options are gone, not silently different.
TEST(Usability, OneVocabularyForSkeletonsAndCounts) {
  const std::string rec = usabilityRecording(), dir = rgbd_people::test::tempDir();
  rgbd_people::test::expectOneLineError(runCli("track " + rec + " --skeletons tracker"), "track", "estimated");
  const CliRun est = runCli("-q track " + rec + " --max-frames 2 --skeletons estimated -o " + dir + "/t.jsonl");
  EXPECT_EQ(est.status, 0) << est.err;
  const CliRun flag = runCli("-q track " + rec + " --max-frames 2 -o " + dir + "/t2.jsonl --skeletons");
  EXPECT_EQ(flag.status, 0) << flag.err;
  rgbd_people::test::expectOneLineError(
      runCli("action recognize " + rec + " --train-dataset " + rec + " --skeletons recorded"), "recognize",
      "must be tracker or estimated");
  const CliRun images = runCli("skeleton train --images 5 -o x.rgbf");  // now --views
  EXPECT_EQ(images.status, 2) << images.err;
  EXPECT_EQ(rgbd_people::test::lineCount(images.err), 1) << images.err;
  // --set is the global one everywhere (reid model build's split is --split).
  rgbd_people::test::expectOneLineError(runCli("reid model build --suite ias-like-b --set probe --output x"), "--set",
                                        "--set probe: expected section.key=value");
  for (const char* now : {"skeleton train --help", "reid model build --help"}) {
    const CliRun r = runCli(now);
    EXPECT_NE(r.out.find(std::string(now).find("train") != std::string::npos ? "--views" : "--split"), std::string::npos)
        << now;
  }
}

// Per-frame lines only with -v; the summary on its own line; no format mentioned that is not read.
TEST(Usability, QuietByDefaultAndOnlyFormatsThatAreRead) {
  const std::string rec = usabilityRecording(), dir = rgbd_people::test::tempDir();
  const CliRun quiet = runCli("skeleton draw " + rec + " --max-frames 3 --images " + dir + "/a");
  ASSERT_EQ(quiet.status, 0) << quiet.err;
  EXPECT_EQ(quiet.err.find("frame 1 "), std::string::npos) << quiet.err;
  EXPECT_EQ(rgbd_people::test::lineCount(quiet.err), 2) << quiet.err;  // the hint (nobody in frames 0-2) + summary
  const CliRun verbose = runCli("-v skeleton draw " + rec + " --max-frames 3 --images " + dir + "/b");
  EXPECT_NE(verbose.err.find("frame 1 "), std::string::npos) << verbose.err;
  for (const char* cmd : {"action recognize", "track", "detect", "info", "convert", "skeleton draw"}) {
    const CliRun help = runCli(std::string(cmd) + " --help");
    EXPECT_EQ(help.out.find("ONI"), std::string::npos) << cmd;
    EXPECT_EQ(help.out.find(".oni"), std::string::npos) << cmd;
  }
  rgbd_people::test::writeText(dir + "/x.oni", "not read");
  const CliRun oni = runCli("info " + dir + "/x.oni");
  EXPECT_EQ(oni.status, 1) << oni.err;
}

// convert from an input with ground truth carries it over, MOTChallenge gt.txt included.
TEST(Usability, ConvertKeepsTheInputsGroundTruth) {
  const std::string rec = usabilityRecording(), dir = rgbd_people::test::tempDir();
  const CliRun r = runCli("convert " + rec + " --max-frames 45 -o " + dir + "/copy");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("with the input's ground truth"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(dir + "/copy/groundtruth.jsonl"));
  ASSERT_TRUE(fs::exists(dir + "/copy/gt/gt.txt"));
  // The same rows as the original's first 45 frames.
  std::ifstream a(rec + "/gt/gt.txt"), b(dir + "/copy/gt/gt.txt");
  std::string la, lb;
  std::size_t rows = 0;
  while (std::getline(b, lb)) {
    ASSERT_TRUE(std::getline(a, la));
    EXPECT_EQ(la, lb);
    ++rows;
  }
  EXPECT_GT(rows, 10u);
}

// On a terminal, the progress bar ends before the summary line, and a warning does not land in it.
TEST(Usability, ProgressBarEndsBeforeTheSummary) {
  const std::string rec = usabilityRecording(), dir = rgbd_people::test::tempDir();
  // `script` gives the command a terminal; its output is what a user would see.
  for (const std::string& cmd : {"simulate --scenario ktp-back-and-forth-still --frames 10 -o " + dir + "/s",
                                 "detect " + rec + " -o " + dir + "/d.jsonl --max-frames 10",
                                 "convert " + rec + " -o " + dir + "/c --max-frames 10"}) {
    const std::string full = "--set sensor.resolution_scale=0.25 " + cmd;
    const std::string shell = "script -qec \"" + std::string(RGBDP_CLI) + " " + full + "\" /dev/null";
    FILE* p = ::popen(shell.c_str(), "r");
    ASSERT_NE(p, nullptr);
    std::string out;
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
    ASSERT_EQ(::pclose(p), 0) << cmd << "\n" << out;
    const std::size_t bar = out.rfind("100%");
    ASSERT_NE(bar, std::string::npos) << cmd << "\n" << out;
    // The summary ("info", coloured on a terminal) comes after the finished bar, on a line of its own.
    const std::size_t summary = out.find("info", bar), line_end = out.find('\n', bar);
    ASSERT_NE(summary, std::string::npos) << cmd << "\n" << out;
    EXPECT_LT(line_end, summary) << cmd << "\n" << out;
    EXPECT_EQ(out.substr(bar, line_end - bar).find("info"), std::string::npos) << cmd << "\n" << out;
  }
}

// A floor that returns no depth (issue 27): nobody is found without the mount, the people with it;
// the tracking suite reports both.
TEST(Usability, MountScenariosNeedTheCameraHeight) {
  const std::string dir = rgbd_people::test::tempDir();
  const CliRun list = runCli("simulate --list");
  for (const char* name : {"mount-h0.5-up15", "mount-h0.8-level", "mount-h1.2-down10", "mount-h1.8-down30"})
    EXPECT_NE(list.out.find(name), std::string::npos) << name;
  const CliRun print = runCli("simulate --scenario mount-h1.2-down10 --print");
  EXPECT_NE(print.out.find("floor_reflectivity: 0"), std::string::npos) << print.out;
  ASSERT_EQ(runCli("-q --set sensor.resolution_scale=0.5 simulate --scenario mount-h1.2-down10 --frames 30 -o " + dir + "/m").status, 0);
  const CliRun without = runCli("detect " + dir + "/m -o " + dir + "/a.jsonl");
  ASSERT_EQ(without.status, 0) << without.err;
  EXPECT_NE(without.err.find("nobody detected: no frame had a ground plane"), std::string::npos) << without.err;
  const CliRun with = runCli("-q detect " + dir + "/m --camera-height 1.2 --camera-pitch -10 -o " + dir + "/b.jsonl");
  ASSERT_EQ(with.status, 0) << with.err;
  std::size_t people = 0;
  for (const auto& j : jsonLinesOfFile(dir + "/b.jsonl")) people += j["detections"].size();
  EXPECT_GE(people, 2u * 30u);  // three people in view; at least two found per frame on average
  const CliRun suite = runCli("-q --set sensor.resolution_scale=0.5 eval tracking --suite mount-like --frames 30 --no-stress "
                              "--ablations none --json");
  ASSERT_EQ(suite.status, 0) << suite.err;
  const auto j = nlohmann::json::parse(suite.out);
  const double without_mount = j["overall"]["mota"].get<double>();
  ASSERT_EQ(j["variants"].size(), 2u);
  EXPECT_EQ(j["variants"][0]["group"], "ground");
  EXPECT_EQ(j["variants"][1]["group"], "ground");
  const double with_mount = j["variants"][0]["2d"]["mota"].get<double>();
  const double with_imu = j["variants"][1]["2d"]["mota"].get<double>();  // height given, tilt from gravity
  EXPECT_LT(without_mount, 0.1);
  EXPECT_GT(with_mount, 0.62);  // 67.0 % on this reduced run (QVGA, 30 frames per video); 65.8 % on the full suite
  EXPECT_GT(with_imu, 0.61);    // 66.0 % on this reduced run
}
