// rgbd-people eval mot: CLEAR MOT and identity metrics of MOTChallenge tracker output against ground
// truth, per sequence and overall (docs/evaluation.md, "Tracking metrics").
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "cli.h"
#include "mot_json.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/eval/hota.h"
#include "rgbd_people/eval/mot_eval.h"
#include "rgbd_people/io/mot.h"
#include "rgbd_people/io/recording.h"
#include "json_number.h"

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace rgbd_people::cli {

namespace {


/// MOTChallenge layout SEQ/gt/gt.txt -> SEQ; otherwise the file stem.
std::string sequenceName(const std::string& path) {
  const fs::path p(path);
  const fs::path parent = p.parent_path();
  if (p.filename() == "gt.txt" && parent.filename() == "gt" && !parent.parent_path().filename().empty())
    return parent.parent_path().filename().string();
  const std::string stem = p.stem().string();
  return stem.empty() ? "sequence" : stem;
}

std::string readText(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(path, "no such file");
  if (fs::is_directory(path, ec)) throw Error(path, "is a folder, expected a MOTChallenge .txt file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path, "cannot open for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct MotFile {
  std::vector<MotRow> rows;
  std::vector<std::size_t> lines;  ///< 1-based line of each row
};

/// Reads a MOTChallenge file and remembers each row's line (parseMot skips blank lines the same way).
MotFile readMotFile(const std::string& path) {
  const std::string text = readText(path);
  MotFile f;
  f.rows = parseMot(text, path);
  std::size_t start = 0, line_no = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    ++line_no;
    std::string line = text.substr(start, end - start);
    start = end + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    f.lines.push_back(line_no);
  }
  if (f.lines.size() != f.rows.size()) throw Error(path, "internal error: row / line count mismatch");
  return f;
}

/// 3D: every row needs world x, y (MOTChallenge writes -1 for unknown).
void requireWorld(const MotFile& f, const std::string& path) {
  for (std::size_t i = 0; i < f.rows.size(); ++i) {
    const MotRow& r = f.rows[i];
    const std::string where = path + ":" + std::to_string(f.lines[i]);
    if (r.ground_truth)
      throw Error(where, "--3d needs the 10-column form with world x, y (this row has 9 columns: MOT16/17 gt)");
    if (r.xyz.x() == -1.0 || r.xyz.y() == -1.0)
      throw Error(where, "--3d needs world coordinates, but x, y are unknown (-1)");
  }
}

struct Sequence {
  std::string name, gt, pred;
  eval::MotMetrics metrics;
  eval::HotaMetrics hota;
};


std::string percent(double v) {
  if (!std::isfinite(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f%%", 100 * v);
  return buf;
}

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

void addEvalMot(CLI::App& eval, Global& global) {
  CLI::App* cmd = eval.add_subcommand(
      "mot", "CLEAR MOT (MOTA, MOTP, IDs), MT/PT/ML, FM and IDF1/IDP/IDR of MOTChallenge tracks against ground truth");
  struct Args {
    std::vector<std::string> gt, pred;
    bool three_d = false, devkit = false, json = false;
    std::string mt_rule;  // empty: devkit with --devkit-preprocess, else motmetrics
    double max_distance = 0.3, min_iou = 0.5, min_visible = 0.5;
    int reentry_frames = 30;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--gt", a->gt,
                  "ground truth: MOTChallenge gt.txt (9 or 10 columns) or a recording folder with ground truth "
                  "(rgbd-people simulate); repeat for several sequences")
      ->required();
  cmd->add_option("--min-visible", a->min_visible,
                  "recording --gt: people less visible than this are don't care (as in eval tracking)")
      ->capture_default_str();
  cmd->add_option("--pred", a->pred, "tracker output (MOTChallenge, 10 columns); one per --gt, in the same order")
      ->required();
  cmd->add_flag("--3d", a->three_d, "match the world x, y columns (ground-plane distance) instead of the boxes");
  cmd->add_flag("--devkit-preprocess", a->devkit,
                "MOT16/17 devkit: drop predictions matched to distractor classes 2, 7, 8, 12; keep gt class 1 with "
                "consider = 1");
  cmd->add_option("--mt-rule", a->mt_rule,
                  "MT/PT/ML binning of the tracked ratio: devkit (MT > 80 %, the MOTChallenge devkit / TrackEval; the "
                  "default with --devkit-preprocess) or motmetrics (MT >= 80 %, py-motmetrics; the default otherwise)")
      ->check(CLI::IsMember({"devkit", "motmetrics"}));
  cmd->add_option("--max-distance", a->max_distance, "3d: a match needs a ground-plane distance <= this (m)")
      ->capture_default_str();
  cmd->add_option("--min-iou", a->min_iou, "2d: a match needs IoU >= this")->capture_default_str();
  cmd->add_option("--reentry-frames", a->reentry_frames,
                  "an ID switch after the person was absent this many frames counts as a re-entry, else a swap")
      ->capture_default_str();
  cmd->add_flag("--json", a->json, "print the metrics as JSON on stdout");
  cmd->callback([&global, a] {
    resolveConfig(global);
    if (a->gt.size() != a->pred.size())
      throw Error("eval mot", "give one --pred per --gt (" + std::to_string(a->gt.size()) + " --gt, " +
                                  std::to_string(a->pred.size()) + " --pred)");
    eval::MotOptions options;
    options.mode = a->three_d ? eval::MotMode::Position3D : eval::MotMode::Box2D;
    options.min_iou = a->min_iou;
    options.max_distance = a->max_distance;
    options.reentry_frames = a->reentry_frames;
    options.devkit_preprocess = a->devkit;
    try {
      options.validate();
    } catch (const Error& e) {
      throw Error("eval mot", e.problem());
    }
    if (a->three_d && a->devkit)
      throw Error("eval mot", "--devkit-preprocess applies to MOT16/17 boxes (9-column gt has no world coordinates), "
                              "not to --3d");
    const bool box2d = options.mode == eval::MotMode::Box2D;
    const eval::TrackedRatioRule rule =
        a->mt_rule == "devkit" || (a->mt_rule.empty() && a->devkit) ? eval::TrackedRatioRule::Devkit
                                                                    : eval::TrackedRatioRule::Motmetrics;

    std::vector<Sequence> seqs;
    std::set<std::string> used;
    for (std::size_t i = 0; i < a->gt.size(); ++i) {
      Sequence s;
      s.gt = a->gt[i];
      s.pred = a->pred[i];
      std::error_code ec;
      const bool recording = fs::is_directory(s.gt, ec);
      if (recording && !isRecording(s.gt))
        throw Error(s.gt, "is a folder but not a recording (no recording.yaml): give a MOTChallenge gt.txt or a recording "
                          "folder with ground truth");
      if (recording && a->devkit) throw Error(s.gt, "--devkit-preprocess is for MOT16/17 gt.txt files, not recordings");
      s.name = recording ? fs::path(s.gt).lexically_normal().filename().string() : sequenceName(s.gt);
      if (s.name.empty()) s.name = fs::path(s.gt).lexically_normal().parent_path().filename().string();
      if (!used.insert(s.name).second) {
        s.name += "_" + std::to_string(i + 1);
        used.insert(s.name);
      }
      const MotFile pred = readMotFile(s.pred);
      if (a->three_d) requireWorld(pred, s.pred);
      std::vector<eval::MotFrame> frames;
      if (recording) {
        const std::vector<FrameTruth> truth = readRecordingTruth(s.gt);
        if (truth.empty()) throw Error(s.gt, "the recording has no ground truth (groundtruth.jsonl)");
        frames = eval::motFramesFromTruth(truth, pred.rows, a->min_visible, s.pred);
      } else {
        const MotFile gt = readMotFile(s.gt);
        if (a->three_d) requireWorld(gt, s.gt);
        try {
          frames = eval::motFramesFromRows(gt.rows, pred.rows, a->devkit);
        } catch (const Error& e) {
          throw Error(s.gt, e.problem());
        }
      }
      const eval::MotAccumulator acc = eval::accumulate(frames, options, s.gt + " vs " + s.pred);
      s.metrics = eval::computeMetrics(acc, rule);
      s.hota = eval::computeHota(eval::hotaFrames(frames, options, s.gt + " vs " + s.pred));
      seqs.push_back(std::move(s));
    }
    std::vector<eval::MotMetrics> all;
    std::vector<eval::HotaMetrics> all_hota;
    for (const Sequence& s : seqs) {
      all.push_back(s.metrics);
      all_hota.push_back(s.hota);
    }
    const eval::MotMetrics overall = eval::overallMetrics(all);
    const eval::HotaMetrics overall_hota = eval::combineHota(all_hota);

    if (a->json) {
      json out;
      out["mode"] = eval::toString(options.mode);
      if (box2d)
        out["min_iou"] = options.min_iou;
      else
        out["max_distance"] = options.max_distance;
      out["devkit_preprocess"] = a->devkit;
      out["mt_rule"] = eval::toString(rule);
      out["reentry_frames"] = options.reentry_frames;
      json per = json::object();
      for (const Sequence& s : seqs) {
        json j = motMetricsJson(s.metrics, box2d);
        j["hota"] = hotaJson(s.hota);
        j["gt"] = s.gt;
        j["pred"] = s.pred;
        per[s.name] = j;
      }
      out["sequences"] = per;
      out["overall"] = motMetricsJson(overall, box2d);
      out["overall"]["hota"] = hotaJson(overall_hota);
      std::cout << out.dump(2) << "\n";
      return;
    }
    std::printf("Tracking metrics (%s: %s)%s\n\n", box2d ? "2D" : "3D",
                box2d ? ("IoU >= " + fixed(options.min_iou, 2)).c_str()
                      : ("ground-plane distance <= " + fixed(options.max_distance, 2) + " m").c_str(),
                a->devkit ? ", MOTChallenge devkit preprocessing" : "");
    std::printf("| sequence | IDF1 | IDP | IDR | Rcll | Prcn | GT | MT | PT | ML | FP | FN | IDs | swap | re-entry | FM "
                "| MOTA | MOTP%s |\n",
                box2d ? " | MOTP (IoU)" : " (m)");
    std::printf("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: "
                "| ---: | ---: | ---:%s |\n",
                box2d ? " | ---:" : "");
    auto row = [&](const std::string& name, const eval::MotMetrics& m) {
      std::printf("| %s | %s | %s | %s | %s | %s | %zu | %zu | %zu | %zu | %zu | %zu | %zu | %zu | %zu | %zu | %s | %s",
                  name.c_str(), percent(m.idf1).c_str(), percent(m.idp).c_str(), percent(m.idr).c_str(),
                  percent(m.recall).c_str(), percent(m.precision).c_str(), m.unique_objects, m.mt, m.pt, m.ml, m.fp,
                  m.fn, m.idsw, m.idsw_swap, m.idsw_reentry, m.frag, percent(m.mota).c_str(), fixed(m.motp, 3).c_str());
      if (box2d) std::printf(" | %s", percent(m.motp_iou).c_str());
      std::printf(" |\n");
    };
    for (const Sequence& s : seqs) row(s.name, s.metrics);
    row("OVERALL", overall);
    std::printf("\nHOTA (TrackEval's definitions; %s; means over alpha = 0.05 ... 0.95)\n\n", box2d ? "similarity: IoU"
                : ("similarity: 1 - distance / " + fixed(options.max_distance, 2) + " m").c_str());
    std::printf("| sequence | HOTA | DetA | AssA | DetRe | DetPr | AssRe | AssPr | LocA | HOTA(0) | LocA(0) |\n");
    std::printf("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n");
    auto hrow = [&](const std::string& name, const eval::HotaMetrics& h) {
      std::printf("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", name.c_str(), percent(h.HOTA).c_str(),
                  percent(h.DetA).c_str(), percent(h.AssA).c_str(), percent(h.DetRe).c_str(), percent(h.DetPr).c_str(),
                  percent(h.AssRe).c_str(), percent(h.AssPr).c_str(), percent(h.LocA).c_str(), percent(h.HOTA0).c_str(),
                  percent(h.LocA0).c_str());
    };
    for (const Sequence& s : seqs) hrow(s.name, s.hota);
    hrow("OVERALL", overall_hota);
  });
}

json motMetricsJson(const eval::MotMetrics& m, bool box2d) {
  json j;
  j["mota"] = number(m.mota);
  j["motp"] = number(m.motp);
  if (box2d) j["motp_iou"] = number(m.motp_iou);
  j["fp"] = m.fp;
  j["fn"] = m.fn;
  j["idsw"] = m.idsw;
  j["idsw_swap"] = m.idsw_swap;
  j["idsw_reentry"] = m.idsw_reentry;
  j["mt"] = m.mt;
  j["pt"] = m.pt;
  j["ml"] = m.ml;
  j["frag"] = m.frag;
  j["idf1"] = number(m.idf1);
  j["idp"] = number(m.idp);
  j["idr"] = number(m.idr);
  j["recall"] = number(m.recall);
  j["precision"] = number(m.precision);
  j["frames"] = m.frames;
  j["objects"] = m.objects;
  j["predictions"] = m.predictions;
  j["matches"] = m.matches;
  j["unique_objects"] = m.unique_objects;
  j["idtp"] = m.idtp;
  j["idfp"] = m.idfp;
  j["idfn"] = m.idfn;
  return j;
}

json hotaJson(const eval::HotaMetrics& h) {
  json j;
  j["hota"] = h.HOTA;
  j["deta"] = h.DetA;
  j["assa"] = h.AssA;
  j["detre"] = h.DetRe;
  j["detpr"] = h.DetPr;
  j["assre"] = h.AssRe;
  j["asspr"] = h.AssPr;
  j["loca"] = h.LocA;
  j["hota0"] = h.HOTA0;
  j["loca0"] = h.LocA0;
  j["hotaloca0"] = h.HOTALocA0;
  json alphas = json::array(), per = json::array();
  for (std::size_t a = 0; a < eval::kHotaAlphas; ++a) {
    alphas.push_back(eval::hotaAlphas()[a]);
    per.push_back({{"hota", h.hota[a]}, {"deta", h.deta[a]}, {"assa", h.assa[a]}, {"loca", h.loca[a]},
                   {"tp", h.tp[a]}, {"fn", h.fn[a]}, {"fp", h.fp[a]}});
  }
  j["alphas"] = alphas;
  j["per_alpha"] = per;
  return j;
}

}  // namespace rgbd_people::cli
