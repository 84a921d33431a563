// rgbd-people action recognize / action detect-eval: online action detection on continuous streams
// (sliding-window clip classification with a no-action outcome; docs/actions.md).
#include <spdlog/spdlog.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "cli.h"
#include "rgbd_people/config/config.h"
#include "rgbd_people/action/online.h"
#include "rgbd_people/action/skeleton_descriptor.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/eval/action_eval.h"
#include "rgbd_people/core/atomic_file.h"
#include "rgbd_people/io/recording.h"
#include "rgbd_people/io/skeleton_io.h"
#include "rgbd_people/pipeline/action_datasets.h"

namespace rgbd_people::cli {
namespace {

using sorted_json = nlohmann::json;  // keys sorted, as this command has always printed them
namespace fs = std::filesystem;

std::string labelName(const std::vector<std::string>& names, int label) {
  return label >= 0 && label < int(names.size()) ? names[std::size_t(label)] : "none";
}

std::vector<eval::LabelledInterval> intervals(const std::vector<action::DetectedAction>& d) {
  std::vector<eval::LabelledInterval> out;
  for (const action::DetectedAction& a : d) out.push_back({a.label, a.start_frame, a.end_frame});
  return out;
}

void checkStep(double step) {
  if (!std::isfinite(step) || step <= 0) throw Error("action", "--train-step must be > 0");
}

void addRecognize(CLI::App& action, Global& global) {
  CLI::App* cmd = action.add_subcommand(
      "recognize", "online action detection: action segments per tracked person as JSON Lines (docs/actions.md)");
  struct Args {
    std::string input, output, train_dataset, train_format = "recording", label_file = "actionLabel.txt";
    std::string skeletons = "tracker", method;  // method empty: action.online_method
    SourceFlags flags;
    DetectorFlags detector;
    double train_step = 0;                        // not given: action.train_step_s
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("input", a->input,
                  "recording folder (skeletons in its ground truth) or a UTKinect joints_sNN_eMM.txt; with "
                  "--skeletons estimated any input of `track` (recording, PCD, image pairs, ROS bag, ...)")
      ->required();
  cmd->add_option("--train-dataset", a->train_dataset, "labelled continuous data to train the classifier on")->required();
  cmd->add_option("--train-format", a->train_format, "utkinect | recording (default recording)");
  cmd->add_option("--label-file", a->label_file, "UTKinect label file, relative to the dataset (default actionLabel.txt)");
  cmd->add_option("--skeletons", a->skeletons,
                  "tracker (the skeletal tracker's skeletons recorded with the input, default) | estimated (detection "
                  "+ tracking + the project's own skeletal tracker on every frame; person = track id)");
  a->detector.add(*cmd);
  a->flags.add(*cmd);
  cmd->add_option("--method", a->method, "joints | dP | dO | dTOT | body | ftp (default: action.online_method)");
  CLI::Option* step = cmd->add_option("--train-step", a->train_step,
                                      "training windows end every this many seconds (default: action.train_step_s)");
  cmd->add_option("-o,--output", a->output, "segments file (JSON Lines); default: standard output");
  cmd->callback([&global, a, step] {
    resolveConfig(global);
    const ActionOptions& o = global.config.action;
    o.validate();
    if (step->count() == 0) a->train_step = o.train_step_s;
    if (a->method.empty()) a->method = o.online_method;
    checkStep(a->train_step);
    const bool estimated = a->skeletons == "estimated";
    if (!estimated && a->skeletons != "tracker")
      throw Error("--skeletons " + a->skeletons, "must be tracker or estimated");
    Config c = global.config;
    a->detector.apply(c);
    // Input first: a missing input fails before any training.
    const bool is_recording = isRecording(a->input);
    if (!estimated && !is_recording && !fs::is_regular_file(a->input))
      throw Error(a->input, "neither a recording folder nor a UTKinect joints file");
    if (estimated && !fs::exists(a->input)) throw Error(a->input, "no such input");
    const action::OnlineMethod method = action::onlineMethod(a->method, o);
    const action::SkeletonDescriber& describe = method.describe;
    std::vector<action::ActionStream> streams;
    if (estimated) {
      std::size_t frames = 0;
      streams = action::estimatedStreams(
          a->input, a->flags.options(global), a->flags.frameLimit(), c, describe, [](const std::string& m) { spdlog::warn("{}", m); }, &frames);
      if (!global.quiet)
        spdlog::info("{}: {} frames, {} track(s) with estimated skeletons", a->input, frames, streams.size());
    } else {
      streams = action::recordedStreams(a->input, describe, global.config.io);
    }
    const action::LabelledStreams train = action::readLabelledStreams(a->train_dataset, a->train_format, a->label_file, describe, global.config.io);
    std::size_t windows = 0;
    const std::shared_ptr<const action::ClipClassifier> classifier = action::trainOnlineClassifier(
        train.streams, int(train.names.size()), train.no_action, method, o, a->train_step, a->train_dataset, &windows);
    std::unique_ptr<AtomicFile> file;
    if (!a->output.empty()) file = std::make_unique<AtomicFile>(a->output);
    std::size_t count = 0;
    for (const action::ActionStream& s : streams) {
      for (const action::DetectedAction& d :
           action::detectActions(classifier, o, train.no_action, s.frames, s.stamps, s.frame_numbers)) {
        sorted_json j;
        j["person"] = s.subject;
        j["label"] = labelName(train.names, d.label);
        j["start_frame"] = d.start_frame;
        j["end_frame"] = d.end_frame;
        j["start"] = d.start;
        j["end"] = d.end;
        j["score"] = d.score;
        if (file)
          file->writeLine(j.dump());
        else
          std::cout << j.dump() << "\n";
        ++count;
      }
    }
    if (file) file->commit();
    if (!global.quiet)
      spdlog::info("{} action segment(s) of {} person(s) in {} (classifier trained on {} windows of {})", count,
                   streams.size(), a->input, windows, a->train_dataset);
  });
}

void addDetectEval(CLI::App& action, Global& global) {
  CLI::App* cmd = action.add_subcommand(
      "detect-eval", "online action detection scored leave-one-person-out: frame accuracy and segment F1");
  struct Args {
    std::string dataset, format, label_file = "actionLabel.txt", method, segments;  // method empty: action.online_method
    double train_step = 0, min_iou = 0.5;  // train_step not given: action.train_step_s
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--dataset", a->dataset, "UTKinect-Action3D folder or a recording with actions")->required();
  cmd->add_option("--format", a->format, "utkinect | recording")->required();
  cmd->add_option("--label-file", a->label_file, "UTKinect label file, relative to the dataset (default actionLabel.txt)");
  cmd->add_option("--method", a->method, "joints | dP | dO | dTOT | body | ftp (default: action.online_method)");
  CLI::Option* step = cmd->add_option("--train-step", a->train_step,
                                      "training windows end every this many seconds (default: action.train_step_s)");
  cmd->add_option("--min-iou", a->min_iou, "temporal IoU a detected segment needs to match a true one (default 0.5)");
  cmd->add_option("--segments", a->segments, "also write the detected segments (JSON Lines, with the stream name)");
  cmd->add_flag("--json", a->json, "print the scores as JSON");
  cmd->callback([&global, a, step] {
    resolveConfig(global);
    const ActionOptions& o = global.config.action;
    o.validate();
    if (step->count() == 0) a->train_step = o.train_step_s;
    if (a->method.empty()) a->method = o.online_method;
    checkStep(a->train_step);
    const action::OnlineMethod method = action::onlineMethod(a->method, o);
    const action::LabelledStreams d = action::readLabelledStreams(a->dataset, a->format, a->label_file, method.describe, global.config.io);
    std::set<int> subjects;
    for (const action::ActionStream& s : d.streams) subjects.insert(s.subject);
    Progress progress("detecting", subjects.size(), !global.quiet);
    const std::vector<action::StreamDetections> det = action::detectLeaveOnePersonOut(
        d.streams, int(d.names.size()), d.no_action, o, a->train_step,
        [&progress](std::size_t done, std::size_t) { progress.update(done); }, method.train);
    eval::ActionDetectionAccumulator acc(d.no_action, a->min_iou);
    std::unique_ptr<AtomicFile> file;
    if (!a->segments.empty()) file = std::make_unique<AtomicFile>(a->segments);
    for (const action::StreamDetections& sd : det) {
      const action::ActionStream& s = d.streams[sd.stream];
      std::vector<eval::LabelledInterval> truth;
      for (const action::StreamInterval& t : s.truth) truth.push_back({t.label, t.start, t.end});
      acc.add(s.frame_numbers, truth, intervals(sd.detected), s.name);
      if (file)
        for (const action::DetectedAction& x : sd.detected)
          file->writeLine(sorted_json{{"stream", s.name}, {"person", s.subject}, {"label", labelName(d.names, x.label)},
                               {"start_frame", x.start_frame}, {"end_frame", x.end_frame}, {"start", x.start},
                               {"end", x.end}, {"score", x.score}}
                              .dump());
    }
    if (file) file->commit();
    const eval::ActionDetectionScores sc = acc.scores();
    if (a->json) {
      sorted_json j;
      j["dataset"] = a->dataset;
      j["format"] = a->format;
      j["method"] = a->method;
      j["protocol"] = "leave-one-person-out";
      j["streams"] = d.streams.size();
      j["subjects"] = subjects.size();
      j["frames"] = sc.frames;
      j["frame_accuracy"] = sc.frame_accuracy;
      j["no_action_frame_accuracy"] = sc.no_action_frames ? double(sc.no_action_correct) / sc.no_action_frames : 0.0;
      j["truths"] = sc.truths;
      j["detections"] = sc.detections;
      j["matched"] = sc.matched;
      j["precision"] = sc.precision;
      j["recall"] = sc.recall;
      j["f1"] = sc.f1;
      j["macro_f1"] = sc.macro_f1;
      j["min_iou"] = a->min_iou;
      sorted_json per = sorted_json::array();
      for (std::size_t c = 0; c < sc.per_class.size(); ++c) {
        const eval::ClassDetectionScores& k = sc.per_class[c];
        per.push_back({{"label", d.names[c]}, {"truths", k.truths}, {"detections", k.detections},
                       {"matched", k.matched}, {"precision", k.precision}, {"recall", k.recall}, {"f1", k.f1},
                       {"frame_recall", k.truth_frames ? double(k.correct_frames) / k.truth_frames : 0.0}});
      }
      j["per_class"] = per;
      j["options"] = {{"window_s", o.window_s},       {"window_step_s", o.window_step_s},
                      {"min_score", o.min_score},     {"min_segment_s", o.min_segment_s},
                      {"frames", o.frames},           {"pca_variance", o.pca_variance},
                      {"classifier", enumName(o.classifier)}, {"zscore", o.zscore},
                      {"train_step_s", a->train_step}};
      std::cout << j.dump(2) << "\n";
      return;
    }
    char line[256];
    std::cout << "online action detection, leave-one-person-out: " << a->dataset << " (" << a->format << ", "
              << d.streams.size() << " streams, " << subjects.size() << " subjects), method " << a->method << "\n";
    std::snprintf(line, sizeof line, "frame accuracy %.1f %% of %zu frames (no-action frames %.1f %%)\n",
                  100 * sc.frame_accuracy, sc.frames,
                  sc.no_action_frames ? 100.0 * double(sc.no_action_correct) / double(sc.no_action_frames) : 0.0);
    std::cout << line;
    std::snprintf(line, sizeof line,
                  "segments (IoU >= %.2f): precision %.1f %%, recall %.1f %%, F1 %.1f %% (%zu true, %zu detected, "
                  "%zu matched); macro F1 %.1f %%\n",
                  a->min_iou, 100 * sc.precision, 100 * sc.recall, 100 * sc.f1, sc.truths, sc.detections, sc.matched,
                  100 * sc.macro_f1);
    std::cout << line << "\n| class | true | detected | matched | F1 % | frame recall % |\n|---|---|---|---|---|---|\n";
    for (std::size_t c = 0; c < sc.per_class.size(); ++c) {
      const eval::ClassDetectionScores& k = sc.per_class[c];
      std::snprintf(line, sizeof line, "| %s | %zu | %zu | %zu | %.1f | %.1f |\n", d.names[c].c_str(), k.truths,
                    k.detections, k.matched, 100 * k.f1,
                    k.truth_frames ? 100.0 * double(k.correct_frames) / double(k.truth_frames) : 0.0);
      std::cout << line;
    }
  });
}

}  // namespace

void addActionRecognize(CLI::App& app, Global& global) {
  CLI::App& action = commandGroup(app, "action", "action recognition: evaluate clip classification on skeleton datasets");
  addRecognize(action, global);
  addDetectEval(action, global);
}

}  // namespace rgbd_people::cli
