// The long-term methods of `rgbd-people reid bench` and `reid eval` (apps/cmd_reid_longterm.cpp;
// docs/reid-longterm.md, "Benchmarks"): cmd_reid.cpp hands over when every --method is long-term.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "cli.h"
#include "rgbd_people/pipeline/reid_longterm.h"
#include "rgbd_people/suites/reid_longterm_suite.h"
#include "rgbd_people/suites/reid_suite.h"

namespace rgbd_people::cli {

/// Options only the long-term methods read.
struct LongTermArgs {
  int folds = 2;
  int model_frames = 0;
  int refine_best = 0;
  std::string skeleton_classifier = "nn";
  std::string ranking_plot;
};
/// Adds --folds, --model-frames, --refine-best, --skeleton-classifier, --ranking-plot to a subcommand.
void addLongTermOptions(CLI::App& cmd, LongTermArgs& args);

/// True when every method is a long-term one (pcm, pcm-no-warp, skeleton, pcm+skeleton, face, face+skeleton); false
/// when none is; throws Error("--method", ...) for a mix.
bool longTermMethods(const std::vector<std::string>& methods);

struct LongTermOutputs {
  bool json = false;
  std::string cmc_plot, report;
};

/// `reid bench` with long-term methods: the suite (o.suite, seed, people, frames, jobs), printed as
/// Tables 4.2 / 4.4 (or JSON), the plots written.
void runLongTermBench(const suites::ReidSuiteOptions& o, const std::vector<std::string>& methods,
                      const LongTermArgs& args, const LongTermOutputs& out, Global& global);

/// `reid eval` with long-term methods on samples of recorded views.
void runLongTermEval(const std::vector<reid::LongTermSample>& gallery, const std::vector<reid::LongTermSample>& probes,
                     const std::vector<std::string>& methods, const LongTermArgs& args, const LongTermOutputs& out,
                     const std::string& gallery_name, const std::string& probe_name, Global& global);

/// The samples of a recording's person views: (folder, --skeletons, config) -> samples (cmd_reid.cpp).
using RecordingSamples =
    std::function<std::vector<reid::LongTermSample>(const std::string&, const std::string&, const Config&)>;

/// `reid model build` (body models of a suite's or a recording's people, as PCD / PLY, thesis 4.2.3)
/// and `reid model view` (a model as a PNG: front, side and back).
void addReidModel(CLI::App& reid, Global& global, RecordingSamples recording_samples);

}  // namespace rgbd_people::cli
