// rgbd-people action ...: action recognition (thesis ch. 5; docs/actions.md).
//   action eval   clip classification on a skeleton dataset under a protocol (accuracy, confusion)
// Other subcommands of "action" (bench, recognize) are added from their own files; the group is shared
// through commandGroup() whichever file registers first.
#include <spdlog/spdlog.h>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "cli.h"
#include "rgbd_people/config/config.h"
#include "rgbd_people/action/datasets.h"
#include "rgbd_people/action/flow_methods.h"
#include "rgbd_people/pipeline/action_datasets.h"
#include "rgbd_people/action/selection.h"
#include "rgbd_people/action/sequence.h"
#include "rgbd_people/action/skeleton_descriptor.h"
#include "rgbd_people/core/error.h"

namespace rgbd_people::cli {

namespace {

using json = nlohmann::ordered_json;

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

/// The protocol of `action eval`: the given one, else the dataset's own (msr-action3d cross-subject,
/// recording leave-one-person-out, utkinect leave-one-sequence-out), with --train-subjects appended.
/// Rejects an unknown name or a bad subject list before anything is read.
std::string protocolFor(const std::string& format, const std::string& given, const std::string& train_subjects) {
  std::string protocol = !given.empty()             ? given
                         : format == "msr-action3d" ? "cross-subject"
                         : format == "recording"    ? "leave-one-person-out"
                                                    : "leave-one-sequence-out";
  if (!train_subjects.empty()) {
    if (protocol != "cross-subject") throw Error("--train-subjects", "goes with --protocol cross-subject");
    protocol += ":" + train_subjects;
  }
  action::protocolSplits({}, protocol);
  return protocol;
}

/// `action eval --select`: settings chosen by cross-validation inside the training subjects.
void runSelection(Global& global, const std::string& dataset, const std::string& format, const std::string& given_protocol,
                  const std::string& train_subjects, const std::string& methods_text, bool small, bool as_json,
                  const std::string& labels) {
  if (format == "recording") throw Error("--select", "works on skeleton datasets (utkinect, msr-action3d)");
  const std::string protocol = protocolFor(format, given_protocol, train_subjects);
  std::vector<std::string> methods;
  std::stringstream in(methods_text);
  for (std::string m; std::getline(in, m, ',');)
    if (!m.empty()) methods.push_back(m);
  const std::vector<action::Candidate> grid = action::selectionGrid(global.config.action, methods, small);
  std::error_code ec;
  if (!std::filesystem::is_directory(dataset, ec)) throw Error(dataset, "no such dataset folder");
  const action::SkeletonDataset data = action::readSkeletonDataset(dataset, format, global.config.io, labels);
  if (!global.quiet)
    for (const std::string& w : data.warnings) spdlog::warn("{}", w);
  spdlog::info("action eval --select: {} clips of {} actions, {} candidate settings, protocol {}", data.clips.size(),
               data.classes.size(), grid.size(), protocol);
  const auto t0 = std::chrono::steady_clock::now();
  const action::SelectionReport r =
      action::evaluateWithSelection(data, grid, protocol, [](const std::string& line) { spdlog::info("{}", line); });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::map<std::size_t, std::size_t> chosen;  // candidate -> groups
  for (const auto& g : r.groups) ++chosen[g.chosen];
  if (as_json) {
    json j;
    j["accuracy"] = r.scores.accuracy;
    j["mean_split_accuracy"] = r.scores.mean_split_accuracy;
    j["tested"] = r.scores.tested;
    j["protocol"] = protocol;
    j["candidates"] = r.candidates;
    json groups = json::array();
    for (const auto& g : r.groups)
      groups.push_back({{"excluded_subjects", g.excluded_subjects}, {"chosen", r.candidates[g.chosen]},
                        {"cv_accuracy", g.cv_accuracy[g.chosen]}, {"cv_accuracy_all", g.cv_accuracy}});
    j["groups"] = groups;
    j["classes"] = data.classes;
    j["per_class"] = r.scores.per_class;
    j["seconds"] = seconds;
    std::cout << j.dump() << "\n";
    return;
  }
  std::printf("accuracy %.2f %% (%zu clips tested; protocol %s; settings chosen by leave-one-subject-out "
              "cross-validation inside the training subjects, %zu candidates, %.0f s)\n",
              100.0 * r.scores.accuracy, r.scores.tested, protocol.c_str(), grid.size(), seconds);
  for (const auto& [k, n] : chosen) {
    double cv = 0;
    for (const auto& g : r.groups)
      if (g.chosen == k) cv += g.cv_accuracy[k];
    std::printf("chosen in %zu of %zu selection(s): %s (cross-validation %.2f %%)\n", n, r.groups.size(),
                r.candidates[k].c_str(), 100.0 * cv / static_cast<double>(n));
  }
  for (std::size_t c = 0; c < data.classes.size(); ++c)
    std::printf("  %-24s %5.1f %%\n", data.classes[c].c_str(), 100.0 * r.scores.per_class[c]);
}

void addActionEval(CLI::App& action, Global& global) {
  CLI::App* cmd = action.add_subcommand("eval", "classify the labelled clips of a skeleton dataset under a protocol");
  struct Args {
    std::string dataset, format = "utkinect", protocol, method = "ftp", classifier, confusion;
    int frames = 0;
    bool json = false;
    std::string train_subjects;
    bool select = false, select_small = false;
    std::string select_methods = "body,ftp", labels;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--dataset", a->dataset, "dataset folder")->required();
  cmd->add_option("--format", a->format,
                  "msr-action3d | utkinect | generic (joints files + labels.csv) | recording (a recording with actions.jsonl, or a folder of them)")
      ->capture_default_str();
  cmd->add_option("--protocol", a->protocol,
                  "leave-one-person-out | leave-one-sequence-out | cross-subject (default: the dataset's own: "
                  "utkinect leave-one-sequence-out, msr-action3d cross-subject, recording leave-one-person-out)");
  cmd->add_option("--train-subjects", a->train_subjects,
                  "with --protocol cross-subject: the training subjects, e.g. 1,3,5 (default: the odd ones)");
  cmd->add_option("--method", a->method,
                  "dP | dO | dTOT | body | ftp; with format recording also sumflow | sumflow-raw | meanflow (docs/actions.md)")
      ->capture_default_str();
  cmd->add_option("--classifier", a->classifier,
                  "nn | svm (default: action.classifier; for body action.body_classifier, svm)");
  cmd->add_option("--frames", a->frames, "frames per sequence descriptor (default: action.frames; body uses 1)");
  cmd->add_option("--confusion", a->confusion, "write the confusion matrix to PREFIX.csv and PREFIX.png");
  cmd->add_flag("--json", a->json, "print the result as one JSON object");
  cmd->add_flag("--select", a->select,
                "choose the method's settings by leave-one-subject-out cross-validation inside each split's training "
                "subjects (never the tested ones), then test the chosen one (docs/actions.md)");
  cmd->add_option("--select-methods", a->select_methods, "with --select: the methods to choose among")->capture_default_str();
  cmd->add_flag("--select-small", a->select_small, "with --select: one setting per method, for quick runs");
  cmd->add_option("--labels", a->labels, "with --format generic: a labels.csv elsewhere, its clips relative to --dataset");
  cmd->callback([&global, a] {
    resolveConfig(global);
    if (a->select) {
      runSelection(global, a->dataset, a->format, a->protocol, a->train_subjects, a->select_methods, a->select_small, a->json,
                   a->labels);
      return;
    }
    if (a->frames < 0) throw Error("action", "--frames must be >= 1 (got " + std::to_string(a->frames) + ")");
    const auto& formats = action::datasetFormats();
    if (std::find(formats.begin(), formats.end(), a->format) == formats.end())
      throw Error("action", "unknown format '" + a->format + "' (names: " + joined(formats) + ")");
    const bool flow = action::isFlowMethod(a->method);
    if (flow && a->format != "recording")
      throw Error("action", "method '" + a->method + "' needs depth and colour frames: only format recording has them");
    if (!flow && !action::isSkeletonMethod(a->method))
      throw Error("action", "unknown method '" + a->method + "' (skeleton methods: " +
                                joined(action::skeletonMethods()) + "; with format recording also " +
                                joined(action::flowMethods()) + ")");
    const std::string protocol = protocolFor(a->format, a->protocol, a->train_subjects);
    // Skeleton methods: z-scored (thesis 5.3.1, statistics of the training clips); the clip-level body
    // method with its own classifier and PCA (action.body_classifier, body_pca_variance). Flow as is.
    ActionOptions o = flow ? global.config.action : action::skeletonMethodOptions(global.config.action, a->method);
    o.method = a->method;
    if (flow) o.zscore = false;
    if (!a->classifier.empty()) setOption(o, "--classifier", "classifier", a->classifier);
    if (a->frames > 0 && !action::isClipLevelMethod(a->method)) o.frames = a->frames;
    o.validate();
    std::error_code ec;
    if (!std::filesystem::is_directory(a->dataset, ec)) throw Error(a->dataset, "no such dataset folder");

    action::SkeletonDataset data;
    std::vector<action::ClipFeatures> clips;
    const auto t0 = std::chrono::steady_clock::now();
    // Phase lines on stderr (the run takes seconds to minutes; -q silences them).
    spdlog::info("action eval: reading {} ({}) and describing its clips with {}...", a->dataset, a->format, a->method);
    if (flow) {
      data.format = a->format;
      clips = action::recordingFlowClips(a->dataset, a->method, o.frames, o, data.classes, &data.warnings);
    } else {
      data = action::readSkeletonDataset(a->dataset, a->format, global.config.io, a->labels);
    }
    if (!global.quiet)
      for (const std::string& w : data.warnings) spdlog::warn("{}", w);
    if (!flow) clips = action::datasetFeatures(data, a->method, o);
    const auto t1 = std::chrono::steady_clock::now();
    const int classes = static_cast<int>(data.classes.size());
    spdlog::info("action eval: {} clips of {} actions; training and testing ({})...", clips.size(), classes, protocol);
    const action::ActionScores s = action::evaluateProtocol(clips, classes, protocol, o);
    const auto t2 = std::chrono::steady_clock::now();
    // Classification time per clip: one classifier trained on every clip, each clip classified once.
    const auto all = action::trainClipClassifier(clips, classes, o);
    const auto t3 = std::chrono::steady_clock::now();
    for (const auto& c : clips) all->predict(c);
    const auto t4 = std::chrono::steady_clock::now();
    auto ms = [](auto d) { return std::chrono::duration<double, std::milli>(d).count(); };
    const double feature_ms = ms(t1 - t0) / static_cast<double>(clips.size());
    const double classify_ms = ms(t4 - t3) / static_cast<double>(clips.size());

    if (!a->confusion.empty()) {
      action::writeConfusionCsv(a->confusion + ".csv", s.confusion, data.classes);
      action::writeConfusionPng(a->confusion + ".png", s.confusion, data.classes);
    }
    if (a->json) {
      json j;
      j["accuracy"] = s.accuracy;
      j["mean_split_accuracy"] = s.mean_split_accuracy;
      json per = json::object();
      for (int c = 0; c < classes; ++c) per[data.classes[static_cast<std::size_t>(c)]] = s.per_class[static_cast<std::size_t>(c)];
      j["per_class"] = per;
      json conf = json::array();
      for (int r = 0; r < classes; ++r) {
        json row = json::array();
        for (int c = 0; c < classes; ++c) row.push_back(s.confusion.at<int>(r, c));
        conf.push_back(row);
      }
      j["confusion"] = conf;
      j["classes"] = data.classes;
      j["protocol"] = protocol;
      j["method"] = a->method;
      j["classifier"] = enumName(o.classifier);
      j["frames"] = o.frames;
      j["pca_variance"] = o.pca_variance;
      j["clips"] = clips.size();
      j["tested"] = s.tested;
      j["skipped"] = data.warnings;
      j["feature_ms_per_clip"] = feature_ms;
      j["classify_ms_per_clip"] = classify_ms;
      j["train_ms"] = ms(t3 - t2);
      std::cout << j.dump() << "\n";
    } else {
      std::printf("accuracy %.2f %% (%zu clips tested of %zu; protocol %s, method %s, classifier %s, frames %d)\n",
                  100.0 * s.accuracy, s.tested, clips.size(), protocol.c_str(), a->method.c_str(),
                  enumName(o.classifier), o.frames);
      std::printf("mean over splits %.2f %%; features %.2f ms per clip, classification %.3f ms per clip\n",
                  100.0 * s.mean_split_accuracy, feature_ms, classify_ms);
      for (int c = 0; c < classes; ++c)
        std::printf("  %-24s %.1f %%\n", data.classes[static_cast<std::size_t>(c)].c_str(),
                    100.0 * s.per_class[static_cast<std::size_t>(c)]);
    }
  });
}

}  // namespace

void addAction(CLI::App& app, Global& global) {
  addActionEval(commandGroup(app, "action", "action recognition: evaluate clip classification on skeleton datasets"), global);
}

}  // namespace rgbd_people::cli
