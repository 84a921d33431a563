// rgbd-people reid bench / reid eval with the long-term methods (thesis 4.2.7, Tables 4.2 and 4.4;
// docs/reid-longterm.md, "Benchmarks"). Thin: the suite and the scoring are suites::runLongTermSuite
// and reid::scoreLongTerm.
#include <spdlog/spdlog.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>

#include "reid_longterm_cli.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/pipeline/body_model_files.h"
#include "rgbd_people/core/atomic_file.h"
#include "rgbd_people/viz/draw.h"

namespace rgbd_people::cli {

namespace {

using json = nlohmann::ordered_json;

json scoresJson(const eval::ReidScores& s) {
  json j;
  j["rank1"] = s.rank1;
  j["nauc"] = s.nauc;
  j["rank1_multi"] = s.rank1_multi;
  j["probes"] = s.probes;
  j["sequences"] = s.sequences;
  j["cmc"] = s.cmc;
  json mr = json::object();
  for (const auto& [k, v] : s.mean_rank_per_subject) mr[std::to_string(k)] = v;
  j["mean_rank_per_subject"] = mr;
  return j;
}

json resultJson(const reid::LongTermResult& r, json head) {
  head["gallery_views"] = r.gallery_views;
  head["probe_views"] = r.probe_views;
  head["gallery_selected"] = r.gallery_selected;
  head["probe_selected"] = r.probe_selected;
  head["gallery_subjects"] = r.gallery_subjects;
  head["probe_subjects"] = r.probe_subjects;
  head["model_points"] = r.model_points;
  json rej = json::object();
  for (const auto& [k, v] : r.rejected) rej[k] = v;
  head["rejected"] = rej;
  json t;
  t["segmentation_ms"] = r.timings.segmentation_ms;
  t["transformation_ms"] = r.timings.transformation_ms;
  t["filtering_ms"] = r.timings.filtering_ms;
  t["matching_ms"] = r.timings.matching_ms;
  t["models"] = r.timings.models;
  t["fps"] = r.timings.fps();
  head["timings"] = t;
  json methods = json::object();
  for (const auto& m : r.methods) {
    json j;
    j["cross_validation"] = m.has_cv ? scoresJson(m.cv) : json(nullptr);
    j["test"] = scoresJson(m.test);
    j["gallery_frames"] = m.gallery_frames;
    j["probe_frames"] = m.probe_frames;
    j["match_ms"] = m.match_ms;
    methods[m.method] = j;
  }
  head["methods"] = methods;
  return head;
}

// Tables 4.2 / 4.4: cross validation and test, rank-1, nAUC, R1 multi.
std::string tableMarkdown(const reid::LongTermResult& r, const std::string& test_name) {
  std::ostringstream o;
  o << "| method | CV rank-1 % | CV nAUC % | CV R1 multi % | " << test_name << " rank-1 % | nAUC % | R1 multi % | match ms | gallery / "
    << test_name << " frames |\n";
  o << "|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  char buf[320];
  for (const auto& m : r.methods) {
    std::string cv = "- | - | -";
    if (m.has_cv) {
      std::snprintf(buf, sizeof buf, "%.1f | %.1f | %.1f", 100 * m.cv.rank1, 100 * m.cv.nauc, 100 * m.cv.rank1_multi);
      cv = buf;
    }
    std::snprintf(buf, sizeof buf, "| %s | %s | %.1f | %.1f | %.1f | %.2f | %zu / %zu |\n", m.method.c_str(), cv.c_str(),
                  100 * m.test.rank1, 100 * m.test.nauc, 100 * m.test.rank1_multi, m.match_ms, m.gallery_frames,
                  m.probe_frames);
    o << buf;
  }
  return o.str();
}

std::string summary(const reid::LongTermResult& r) {
  std::ostringstream o;
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "frames selected: gallery %zu of %zu (%zu subjects), probe %zu of %zu (%zu subjects); models %.0f points\n",
                r.gallery_selected, r.gallery_views, r.gallery_subjects, r.probe_selected, r.probe_views,
                r.probe_subjects, r.model_points);
  o << buf;
  if (!r.rejected.empty()) {
    o << "rejected:";
    bool first = true;
    for (const auto& [k, v] : r.rejected) o << (first ? " " : "; ") << k << " " << v, first = false;
    o << "\n";
  }
  std::snprintf(buf, sizeof buf,
                "per frame (median, one thread): segmentation %.2f ms, transformation %.2f ms, filtering %.2f ms, "
                "matching against %zu models %.2f ms: %.1f fps\n",
                r.timings.segmentation_ms, r.timings.transformation_ms, r.timings.filtering_ms, r.timings.models,
                r.timings.matching_ms, r.timings.fps());
  o << buf;
  return o.str();
}

void writeOutputs(const reid::LongTermResult& r, const LongTermArgs& args, const LongTermOutputs& out,
                  const std::string& title, const std::string& md) {
  if (!out.cmc_plot.empty()) {
    std::vector<std::pair<std::string, std::vector<double>>> curves;
    for (const auto& m : r.methods) curves.emplace_back(m.method, m.test.cmc);
    eval::writeCmcPlot(out.cmc_plot, curves, "CMC, " + title);
  }
  if (!args.ranking_plot.empty()) suites::writeMeanRankPlot(args.ranking_plot, r.methods, "Mean rank per subject, " + title);
  if (!out.report.empty()) writeFileAtomic(out.report, md);
}

reid::LongTermScoreOptions scoreOptions(const std::vector<std::string>& methods, const LongTermArgs& args, int jobs,
                                          Global& global) {
  reid::LongTermScoreOptions so;
  so.methods = methods;
  so.folds = args.folds;
  so.model_frames = args.model_frames;
  so.refine_best = args.refine_best;
  so.skeleton_classifier = args.skeleton_classifier;
  so.jobs = jobs;
  so.log = [&global](const std::string& m) {
    if (!global.quiet) spdlog::info("reid longterm: {}", m);
  };
  return so;
}

}  // namespace

void addLongTermOptions(CLI::App& cmd, LongTermArgs& a) {
  cmd.add_option("--folds", a.folds, "long-term methods: cross-validation folds on the gallery (0: none)")->capture_default_str();
  cmd.add_option("--model-frames", a.model_frames, "long-term methods: frames per body model, evenly spaced (0: all)")->capture_default_str();
  cmd.add_option("--refine-best", a.refine_best, "long-term methods: ICP only for this many best models per frame (0: all)")->capture_default_str();
  cmd.add_option("--skeleton-classifier", a.skeleton_classifier, "long-term methods: nn | svm | generic (thesis 4.2.6)")->capture_default_str();
  cmd.add_option("--ranking-plot", a.ranking_plot, "long-term methods: write the mean rank per subject as a PNG (Fig. 4.18)");
}

bool longTermMethods(const std::vector<std::string>& methods) {
  std::size_t n = 0;
  for (const std::string& m : methods) n += reid::isLongTermMethod(m);
  if (n != 0 && n != methods.size())
    throw Error("--method", "long-term methods (pcm, pcm-no-warp, skeleton, pcm+skeleton, face, face+skeleton) cannot be mixed with short-term ones");
  return n != 0;
}

void runLongTermBench(const suites::ReidSuiteOptions& o, const std::vector<std::string>& methods,
                      const LongTermArgs& args, const LongTermOutputs& out, Global& global) {
  suites::LongTermSuiteOptions lo;
  lo.suite = o.suite == "biwi-like" ? "biwi-like-longterm-walking" : o.suite;
  lo.seed = o.seed;
  lo.people = o.people;
  lo.frames = o.frames;
  lo.score = scoreOptions(methods, args, o.jobs, global);
  std::unique_ptr<Progress> bar;
  lo.progress = [&bar, &global](std::size_t done, std::size_t total) {
    if (!bar) bar = std::make_unique<Progress>("reid bench", total, !global.quiet);
    bar->update(done);
  };
  const auto t0 = std::chrono::steady_clock::now();
  const suites::LongTermSuiteResult r = suites::runLongTermSuite(lo, global.config);
  bar.reset();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::ostringstream md;
  md << "Long-term re-identification suite " << r.suite << " (seed " << r.seed << ", skeleton classifier "
     << args.skeleton_classifier << ", " << args.folds << " folds, refine best " << args.refine_best << "), " << std::lround(seconds) << " s\n\n"
     << summary(r.result) << "\n"
     << tableMarkdown(r.result, "test");
  writeOutputs(r.result, args, out, r.suite, md.str());
  if (out.json) {
    json head;
    head["suite"] = r.suite;
    head["seed"] = r.seed;
    head["skeleton_classifier"] = args.skeleton_classifier;
    head["folds"] = args.folds;
    head["seconds"] = seconds;
    std::cout << resultJson(r.result, head).dump(2) << "\n";
  } else {
    std::cout << md.str();
  }
}

void runLongTermEval(const std::vector<reid::LongTermSample>& gallery, const std::vector<reid::LongTermSample>& probes,
                     const std::vector<std::string>& methods, const LongTermArgs& args, const LongTermOutputs& out,
                     const std::string& gallery_name, const std::string& probe_name, Global& global) {
  const reid::LongTermResult r =
      reid::scoreLongTerm(gallery, probes, scoreOptions(methods, args, 2, global), global.config);
  std::ostringstream md;
  md << "gallery " << gallery_name << ", probe " << probe_name << "\n\n" << summary(r) << "\n" << tableMarkdown(r, "probe");
  writeOutputs(r, args, out, probe_name, md.str());
  if (out.json) {
    json head;
    head["gallery"] = gallery_name;
    head["probe"] = probe_name;
    head["skeleton_classifier"] = args.skeleton_classifier;
    head["folds"] = args.folds;
    std::cout << resultJson(r, head).dump(2) << "\n";
  } else {
    std::cout << md.str();
  }
}

void addReidModel(CLI::App& reid, Global& global, RecordingSamples recording_samples) {
  CLI::App* model = reid.add_subcommand("model", "long-term body models (thesis 4.2.3): build them as PCD / PLY, view them as PNG");
  model->require_subcommand(1);

  CLI::App* build = model->add_subcommand(
      "build", "build the standard-pose body models of a long-term suite's or a recording's people");
  struct BuildArgs {
    std::string suite, recording, output, view, format = "ply", set = "gallery", skeletons = "tracker";
    std::uint64_t seed = 1;
    int people = 0, frames = 0, person = -1, model_frames = 0, jobs = 2, size = 400;
  };
  auto b = std::make_shared<BuildArgs>();
  std::string suites_help = "long-term suite:";
  for (const auto& [name, d] : suites::longTermSuites()) suites_help += " " + name;
  auto* suite_opt = build->add_option("--suite", b->suite, suites_help);
  auto* rec_opt = build->add_option("--recording", b->recording, "recording with ground truth (person ids, masks, skeletons)");
  suite_opt->excludes(rec_opt);
  build->add_option("--seed", b->seed, "--suite: seed of the synthetic world")->capture_default_str();
  build->add_option("--people", b->people, "--suite: people (0: the suite's)")->capture_default_str();
  build->add_option("--frames", b->frames, "--suite: frames per sequence (0: the suite's)")->capture_default_str();
  build->add_option("--split", b->set, "--suite: the gallery's or the probe's views (gallery | probe)")->capture_default_str();
  build->add_option("--skeletons", b->skeletons, "--recording: tracker | estimated")->capture_default_str();
  build->add_option("--person", b->person, "only this person: --output is then the model file");
  build->add_option("--model-frames", b->model_frames, "frames per model, evenly spaced (0: all selected)")->capture_default_str();
  build->add_option("--output", b->output, "the model file (.pcd / .ply) with --person, else a folder for person_<id>.<format>")->required();
  build->add_option("--format", b->format, "file format without --person: ply | pcd")->capture_default_str();
  build->add_option("--view", b->view, "with --person: also write its picture as this PNG");
  build->add_option("--size", b->size, "--view: pixels per view")->capture_default_str();
  build->add_option("--jobs", b->jobs, "threads")->capture_default_str();
  build->callback([&global, b, recording_samples] {
    resolveConfig(global);
    if (b->suite.empty() == b->recording.empty()) throw Error("reid model build", "give --suite or --recording");
    if (b->format != "ply" && b->format != "pcd") throw Error("--format", "must be ply or pcd (got '" + b->format + "')");
    if (b->set != "gallery" && b->set != "probe") throw Error("--set", "must be gallery or probe (got '" + b->set + "')");
    if (!b->view.empty() && b->person < 0) throw Error("--view", "needs --person");
    std::vector<reid::LongTermSample> samples;
    if (!b->recording.empty()) {
      samples = recording_samples(b->recording, b->skeletons, global.config);
    } else {
      suites::LongTermSuiteOptions lo;
      lo.suite = b->suite;
      lo.seed = b->seed;
      lo.people = b->people;
      lo.frames = b->frames;
      lo.score.jobs = b->jobs;
      std::vector<reid::LongTermSample> gallery, probes;
      suites::generateLongTermSamples(lo, global.config, gallery, probes);
      samples = std::move(b->set == "gallery" ? gallery : probes);
    }
    if (b->person >= 0) {
      std::vector<reid::LongTermSample> mine;
      for (auto& s : samples)
        if (s.person == b->person) mine.push_back(std::move(s));
      if (mine.empty()) throw Error("--person", "no view of person " + std::to_string(b->person));
      samples = std::move(mine);
    }
    reid::LongTermScoreOptions so;
    so.model_frames = b->model_frames;
    so.jobs = b->jobs;
    const std::map<int, reid::BodyModel> models = reid::buildBodyModels(samples, so, global.config);
    if (b->person < 0) std::filesystem::create_directories(b->output);
    for (const auto& [person, m] : models) {
      const std::string path =
          b->person >= 0 ? b->output : (std::filesystem::path(b->output) / ("person_" + std::to_string(person) + "." + b->format)).string();
      reid::saveBodyModel(path, m);
      if (!global.quiet)
        std::cout << "person " << person << ": " << m.points.size() << " points (" << toString(m.set) << ") -> " << path << "\n";
    }
    if (!b->view.empty()) writeAnnotatedPng(b->view, reid::renderBodyModel(models.begin()->second, b->size));
  });

  CLI::App* view = model->add_subcommand("view", "write a body model (.pcd / .ply) as a PNG: front, left side and back");
  struct ViewArgs {
    std::string model, output;
    int size = 400;
  };
  auto v = std::make_shared<ViewArgs>();
  view->add_option("model", v->model, "the body model file (reid model build)")->required();
  view->add_option("--output", v->output, "the PNG")->required();
  view->add_option("--size", v->size, "pixels per view")->capture_default_str();
  view->callback([&global, v] {
    resolveConfig(global);
    const reid::BodyModel m = reid::loadBodyModel(v->model);
    writeAnnotatedPng(v->output, reid::renderBodyModel(m, v->size));
    if (!global.quiet) std::cout << v->model << ": " << m.points.size() << " points (" << toString(m.set) << ") -> " << v->output << "\n";
  });
}

}  // namespace rgbd_people::cli
