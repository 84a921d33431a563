// rgbd-people eval detect: DET curves of detections against a recording's ground truth (docs/evaluation.md).
#include <spdlog/spdlog.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>

#include "cli.h"
#include "rgbd_people/io/recording.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/eval/detection_eval.h"
#include "rgbd_people/eval/mot_eval.h"
#include "rgbd_people/io/jsonl.h"
#include "json_number.h"

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace rgbd_people::cli {

namespace {

struct Run {
  std::string label, path;
  std::size_t frames = 0;
  std::vector<eval::DetCurve> curves;  // one per matching method, in the order of `methods`
};

std::string fileLabel(const std::string& label) {
  std::string s;
  for (char c : label) s += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.') ? c : '_';
  return s.empty() ? "run" : s;
}


}  // namespace

void addEval(CLI::App& app, Global& global) {
  CLI::App* eval = app.add_subcommand("eval", "evaluate results against ground truth (docs/evaluation.md)");
  eval->require_subcommand(1);
  addEvalMot(*eval, global);
  addEvalTracking(*eval, global);
  CLI::App* cmd = eval->add_subcommand(
      "detect", "DET curves (FPPF vs FRR, thesis Fig. 3.7) of detections against a recording's ground truth");
  struct Args {
    std::vector<std::string> detections, tracks, labels;
    std::string truth, match = "both", frame = "world", output;
    double min_visible = 0.5, min_iou = 0.5, max_distance = 0.3;
    double threshold = -std::numeric_limits<double>::infinity();
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--detections", a->detections, "detections .jsonl (rgbd-people detect); repeat for several curves");
  cmd->add_option("--tracks", a->tracks,
                  "tracks .jsonl (rgbd-people track): the tracker's DET curve (validated tracks with a box, by confidence)");
  cmd->add_option("--label", a->labels,
                  "legend label of each --detections, then each --tracks file (default: the file name)");
  cmd->add_option("--truth", a->truth, "recording folder with ground truth (rgbd-people simulate)")->required();
  cmd->add_option("--min-visible", a->min_visible, "people at least this visible must be detected; others are don't care")
      ->capture_default_str();
  cmd->add_option("--match", a->match, "matching: 2d (box IoU), 3d (ground-plane distance) or both")
      ->capture_default_str();
  cmd->add_option("--frame", a->frame, "3d matching coordinates: world (x,y of world_xyz) or camera (x,z of camera_xyz)")
      ->capture_default_str();
  cmd->add_option("--min-iou", a->min_iou, "2d: a match needs IoU >= this")->capture_default_str();
  cmd->add_option("--max-distance", a->max_distance, "3d: a match needs a distance <= this (m)")->capture_default_str();
  cmd->add_option("--threshold", a->threshold, "operating point: detections with confidence >= T (default: all)");
  cmd->add_option("-o,--output", a->output, "folder for det_2d.csv, det_3d.csv and det.png");
  cmd->add_flag("--json", a->json, "print a JSON summary on stdout");
  cmd->callback([&global, a] {
    resolveConfig(global);
    if (a->detections.empty() && a->tracks.empty()) throw Error("eval detect", "give --detections and/or --tracks files");
    const std::size_t inputs = a->detections.size() + a->tracks.size();
    if (!a->labels.empty() && a->labels.size() != inputs)
      throw Error("--label", "give one --label per --detections / --tracks file (" + std::to_string(inputs) +
                                 " files, " + std::to_string(a->labels.size()) + " labels)");
    if (!std::isfinite(a->min_visible) || a->min_visible < 0 || a->min_visible > 1)
      throw Error("--min-visible", "must be a number in [0, 1]");
    if (std::isnan(a->threshold)) throw Error("--threshold", "must be a number");
    std::vector<eval::MatchMethod> methods;
    if (a->match == "2d" || a->match == "both") methods.push_back(eval::MatchMethod::Box2D);
    if (a->match == "3d" || a->match == "both") methods.push_back(eval::MatchMethod::Position3D);
    if (methods.empty()) throw Error("--match", "expected 2d, 3d or both, got '" + a->match + "'");
    if (a->frame != "world" && a->frame != "camera")
      throw Error("--frame", "expected world or camera, got '" + a->frame + "'");
    eval::MatchOptions base;
    base.min_visible = a->min_visible;
    base.min_iou = a->min_iou;
    base.max_distance = a->max_distance;
    base.frame = a->frame == "world" ? eval::PositionFrame::World : eval::PositionFrame::Camera;
    try {
      eval::validate(base);
    } catch (const Error& e) {
      throw Error("eval detect", e.problem());
    }

    const std::vector<FrameTruth> truth = readRecordingTruth(a->truth);
    std::vector<Run> runs;
    std::set<std::string> used;
    for (std::size_t i = 0; i < inputs; ++i) {
      Run r;
      const bool is_tracks = i >= a->detections.size();
      r.path = is_tracks ? a->tracks[i - a->detections.size()] : a->detections[i];
      r.label = a->labels.empty() ? fs::path(r.path).stem().string() : a->labels[i];
      if (!used.insert(r.label).second) r.label += "_" + std::to_string(i + 1);
      const std::vector<DetectionFrame> dets =
          is_tracks ? eval::tracksAsDetections(readTracksJsonl(r.path)) : readDetectionsJsonl(r.path);
      if (dets.empty()) throw Error(r.path, "holds no frames");
      r.frames = dets.size();
      for (eval::MatchMethod m : methods) {
        eval::MatchOptions o = base;
        o.method = m;
        r.curves.push_back(eval::evaluateDetections(dets, truth, o, r.path, a->truth));
        r.curves.back().label = r.label;
      }
      if (dets.size() < truth.size())
        spdlog::warn("{}: {} frames, the ground truth has {}: only those frames are evaluated", r.path, dets.size(),
                     truth.size());
      runs.push_back(std::move(r));
    }

    if (!a->output.empty()) {
      std::vector<eval::PlotCurve> plot;
      for (std::size_t i = 0; i < runs.size(); ++i)
        for (std::size_t k = 0; k < methods.size(); ++k) {
          const std::string name = std::string("det_") + eval::toString(methods[k]) +
                                   (runs.size() > 1 ? "_" + fileLabel(runs[i].label) : "") + ".csv";
          eval::writeDetCsv((fs::path(a->output) / name).string(), runs[i].curves[k]);
          eval::PlotCurve pc;
          pc.curve = &runs[i].curves[k];
          pc.label = runs[i].label + (methods[k] == eval::MatchMethod::Box2D ? " (2D)" : " (3D)");
          pc.dashed = methods[k] == eval::MatchMethod::Position3D;
          pc.color_index = static_cast<int>(i);
          pc.threshold = a->threshold;
          plot.push_back(pc);
        }
      eval::PlotOptions po;
      po.title = "DET curve: " + fs::path(a->truth).filename().string() + " (people >= " +
                 std::to_string(static_cast<int>(std::lround(100 * a->min_visible))) + " % visible)";
      eval::writeDetPlot((fs::path(a->output) / "det.png").string(), plot, po);
      spdlog::info("wrote the DET curves to {}", a->output);
    }

    auto summary = [&](const Run& r) {
      json j = {{"label", r.label}, {"detections", r.path}, {"truth", a->truth}, {"frames", r.frames},
                {"truth_frames", truth.size()}, {"min_visible", a->min_visible}, {"threshold", number(a->threshold)}};
      j["required"] = r.curves.front().required;
      j["dont_care"] = r.curves.front().dont_care;
      j["detection_count"] = r.curves.front().detections;
      for (std::size_t k = 0; k < methods.size(); ++k) {
        const eval::DetCurve& c = r.curves[k];
        const eval::DetPoint p = c.at(a->threshold);
        j[eval::toString(methods[k])] = {{"tp", p.tp},     {"fp", p.fp},     {"fn", p.fn},
                                         {"fppf", p.fppf}, {"frr", p.frr}, {"frr_at_fppf_0.01", c.frrAtFppf(0.01)}};
      }
      return j;
    };
    if (a->json) {
      if (runs.size() == 1) {
        std::cout << summary(runs.front()).dump(2) << "\n";
      } else {
        json list = json::array();
        for (const Run& r : runs) list.push_back(summary(r));
        std::cout << json{{"runs", list}}.dump(2) << "\n";
      }
      return;
    }
    for (const Run& r : runs) {
      const eval::DetCurve& c0 = r.curves.front();
      std::printf("%s: %zu frames (ground truth: %zu), %zu people to detect, %zu don't care, %zu detections\n",
                  r.label.c_str(), r.frames, truth.size(), c0.required, c0.dont_care, c0.detections);
      for (std::size_t k = 0; k < methods.size(); ++k) {
        const eval::DetCurve& c = r.curves[k];
        const eval::DetPoint p = c.at(a->threshold);
        char at[64] = "all detections";
        if (std::isfinite(a->threshold)) std::snprintf(at, sizeof at, "threshold %g", a->threshold);
        std::printf("  %s: at %s: TP %zu  FP %zu  FN %zu  FPPF %.4g  FRR %.1f %%  |  FRR at FPPF 0.01: %.1f %%\n",
                    eval::toString(methods[k]), at, p.tp, p.fp, p.fn, p.fppf, 100 * p.frr, 100 * c.frrAtFppf(0.01));
      }
    }
  });
}

}  // namespace rgbd_people::cli
