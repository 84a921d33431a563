// Skeleton datasets as clips and protocol splits on the real files (src/action/datasets.cpp).
#include "rgbd_people/action/datasets.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <cmath>
#include <map>
#include <set>

#include "rgbd_people/action/skeleton_descriptor.h"
#include "rgbd_people/pipeline/action_datasets.h"
#include "rgbd_people/core/error.h"
#include "support/test_support.h"

namespace rgbd_people::action {
namespace {

TEST(ActionDatasets, UtkinectClipsAndSplits) {
  RGBDP_REQUIRE_SHARED("utkinect-action3d");
  const SkeletonDataset d = readUtkinectClips(test::sharedData("utkinect-action3d"));
  ASSERT_EQ(d.classes.size(), 10u);
  EXPECT_EQ(d.classes[0], "walk");
  // 20 sequences x 10 actions, one "carry: NaN NaN" entry.
  ASSERT_EQ(d.clips.size(), 199u);
  EXPECT_TRUE(d.warnings.empty());
  EXPECT_EQ(d.clips[0].name, "s01_e01:walk");
  EXPECT_EQ(d.clips[0].subject, 1);
  EXPECT_EQ(d.clips[0].sequence, 1);
  EXPECT_EQ(d.clips[0].frames.size(), 44u);  // unique frame numbers 252..390 in joints_s01_e01.txt
  std::map<int, int> per_subject, per_label;
  for (const SkeletonClip& c : d.clips) {
    ++per_subject[c.subject];
    ++per_label[c.label];
  }
  EXPECT_EQ(per_subject.size(), 10u);
  EXPECT_EQ(per_label.size(), 10u);
  EXPECT_EQ(per_label[4], 19);  // carry

  ActionOptions o;
  const auto clips = datasetFeatures(d, "dP", o);
  ASSERT_EQ(clips.size(), 199u);
  EXPECT_EQ(clips[0].frames.rows, 44);
  EXPECT_EQ(clips[0].frames.cols, 60);
  const auto lopo = protocolSplits(clips, "leave-one-person-out");
  ASSERT_EQ(lopo.size(), 10u);
  std::size_t tested = 0;
  for (const Split& s : lopo) {
    EXPECT_GE(s.test.size(), 19u);
    EXPECT_LE(s.test.size(), 20u);
    EXPECT_EQ(s.train.size() + s.test.size(), 199u);
    std::set<int> train_subjects;
    for (std::size_t i : s.train) train_subjects.insert(clips[i].subject);
    for (std::size_t i : s.test) EXPECT_EQ(train_subjects.count(clips[i].subject), 0u);
    tested += s.test.size();
  }
  EXPECT_EQ(tested, 199u);
  const auto loso = protocolSplits(clips, "leave-one-sequence-out");
  EXPECT_EQ(loso.size(), 199u);
  EXPECT_EQ(loso[5].train.size(), 198u);
}

TEST(ActionDatasets, MsrSampleClipsAndCrossSubject) {
  RGBDP_REQUIRE_SHARED("msr-action3d-sample");
  const SkeletonDataset d = readMsrAction3dClips(test::sharedData("msr-action3d-sample"));
  ASSERT_EQ(d.classes.size(), 20u);
  ASSERT_EQ(d.clips.size(), 20u);
  for (std::size_t i = 0; i < d.clips.size(); ++i) {
    EXPECT_EQ(d.clips[i].label, static_cast<int>(i));
    EXPECT_EQ(d.clips[i].subject, 1);
    EXPECT_EQ(d.clips[i].sequence, 1);
    EXPECT_GE(d.clips[i].frames.size(), 10u);
  }
  EXPECT_EQ(d.clips[0].name, "a01_s01_e01");
  ActionOptions o;
  const auto clips = datasetFeatures(d, "dTOT", o);
  const auto cs = protocolSplits(clips, "cross-subject");
  ASSERT_EQ(cs.size(), 1u);
  EXPECT_EQ(cs[0].train.size(), 20u);  // subject 1 is a training subject (Li et al. 2010)
  EXPECT_EQ(cs[0].test.size(), 0u);
  // With a copy of one file renamed to subject 2, that clip is the only test clip.
  const std::string dir = test::tempDir();
  std::filesystem::copy_file(test::sharedData("msr-action3d-sample/a01_s01_e01_skeleton3D.txt"),
                             dir + "/a01_s01_e01_skeleton3D.txt");
  std::filesystem::copy_file(test::sharedData("msr-action3d-sample/a02_s01_e01_skeleton3D.txt"),
                             dir + "/a02_s01_e01_skeleton3D.txt");
  std::filesystem::copy_file(test::sharedData("msr-action3d-sample/a01_s01_e01_skeleton3D.txt"),
                             dir + "/a01_s02_e03_skeleton3D.txt");
  // The known all-zero sequence is skipped with a warning.
  {
    std::ofstream z(dir + "/a13_s09_e02_skeleton3D.txt");
    for (int f = 0; f < 3; ++f)
      for (int r = 0; r < 20; ++r) z << "0 0 0 0\n";
  }
  const SkeletonDataset m = readMsrAction3dClips(dir);
  ASSERT_EQ(m.clips.size(), 3u);
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_NE(m.warnings[0].find("a13_s09_e02"), std::string::npos);
  const auto mclips = datasetFeatures(m, "body", o);
  const auto split = protocolSplits(mclips, "cross-subject");
  ASSERT_EQ(split[0].test.size(), 1u);
  EXPECT_EQ(mclips[split[0].test[0]].subject, 2);
  EXPECT_EQ(mclips[split[0].test[0]].sequence, 3);
  o.frames = 1;
  o.zscore = true;
  const ActionScores s = evaluateProtocol(mclips, 20, "cross-subject", o);
  EXPECT_EQ(s.tested, 1u);
  EXPECT_DOUBLE_EQ(s.accuracy, 1.0);  // the same motion as the a01 training clip
}

TEST(ActionDatasets, MissingFolderAndUnknownFormat) {
  const std::string missing = test::tempDir() + "/nothing_here";
  try {
    readSkeletonDataset(missing, "utkinect");
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("nothing_here"), std::string::npos);
  }
  EXPECT_THROW(readSkeletonDataset(missing, "msr-action3d"), Error);
  try {
    readSkeletonDataset(missing, "kinetics");
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("msr-action3d"), std::string::npos);
  }
}

// A dataset of one's own laid out like MSR Action3D (issue 23): any positive action number, names
// from classes.txt; and a cross-subject split that is not odd / even.
TEST(ActionDatasets, MsrLayoutTakesItsClassesFromTheData) {
  RGBDP_REQUIRE_SHARED("msr-action3d-sample");
  const std::string dir = test::tempDir();
  namespace fs = std::filesystem;
  const std::string src = test::sharedData("msr-action3d-sample/");
  fs::copy_file(src + "a01_s01_e01_skeleton3D.txt", dir + "/a01_s01_e01_skeleton3D.txt");
  fs::copy_file(src + "a02_s01_e01_skeleton3D.txt", dir + "/a27_s01_e01_skeleton3D.txt");
  fs::copy_file(src + "a02_s01_e01_skeleton3D.txt", dir + "/a27_s04_e01_skeleton3D.txt");
  fs::copy_file(src + "a01_s01_e01_skeleton3D.txt", dir + "/a01_s04_e01_skeleton3D.txt");
  const SkeletonDataset numbered = readMsrAction3dClips(dir);
  ASSERT_EQ(numbered.classes.size(), 27u);
  EXPECT_EQ(numbered.classes[0], "high arm wave");
  EXPECT_EQ(numbered.classes[26], "a27");
  ASSERT_EQ(numbered.clips.size(), 4u);
  std::set<int> labels;
  for (const SkeletonClip& c : numbered.clips) labels.insert(c.label);
  EXPECT_EQ(labels, (std::set<int>{0, 26}));
  std::string names;
  for (int k = 1; k <= 27; ++k) names += "action " + std::to_string(k) + "\n";
  test::writeText(dir + "/classes.txt", names);
  EXPECT_EQ(readMsrAction3dClips(dir).classes[26], "action 27");
  test::writeText(dir + "/classes.txt", "wave\nclap\n");
  EXPECT_NE(test::errorOf([&] { readMsrAction3dClips(dir); }).find("names 2 actions but action 27 appears"),
            std::string::npos);
  fs::remove(dir + "/classes.txt");
  // --train-subjects 4: subject 4 trains, subject 1 tests.
  ActionOptions o;
  const auto clips = datasetFeatures(numbered, "dTOT", o);
  const auto split = protocolSplits(clips, "cross-subject:4");
  ASSERT_EQ(split.size(), 1u);
  EXPECT_EQ(split[0].train.size(), 2u);
  EXPECT_EQ(split[0].test.size(), 2u);
  for (std::size_t i : split[0].train) EXPECT_EQ(clips[i].subject, 4);
  EXPECT_NE(test::errorOf([&] { protocolSplits(clips, "cross-subject:1,x"); }).find("'x' is not a subject number"),
            std::string::npos);
}

// UTKinect's layout with other label names keeps them (issue 23: a 27-action dataset lost 24).
TEST(ActionDatasets, UtkinectLayoutKeepsItsOwnLabels) {
  RGBDP_REQUIRE_SHARED("utkinect-action3d/joints_s01_e01.txt");
  const std::string dir = test::tempDir();
  namespace fs = std::filesystem;
  fs::copy_file(test::sharedData("utkinect-action3d/joints_s01_e01.txt"), dir + "/joints_s01_e01.txt");
  fs::copy_file(test::sharedData("utkinect-action3d/joints_s01_e01.txt"), dir + "/joints_s02_e01.txt");
  test::writeText(dir + "/actionLabel.txt",
                  "s01_e01\nwalk: 252 390\nsquat: 572 686\nswipe_left: 704 752\n"
                  "s02_e01\nwalk: 252 390\nsquat: 572 686\nswipe_left: 704 752\n");
  const SkeletonDataset d = readUtkinectClips(dir);
  ASSERT_EQ(d.classes.size(), 12u);  // UTKinect's ten, then the others sorted
  EXPECT_EQ(d.classes[10], "squat");
  EXPECT_EQ(d.classes[11], "swipe_left");
  EXPECT_TRUE(d.warnings.empty());
  EXPECT_EQ(d.clips.size(), 6u);
}

/// A clip in the UTKinect row layout: `frames` rows of `joints` joints, a person standing 2.5 m away
/// whose right hand (joint 11 of Kinect20 / 7 of NiTE 15) moves by `wave` in x with the frame.
std::string genericJoints(int joints, int frames, double wave) {
  std::string out;
  for (int f = 0; f < frames; ++f) {
    out += std::to_string(f);
    for (int j = 0; j < joints; ++j) {
      const double x = 0.01 * j + ((j == 11 && joints == 20) || (j == 7 && joints == 15) ? wave * std::sin(0.3 * f) : 0.0);
      out += " " + std::to_string(x) + " " + std::to_string(0.5 - 0.05 * j) + " 2.5";
    }
    out += "\n";
  }
  return out;
}

// The generic layout (issue 23): joints files + labels.csv, any label names, one clear line for bad input.
TEST(ActionDatasets, GenericLayoutWithLabelsCsv) {
  const std::string dir = test::tempDir();
  test::writeText(dir + "/a.txt", genericJoints(20, 12, 0.3));
  test::writeText(dir + "/b.txt", genericJoints(20, 12, 0.0));
  test::writeText(dir + "/c.txt", genericJoints(15, 10, 0.3));  // NiTE's 15 joints
  test::writeText(dir + "/d.txt", genericJoints(20, 1, 0.0));   // too few frames
  test::writeText(dir + "/stray.txt", genericJoints(20, 5, 0.0));  // not listed
  test::writeText(dir + "/labels.csv", "clip,label,subject,view\na,wave,1,front\nb.txt,stand still,2\nc,wave,2\nd,sit,3\n");
  const SkeletonDataset d = readSkeletonDataset(dir, "generic");
  EXPECT_EQ(d.classes, (std::vector<std::string>{"sit", "stand still", "wave"}));
  ASSERT_EQ(d.clips.size(), 3u);
  EXPECT_EQ(d.clips[0].subject, 1);
  EXPECT_EQ(d.clips[0].label, 2);
  EXPECT_EQ(d.clips[1].label, 1);
  EXPECT_EQ(d.clips[2].frames.front().jointSet(), JointSet::Nite15);
  std::string warnings;
  for (const std::string& w : d.warnings) warnings += w + "\n";
  EXPECT_NE(warnings.find("stray.txt: not in labels.csv (a clip without a label): skipped"), std::string::npos) << warnings;
  EXPECT_NE(warnings.find("d.txt: 1 non-zero skeleton frames (needs 2): skipped"), std::string::npos) << warnings;
  EXPECT_NE(warnings.find("class sit has no usable clip"), std::string::npos) << warnings;
  // Every clip, NiTE's included, gets the clip-level descriptors.
  ActionOptions o;
  EXPECT_EQ(datasetFeatures(d, "ftp", o).size(), 3u);
  // Bad input: one line naming the file and the problem.
  auto error = [&](const std::string& csv) {
    test::writeText(dir + "/labels.csv", csv);
    return test::errorOf([&] { readSkeletonDataset(dir, "generic"); });
  };
  EXPECT_NE(error("a,,1\n").find("labels.csv: line 1: clip a has no label"), std::string::npos);
  EXPECT_NE(error("a,wave,1\n,wave,2\n").find("line 2: a label without a clip"), std::string::npos);
  EXPECT_NE(error("a,wave,x\n").find("subject 'x' is not a non-negative integer"), std::string::npos);
  EXPECT_NE(error("a,wave,1\na,wave,1\n").find("clip a listed twice"), std::string::npos);
  EXPECT_NE(error("e,wave,1\n").find("line 1: clip e: no such joints file"), std::string::npos);
  EXPECT_NE(error("a wave 1\n").find("expected clip,label,subject[,view]"), std::string::npos);
  // A labels file elsewhere (a dataset one cannot write into), its clips in sub-folders of the dataset.
  std::filesystem::create_directories(dir + "/clip_a");
  test::writeText(dir + "/clip_a/joints_sdk.txt", genericJoints(20, 12, 0.3));
  const std::string outside = dir + "/my_labels.csv";  // (tempDir() again would empty the folder)
  test::writeText(outside, "clip_a/joints_sdk.txt,wave,4\n");
  const SkeletonDataset sub = readSkeletonDataset(dir, "generic", {}, outside);
  ASSERT_EQ(sub.clips.size(), 1u);
  EXPECT_EQ(sub.clips[0].subject, 4);
  EXPECT_TRUE(sub.warnings.empty());  // a labels file of its own may list a part of the folder
  EXPECT_NE(test::errorOf([&] { readSkeletonDataset(dir, "generic", {}, dir + "/none.csv"); }).find("no such labels file"),
            std::string::npos);
  EXPECT_NE(test::errorOf([&] { readSkeletonDataset(dir, "utkinect", {}, outside); }).find("goes with --format generic"),
            std::string::npos);
  std::filesystem::remove(dir + "/labels.csv");
  EXPECT_NE(test::errorOf([&] { readSkeletonDataset(dir, "generic"); }).find("no labels.csv"), std::string::npos);
  test::writeText(dir + "/labels.csv", "a,wave,1\n");
  test::writeText(dir + "/a.txt", "0 1 2 3\n");
  EXPECT_NE(test::errorOf([&] { readSkeletonDataset(dir, "generic"); }).find("4 columns, expected 61"), std::string::npos);
}

}  // namespace
}  // namespace rgbd_people::action
