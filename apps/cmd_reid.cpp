// rgbd-people reid ...: short-term re-identification (thesis 4.1; docs/reid.md).
//   reid bench     the synthetic benchmarks (biwi-like, ias-like-a, ias-like-b), Table 4.1-like
//   reid eval      a gallery recording against a probe recording (ground-truth person ids)
//   reid enroll    a gallery file (.rgbg) from a recording
//   reid identify  the people of a recording against a gallery file (JSON Lines)
#include <spdlog/spdlog.h>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <sstream>

#include "cli.h"
#include "rgbd_people/config/config.h"
#include "reid_longterm_cli.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/eval/reid_eval.h"
#include "rgbd_people/core/atomic_file.h"
#include "rgbd_people/io/recording.h"
#include "rgbd_people/reid/matching.h"
#include "rgbd_people/reid/signature.h"
#include "rgbd_people/pipeline/reid_recordings.h"
#include "rgbd_people/suites/reid_suite.h"
#include "rgbd_people/pose/skeleton_estimator.h"
#include "json_number.h"

namespace rgbd_people::cli {

namespace {

using json = nlohmann::ordered_json;

// "all" -> every method of this build; otherwise the names as given (checked by makeExtractor).
std::vector<std::string> resolveMethods(const std::vector<std::string>& given, const std::string& fallback) {
  if (given.empty()) return {fallback};
  std::vector<std::string> out;
  for (const std::string& m : given) {
    if (m == "all") {
      for (const std::string& n : reid::methodNames())
        if (std::find(out.begin(), out.end(), n) == out.end()) out.push_back(n);
    } else if (std::find(out.begin(), out.end(), m) == out.end()) {
      out.push_back(m);
    }
  }
  return out;
}

std::vector<std::unique_ptr<reid::Extractor>> makeExtractors(const std::vector<std::string>& methods,
                                                             const ReidOptions& base) {
  std::vector<std::unique_ptr<reid::Extractor>> out;
  for (const std::string& m : methods) {
    ReidOptions o = base;
    o.method = m;
    out.push_back(reid::makeExtractor(o));
  }
  return out;
}

// JSON of a number that may be +inf (no comparable joint): null then.

json methodJson(const suites::ReidMethodResult& m) {
  json j;
  j["method"] = m.method;
  j["rank1"] = m.scores.rank1;
  j["nauc"] = m.scores.nauc;
  j["rank1_multi"] = m.scores.rank1_multi;
  j["cmc"] = m.scores.cmc;
  j["probes"] = m.scores.probes;
  j["sequences"] = m.scores.sequences;
  j["gallery_frames"] = m.gallery_frames;
  j["probe_frames"] = m.probe_frames;
  j["extract_ms"] = m.extract_ms;
  j["match_ms"] = m.match_ms;
  json per = json::object();
  for (const auto& [s, v] : m.scores.rank1_per_subject) per[std::to_string(s)] = v;
  j["rank1_per_subject"] = per;
  return j;
}

// One method: its object at the top level; several: {"methods": {name: object}} beside the common keys.
json resultsJson(const std::vector<suites::ReidMethodResult>& methods, json head) {
  if (methods.size() == 1) {
    const json one = methodJson(methods.front());
    for (auto it = one.begin(); it != one.end(); ++it) head[it.key()] = it.value();
    return head;
  }
  json all = json::object();
  for (const auto& m : methods) all[m.method] = methodJson(m);
  head["methods"] = all;
  return head;
}

// Table 4.1's columns.
std::string tableMarkdown(const std::vector<suites::ReidMethodResult>& methods) {
  std::ostringstream o;
  o << "| method | rank-1 % | nAUC % | R1 multi % | extraction ms | matching ms | gallery frames | probe frames |\n";
  o << "|---|---:|---:|---:|---:|---:|---:|---:|\n";
  char buf[256];
  for (const auto& m : methods) {
    std::snprintf(buf, sizeof buf, "| %s | %.1f | %.2f | %.1f | %.2f | %.4f | %zu | %zu |\n", m.method.c_str(),
                  100 * m.scores.rank1, 100 * m.scores.nauc, 100 * m.scores.rank1_multi, m.extract_ms, m.match_ms,
                  m.gallery_frames, m.probe_frames);
    o << buf;
  }
  return o.str();
}

void writeCmc(const std::string& path, const std::vector<suites::ReidMethodResult>& methods, const std::string& title) {
  std::vector<std::pair<std::string, std::vector<double>>> curves;
  for (const auto& m : methods) curves.emplace_back(m.method, m.scores.cmc);
  eval::writeCmcPlot(path, curves, title);
}

// Skeletons of the views: "tracker" (recorded) or "estimated" (the project's own skeletal tracker on the
// person's mask; issue 10). Returns the estimator's forest for "estimated", else nothing.
std::optional<pose::BodyPartForest> skeletonForest(const std::string& skeletons, const Config& config) {
  if (skeletons == "tracker") return std::nullopt;
  if (skeletons != "estimated") throw Error("--skeletons", "must be tracker or estimated (got '" + skeletons + "')");
  config.skeleton.validate();
  return pose::BodyPartForest::load(config.skeleton.model.empty() ? pose::defaultModelPath() : config.skeleton.model);
}

void addReidBench(CLI::App& reid, Global& global) {
  CLI::App* cmd = reid.add_subcommand("bench", "re-identification benchmark on the synthetic world (Table 4.1)");
  struct Args {
    suites::ReidSuiteOptions o;
    std::vector<std::string> methods;
    std::string cmc_plot, report;
    bool json = false;
    LongTermArgs lt;
  };
  auto a = std::make_shared<Args>();
  std::string suites_help = "suite:";
  for (const auto& [name, d] : suites::reidSuites()) suites_help += " " + name;
  cmd->add_option("--suite", a->o.suite, suites_help)->capture_default_str();
  cmd->add_option("--method", a->methods, "method (repeatable) or all; default: the config's reid.method");
  cmd->add_option("--seed", a->o.seed, "seed of the synthetic world")->capture_default_str();
  cmd->add_option("--people", a->o.people, "people (0: the suite's, 28 / 11)")->capture_default_str();
  cmd->add_option("--frames", a->o.frames, "frames per sequence (0: the suite's, 40 / 60)")->capture_default_str();
  cmd->add_option("--jobs", a->o.jobs, "threads rendering and extracting")->capture_default_str();
  cmd->add_option("--skeletons", a->o.skeletons, "skeletons of the views: tracker (recorded in the ground truth) | estimated (the project's own skeletal tracker)")->capture_default_str();
  cmd->add_flag("--json", a->json, "print the results as JSON (one method: flat; several: keyed by method)");
  cmd->add_option("--cmc-plot", a->cmc_plot, "write the CMC curves as a PNG");
  cmd->add_option("--report", a->report, "write the table as a Markdown file");
  addLongTermOptions(*cmd, a->lt);
  cmd->callback([&global, a] {
    resolveConfig(global);
    a->o.methods = resolveMethods(a->methods, global.config.reid.method);
    if (longTermMethods(a->o.methods)) {  // pcm, pcm-no-warp, skeleton, pcm+skeleton, face, face+skeleton (cmd_reid_longterm.cpp)
      runLongTermBench(a->o, a->o.methods, a->lt, {a->json, a->cmc_plot, a->report}, global);
      return;
    }
    a->o.log = [&global](const std::string& m) {
      if (!global.quiet) spdlog::info("{}", m);
    };
    // A progress bar that also stops the run after Ctrl-C (Progress::update throws Interrupted).
    std::unique_ptr<Progress> bar;
    a->o.progress = [&bar, &global](std::size_t done, std::size_t total) {
      if (!bar) bar = std::make_unique<Progress>("reid bench", total, !global.quiet);
      bar->update(done);
    };
    const auto t0 = std::chrono::steady_clock::now();
    const suites::ReidSuiteResult r = suites::runReidSuite(a->o, global.config);
    bar.reset();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::ostringstream md;
    md << "Re-identification suite " << r.suite << " (seed " << r.seed << "): " << r.gallery_views << " gallery + "
       << r.probe_views << " probe views, " << std::lround(seconds) << " s\n\n"
       << tableMarkdown(r.methods);
    // Outputs are written only once everything has been computed (each through AtomicFile).
    if (!a->cmc_plot.empty()) writeCmc(a->cmc_plot, r.methods, "CMC, " + r.suite);
    if (!a->report.empty()) writeFileAtomic(a->report, md.str());
    if (a->json) {
      json head;
      head["suite"] = r.suite;
      head["seed"] = r.seed;
      head["skeletons"] = a->o.skeletons;
      head["gallery_views"] = r.gallery_views;
      head["probe_views"] = r.probe_views;
      head["seconds"] = seconds;
      std::cout << resultsJson(r.methods, head).dump(2) << "\n";
    } else {
      std::cout << md.str();
    }
  });
}

void addReidEval(CLI::App& reid, Global& global) {
  CLI::App* cmd = reid.add_subcommand(
      "eval", "score a gallery recording against a probe recording (subjects = ground-truth person ids)");
  struct Args {
    std::string gallery, probe, cmc_plot;
    std::vector<std::string> methods;
    bool json = false;
    std::string skeletons = "tracker";
    LongTermArgs lt;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--skeletons", a->skeletons, "skeletons of the views: tracker (recorded in the ground truth) | estimated (the project's own skeletal tracker)")->capture_default_str();
  addLongTermOptions(*cmd, a->lt);
  cmd->add_option("--gallery", a->gallery, "gallery recording (training frames)")->required();
  cmd->add_option("--probe", a->probe, "probe recording (test frames; the same person ids)")->required();
  cmd->add_option("--method", a->methods, "method (repeatable) or all; default: the config's reid.method");
  cmd->add_flag("--json", a->json, "print the results as JSON (one method: flat; several: keyed by method)");
  cmd->add_option("--cmc-plot", a->cmc_plot, "write the CMC curves as a PNG");
  cmd->callback([&global, a] {
    resolveConfig(global);
    const std::vector<std::string> methods = resolveMethods(a->methods, global.config.reid.method);
    const auto forest = skeletonForest(a->skeletons, global.config);
    if (longTermMethods(methods)) {  // cmd_reid_longterm.cpp
      const auto g = reid::longTermRecordingSamples(a->gallery, global.config, forest, false);
      const auto p = reid::longTermRecordingSamples(a->probe, global.config, forest, true);
      runLongTermEval(g, p, methods, a->lt, {a->json, a->cmc_plot, ""}, a->gallery, a->probe, global);
      return;
    }
    const auto extractors = makeExtractors(methods, global.config.reid);
    reid::RecordingSignatures g = reid::recordingSignatures(a->gallery, extractors, global.config.reid, global.config, forest);
    reid::RecordingSignatures p = reid::recordingSignatures(a->probe, extractors, global.config.reid, global.config, forest);
    std::vector<suites::ReidMethodResult> results;
    for (std::size_t m = 0; m < methods.size(); ++m) {
      ReidOptions o = global.config.reid;
      o.method = methods[m];
      std::vector<double> ms = g.ms[m];
      ms.insert(ms.end(), p.ms[m].begin(), p.ms[m].end());
      results.push_back(suites::scoreSignatures(o, g.sigs[m], p.sigs[m], std::move(ms), [&global](const std::string& l) {
        if (!global.quiet) spdlog::warn("{}", l);
      }));
    }
    if (!a->cmc_plot.empty()) writeCmc(a->cmc_plot, results, "CMC");
    if (a->json) {
      json head;
      head["gallery"] = a->gallery;
      head["probe"] = a->probe;
      head["gallery_views"] = g.usable;
      head["probe_views"] = p.usable;
      std::cout << resultsJson(results, head).dump(2) << "\n";
    } else {
      std::cout << "gallery " << a->gallery << ": " << g.usable << " usable views; probe " << a->probe << ": "
                << p.usable << " usable views\n\n"
                << tableMarkdown(results);
    }
  });
}

void addReidEnroll(CLI::App& reid, Global& global) {
  CLI::App* cmd = reid.add_subcommand("enroll", "build a gallery file from a recording (subjects = ground-truth ids)");
  struct Args {
    std::string recording, output, method;
    std::string skeletons = "tracker";
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--skeletons", a->skeletons, "skeletons of the views: tracker (recorded in the ground truth) | estimated (the project's own skeletal tracker)")->capture_default_str();
  cmd->add_option("recording", a->recording, "recording folder with ground truth (masks, tracker skeletons)")->required();
  cmd->add_option("-o,--output", a->output, "gallery file to write (e.g. people.gal, docs/reid-gallery-format.md)")->required();
  cmd->add_option("--method", a->method, "method (default: the config's reid.method)");
  cmd->callback([&global, a] {
    resolveConfig(global);
    ReidOptions o = global.config.reid;
    if (!a->method.empty()) o.method = a->method;
    std::vector<std::unique_ptr<reid::Extractor>> ex;
    ex.push_back(reid::makeExtractor(o));
    reid::RecordingSignatures s = reid::recordingSignatures(a->recording, ex, o, global.config,
                                                skeletonForest(a->skeletons, global.config));
    reid::Gallery gallery(o);
    for (reid::Signature& sig : s.sigs[0]) gallery.add(std::move(sig));
    gallery.save(a->output);
    if (!global.quiet)
      spdlog::info("{}: {} frames of {} subjects ({}) from {} usable of {} views", a->output, gallery.size(),
                   gallery.subjects().size(), o.method, s.usable, s.views);
  });
}

void addReidIdentify(CLI::App& reid, Global& global) {
  CLI::App* cmd = reid.add_subcommand(
      "identify", "re-identify the people of a recording against a gallery file: per frame and per sequence (JSON Lines)");
  struct Args {
    std::string recording, gallery, output;
    bool json = false;
    int top = 0;
    std::string skeletons = "tracker";
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--skeletons", a->skeletons, "skeletons of the views: tracker (recorded in the ground truth) | estimated (the project's own skeletal tracker)")->capture_default_str();
  cmd->add_option("recording", a->recording, "recording folder with ground truth (masks, tracker skeletons)")->required();
  cmd->add_option("--gallery", a->gallery, "gallery file written by reid enroll")->required();
  cmd->add_option("-o,--output", a->output, "JSON Lines file to write");
  cmd->add_option("--top", a->top, "subjects listed per frame (0: all)")->capture_default_str();
  cmd->add_flag("--json", a->json, "print the JSON Lines on standard output (instead of the summary table)");
  cmd->callback([&global, a] {
    resolveConfig(global);
    if (a->top < 0) throw Error("reid identify", "--top must be >= 0");
    const reid::Gallery gallery = reid::Gallery::load(a->gallery);
    if (gallery.empty()) throw Error(a->gallery, "gallery holds no frames");
    const ReidOptions& o = gallery.options();  // the gallery's method and matching
    std::vector<std::unique_ptr<reid::Extractor>> ex;
    ex.push_back(reid::makeExtractor(o));
    std::vector<std::string> lines;
    std::map<int, std::vector<eval::ReidProbe>> per_sequence;
    std::size_t usable = 0;
    const std::size_t views = reid::recordingViews(a->recording, [&](const reid::PersonView& v) {
      if (!reid::usableView(v, global.config.reid)) return;
      ++usable;
      const reid::Signature sig = ex[0]->compute(v);
      const std::vector<reid::SubjectMatch> ranked = gallery.rank(sig);
      eval::ReidProbe p;
      p.truth = v.person;
      p.sequence = v.sequence;
      json ranking = json::array();
      for (std::size_t k = 0; k < ranked.size(); ++k) {
        p.ranking.push_back(ranked[k].person);
        p.distances.push_back(ranked[k].distance);
        if (a->top == 0 || k < std::size_t(a->top))
          ranking.push_back(json{{"subject", ranked[k].person}, {"distance", number(ranked[k].distance)}});
      }
      json line;
      line["type"] = "frame";
      line["frame"] = v.frame.index;
      line["stamp"] = v.frame.stamp;
      line["person"] = v.person;
      line["identity"] = ranked.empty() || !std::isfinite(ranked.front().distance) ? json(nullptr) : json(ranked.front().person);
      line["ranking"] = ranking;
      lines.push_back(line.dump());
      per_sequence[v.sequence].push_back(std::move(p));
    }, global.config, skeletonForest(a->skeletons, global.config));
    if (usable == 0)
      throw Error(a->recording, "none of its " + std::to_string(views) +
                                    " person views is usable (reid.max_range, reid.border_margin, reid.min_tracked_joints)");
    std::ostringstream table;
    table << "| person | frames | identity (vote) | votes |\n|---:|---:|---:|---:|\n";
    for (const auto& [seq, frames] : per_sequence) {
      std::vector<const eval::ReidProbe*> ptrs;
      for (const auto& f : frames) ptrs.push_back(&f);
      const int id = eval::voteSequence(ptrs);
      std::size_t votes = 0;
      for (const auto& f : frames) votes += !f.ranking.empty() && f.ranking.front() == id;
      json line;
      line["type"] = "sequence";
      line["person"] = seq;
      line["frames"] = frames.size();
      line["identity"] = id >= 0 ? json(id) : json(nullptr);
      line["votes"] = votes;
      lines.push_back(line.dump());
      table << "| " << seq << " | " << frames.size() << " | " << (id >= 0 ? std::to_string(id) : "-") << " | " << votes
            << " |\n";
    }
    if (!a->output.empty()) {
      AtomicFile out(a->output);
      for (const std::string& l : lines) out.writeLine(l);
      out.commit();
    }
    if (a->json) {
      for (const std::string& l : lines) std::cout << l << "\n";
    } else {
      std::cout << table.str();
    }
  });
}

}  // namespace

void addReid(CLI::App& app, Global& global) {
  auto* reid = app.add_subcommand("reid", "re-identification: evaluate, benchmark, enrol and identify people");
  reid->require_subcommand(1);
  addReidBench(*reid, global);
  addReidEval(*reid, global);
  addReidEnroll(*reid, global);
  addReidIdentify(*reid, global);
  addReidModel(*reid, global, [](const std::string& folder, const std::string& skeletons, const Config& config) {
    return reid::longTermRecordingSamples(folder, config, skeletonForest(skeletons, config), false);
  });
}

}  // namespace rgbd_people::cli
