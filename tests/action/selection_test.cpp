// Settings chosen by cross-validation inside the training subjects (action/selection.h, issue 23).
#include "rgbd_people/action/selection.h"

#include <gtest/gtest.h>

#include <cmath>

#include "rgbd_people/action/skeleton_descriptor.h"
#include "rgbd_people/core/error.h"
#include "support/test_support.h"

namespace rgbd_people::action {
namespace {

/// Two actions (waving the right hand, raising it) by `subjects` people, `per` clips each, with
/// per-subject amplitude and speed differences.
SkeletonDataset twoActions(int subjects, int per) {
  SkeletonDataset d;
  d.format = "generic";
  d.classes = {"raise", "wave"};
  for (int s = 1; s <= subjects; ++s)
    for (int label = 0; label < 2; ++label)
      for (int k = 0; k < per; ++k) {
        SkeletonClip clip;
        clip.label = label;
        clip.subject = s;
        clip.sequence = k;
        clip.name = "s" + std::to_string(s) + "_" + d.classes[std::size_t(label)] + std::to_string(k);
        const double amp = 0.15 + 0.03 * s + 0.01 * k, speed = 0.25 + 0.02 * s;
        for (int f = 0; f < 24 + 2 * k; ++f) {
          Skeleton sk(JointSet::Kinect20);
          for (std::size_t j = 0; j < sk.size(); ++j) {
            sk[j].position = Eigen::Vector3d(0.02 * double(j), 0.6 - 0.06 * double(j), 2.5);
            sk[j].state = JointState::Tracked;
          }
          const int hand = static_cast<int>(KinectJoint::HandRight);
          if (label == 1) sk[std::size_t(hand)].position.x() += amp * std::sin(speed * f);
          else sk[std::size_t(hand)].position.y() -= amp * f / 24.0;
          clip.frames.push_back(sk);
        }
        d.clips.push_back(std::move(clip));
      }
  return d;
}

TEST(ActionSelection, ChoosesInsideTheTrainingSubjectsAndReports) {
  const SkeletonDataset d = twoActions(4, 3);
  const std::vector<Candidate> grid = selectionGrid(ActionOptions(), {"body", "ftp"}, true);
  ASSERT_EQ(grid.size(), 2u);
  EXPECT_EQ(grid[0].options.method, "body");
  EXPECT_EQ(grid[1].options.method, "ftp");
  std::vector<std::string> lines;
  const SelectionReport r = evaluateWithSelection(d, grid, "leave-one-person-out", [&](const std::string& l) { lines.push_back(l); });
  ASSERT_EQ(r.groups.size(), 4u);  // one selection per tested subject
  EXPECT_EQ(lines.size(), 4u);
  for (std::size_t g = 0; g < 4; ++g) {
    EXPECT_EQ(r.groups[g].excluded_subjects, (std::vector<int>{int(g) + 1}));
    ASSERT_EQ(r.groups[g].cv_accuracy.size(), 2u);
    for (double a : r.groups[g].cv_accuracy) EXPECT_TRUE(a >= 0 && a <= 1);
  }
  EXPECT_EQ(r.scores.tested, d.clips.size());
  EXPECT_GT(r.scores.accuracy, 0.9);
  EXPECT_NE(lines[0].find("selection without subject(s) 1: "), std::string::npos) << lines[0];
  // The tested subject is never seen: scrambling its labels leaves its group's cross-validation as it was.
  SkeletonDataset scrambled = d;
  for (SkeletonClip& c : scrambled.clips)
    if (c.subject == 2) c.label = 1 - c.label;
  const SelectionReport s = evaluateWithSelection(scrambled, grid, "leave-one-person-out");
  EXPECT_EQ(s.groups[1].cv_accuracy, r.groups[1].cv_accuracy);
  EXPECT_NE(s.groups[0].cv_accuracy, r.groups[0].cv_accuracy);  // subject 2 is in subject 1's pool
}

TEST(ActionSelection, RefusesWhatItCannotChooseWith) {
  const SkeletonDataset d = twoActions(3, 2);
  EXPECT_NE(test::errorOf([&] { selectionGrid(ActionOptions(), {"dP"}); }).find("clip-level"), std::string::npos);
  EXPECT_NE(test::errorOf([&] { evaluateWithSelection(d, {}, "leave-one-person-out"); }).find("no candidate"), std::string::npos);
  // Cross-subject with one training subject: nothing to cross-validate over.
  const auto grid = selectionGrid(ActionOptions(), {"ftp"}, true);
  EXPECT_NE(test::errorOf([&] { evaluateWithSelection(d, grid, "cross-subject:1"); }).find("cross-validation needs two"),
            std::string::npos);
  EXPECT_EQ(selectionGrid(ActionOptions(), {"body", "ftp"}).size(), 10u);
}

}  // namespace
}  // namespace rgbd_people::action
