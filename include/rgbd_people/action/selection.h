// Settings chosen on training data only (issue 23): `action eval --select` chooses a skeleton method's
// settings (method, SVM C, descriptor parameters) by leave-one-subject-out cross-validation inside
// the training subjects of each split, then tests the chosen setting on the split's test clips. The
// test subjects are never seen before the final score. docs/actions.md, "Settings chosen by
// cross-validation".
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "rgbd_people/action/datasets.h"
#include "rgbd_people/action/sequence.h"

namespace rgbd_people::action {

/// One setting to choose from: its name ("ftp svm_c=1 ftp_coefficients=4 ftp_smooth=1") and options
/// (ActionOptions::method included; skeletonMethodOptions applied).
struct Candidate {
  std::string name;
  ActionOptions options;
};

/// The grid `action eval --select` chooses from, for the given methods (clip-level skeleton methods,
/// linear SVMs with svm_c as configured: on MSR Action3D's training subjects C from 0.1 to 10 gave the
/// same cross-validation accuracy): body_levels in {2, 3} for body; ftp_levels in {2, 3} x
/// ftp_coefficients in {4, 6} x ftp_rotations in {false, true} for ftp (4 levels and 8 coefficients
/// lost 2-10 points there and quadruple the features). `small` keeps one setting per method (levels 3, 4
/// coefficients, rotations; tests, quick runs). Throws Error("action", ...) for a method that is not clip-level.
std::vector<Candidate> selectionGrid(const ActionOptions& base, const std::vector<std::string>& methods, bool small = false);

/// What the selection chose.
struct SelectionReport {
  std::vector<std::string> candidates;  ///< names, in grid order
  /// Per group of splits sharing their excluded subjects (cross-subject: one; leave-one-person-out /
  /// leave-one-sequence-out: one per test subject): the excluded subjects, the chosen candidate, its
  /// cross-validation accuracy and every candidate's.
  struct Group {
    std::vector<int> excluded_subjects;
    std::size_t chosen = 0;
    std::vector<double> cv_accuracy;
  };
  std::vector<Group> groups;
  ActionScores scores;  ///< the chosen settings on the protocol's test clips
};

/// For each split of `protocol`: leave-one-subject-out cross-validation over the training clips of
/// the subjects not tested in the split (at least two subjects needed) for every candidate; the most
/// accurate (ties: the earlier in the grid) is trained on the split's training clips and tested.
/// `log` (may be empty) gets one line per group. Throws Error("action", ...) for no candidate, too few
/// training subjects, or clips without subjects.
SelectionReport evaluateWithSelection(const SkeletonDataset& data, const std::vector<Candidate>& candidates,
                                      const std::string& protocol, const std::function<void(const std::string&)>& log = {});

}  // namespace rgbd_people::action
