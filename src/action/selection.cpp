// Settings chosen by leave-one-subject-out cross-validation inside the training subjects.
#include "rgbd_people/action/selection.h"

#include <algorithm>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "rgbd_people/action/skeleton_descriptor.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/core/parallel.h"

namespace rgbd_people::action {

namespace {

std::string number(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

/// What a candidate's clip features depend on (the classifier settings do not change them).
std::string featureKey(const ActionOptions& o) {
  std::ostringstream s;
  s << o.method << ' ' << o.standard_height << ' ' << o.mirror_train << o.mirror_test;
  if (o.method == "body") s << " L" << o.body_levels;
  if (o.method == "ftp") s << " L" << o.ftp_levels << " K" << o.ftp_coefficients << " S" << o.ftp_smooth << " R" << o.ftp_rotations;
  return s.str();
}

/// Correct predictions of leave-one-subject-out over `indices` (clips of at least two subjects).
std::size_t crossValidatedCorrect(const std::vector<ClipFeatures>& clips, const std::vector<std::size_t>& indices,
                                  int classes, const ActionOptions& options) {
  std::set<int> subjects;
  for (std::size_t i : indices) subjects.insert(clips[i].subject);
  std::size_t correct = 0;
  for (int held : subjects) {
    std::vector<ClipFeatures> train;
    std::vector<std::size_t> test;
    for (std::size_t i : indices) {
      if (clips[i].subject == held) test.push_back(i);
      else train.push_back(clips[i]);
    }
    const auto classifier = trainClipClassifier(train, classes, options);
    for (std::size_t i : test) correct += classifier->predict(clips[i]) == clips[i].label ? 1 : 0;
  }
  return correct;
}

}  // namespace

std::vector<Candidate> selectionGrid(const ActionOptions& base, const std::vector<std::string>& methods, bool small) {
  std::vector<Candidate> out;
  for (const std::string& m : methods) {
    if (!isSkeletonMethod(m) || !isClipLevelMethod(m))
      throw Error("action", "--select chooses among clip-level skeleton methods (body, ftp), not '" + m + "'");
    ActionOptions o = skeletonMethodOptions(base, m);
    o.classifier = ActionClassifier::Svm;
    if (m == "body") {
      for (int levels : small ? std::vector<int>{3} : std::vector<int>{2, 3}) {
        o.body_levels = levels;
        out.push_back({m + " body_levels=" + std::to_string(levels), o});
      }
    } else {
      for (bool rotations : small ? std::vector<bool>{true} : std::vector<bool>{false, true})
        for (int levels : small ? std::vector<int>{3} : std::vector<int>{2, 3})
          for (int k : small ? std::vector<int>{4} : std::vector<int>{4, 6}) {
            o.ftp_rotations = rotations;
            o.ftp_levels = levels;
            o.ftp_coefficients = k;
            out.push_back({m + " ftp_levels=" + std::to_string(levels) + " ftp_coefficients=" + std::to_string(k) +
                               " ftp_rotations=" + (rotations ? "true" : "false"),
                           o});
          }
    }
  }
  for (const Candidate& c : out) c.options.validate();
  return out;
}

SelectionReport evaluateWithSelection(const SkeletonDataset& data, const std::vector<Candidate>& candidates,
                                      const std::string& protocol, const std::function<void(const std::string&)>& log) {
  if (candidates.empty()) throw Error("action", "no candidate settings to choose from");
  const int classes = static_cast<int>(data.classes.size());
  // Features once per descriptor setting.
  std::map<std::string, std::vector<ClipFeatures>> features;
  std::vector<const std::vector<ClipFeatures>*> clips_of(candidates.size());
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const std::string key = featureKey(candidates[k].options);
    auto it = features.find(key);
    if (it == features.end())
      it = features.emplace(key, datasetFeatures(data, candidates[k].options.method, candidates[k].options)).first;
    clips_of[k] = &it->second;
  }
  const std::vector<ClipFeatures>& any = *clips_of.front();
  for (const ClipFeatures& c : any)
    if (c.subject < 0) throw Error(c.name.empty() ? "action" : c.name, "--select needs every clip's subject");
  const std::vector<Split> splits = protocolSplits(any, protocol);

  SelectionReport report;
  for (const Candidate& c : candidates) report.candidates.push_back(c.name);
  std::map<std::vector<int>, std::size_t> group_of;  // excluded subjects -> group
  const int jobs = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  auto groupFor = [&](const Split& split) -> const SelectionReport::Group& {
    std::set<int> excluded;
    for (std::size_t i : split.test) excluded.insert(any[i].subject);
    const std::vector<int> key(excluded.begin(), excluded.end());
    if (const auto it = group_of.find(key); it != group_of.end()) return report.groups[it->second];
    std::vector<std::size_t> pool;
    std::set<int> subjects;
    for (std::size_t i : split.train)
      if (!excluded.count(any[i].subject)) {
        pool.push_back(i);
        subjects.insert(any[i].subject);
      }
    if (subjects.size() < 2)
      throw Error("action", "--select: split '" + split.name + "' leaves " + std::to_string(subjects.size()) +
                                " training subject(s) besides the tested ones; cross-validation needs two");
    SelectionReport::Group g;
    g.excluded_subjects = key;
    g.cv_accuracy.assign(candidates.size(), 0.0);
    parallelFor(candidates.size(), jobs, [&](std::size_t k) {
      g.cv_accuracy[k] = static_cast<double>(crossValidatedCorrect(*clips_of[k], pool, classes, candidates[k].options)) /
                         static_cast<double>(pool.size());
    });
    g.chosen = static_cast<std::size_t>(std::max_element(g.cv_accuracy.begin(), g.cv_accuracy.end()) - g.cv_accuracy.begin());
    if (log) {
      std::string subjects_text;
      for (int s : key) subjects_text += (subjects_text.empty() ? "" : ",") + std::to_string(s);
      log("selection without subject(s) " + subjects_text + ": " + candidates[g.chosen].name + ", cross-validation " +
          number(std::round(1000 * g.cv_accuracy[g.chosen]) / 10) + " % over " + std::to_string(subjects.size()) + " subjects");
    }
    group_of.emplace(key, report.groups.size());
    report.groups.push_back(std::move(g));
    return report.groups.back();
  };
  report.scores = evaluateSplits(splits, classes, protocol, [&](const Split& split) {
    const std::size_t k = groupFor(split).chosen;
    return std::make_pair(clips_of[k], candidates[k].options);
  });
  return report;
}

}  // namespace rgbd_people::action
