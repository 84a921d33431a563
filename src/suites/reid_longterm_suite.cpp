// Long-term re-identification benchmarks (thesis 4.2.7; docs/reid-longterm.md, "Benchmarks"): the
// views of the re-identification suites reduced to clouds + skeletons, frames selected per
// sequence, body models of the gallery in the standard pose, every probe frame matched against all
// of them and classified by its skeleton lengths.
#include "rgbd_people/config/config.h"
#include "rgbd_people/suites/reid_longterm_suite.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <set>

#include "plot.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/suites/reid_suite.h"
#include "rgbd_people/core/parallel.h"
#include "rgbd_people/core/statistics.h"

namespace rgbd_people::suites {

namespace {
void require(bool ok, const std::string& problem) {
  if (!ok) throw Error("reid longterm", problem);
}
}  // namespace

std::vector<std::pair<std::string, std::string>> longTermSuites() {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& [name, d] : reidSuites()) {
    if (name == "biwi-like") continue;  // same clothes: a short-term suite
    out.emplace_back(name, d);
  }
  return out;
}

void generateLongTermSamples(const LongTermSuiteOptions& options, const Config& config,
                             std::vector<LongTermSample>& gallery, std::vector<LongTermSample>& probes) {
  options.score.validate();
  bool known = false;
  std::string list;
  for (const auto& [name, d] : longTermSuites()) {
    known = known || name == options.suite;
    list += (list.empty() ? "" : ", ") + name;
  }
  require(known, "unknown long-term suite '" + options.suite + "' (suites: " + list + ")");
  ReidSuiteOptions ro;
  ro.suite = options.suite;
  ro.seed = options.seed;
  ro.people = options.people;
  ro.frames = options.frames;
  ro.jobs = options.score.jobs;
  ro.log = options.score.log;
  ro.progress = options.progress;
  ro.faces = true;
  reid::FaceFinder finder(config.reid_face);  // the sink is called one view at a time
  // Clouds at half the model voxel: fine enough for the 1 cm models, 4-8x fewer points to keep.
  const double voxel = config.reid_longterm.model_voxel_m > 0 ? 0.5 * config.reid_longterm.model_voxel_m : 0.005;
  generateReidViews(ro, config, [&](const reid::PersonView& v, bool is_gallery) {
    (is_gallery ? gallery : probes).push_back(longTermSample(v, voxel, &finder));
  });
}

LongTermSuiteResult runLongTermSuite(const LongTermSuiteOptions& options, const Config& config) {
  std::vector<LongTermSample> gallery, probes;
  generateLongTermSamples(options, config, gallery, probes);
  LongTermSuiteResult r;
  r.suite = options.suite;
  r.seed = options.seed;
  r.result = scoreLongTerm(gallery, probes, options.score, config);
  return r;
}

void writeMeanRankPlot(const std::string& path, const std::vector<LongTermMethodResult>& methods,
                       const std::string& title) {
  std::vector<Series> series;
  for (const LongTermMethodResult& m : methods) {
    Series s;
    s.label = m.method;
    for (const auto& [subject, rank] : m.test.mean_rank_per_subject) {
      s.x.push_back(subject);
      s.y.push_back(rank);
    }
    series.push_back(std::move(s));
  }
  plotLines(path, title, "subject", "mean rank of the true subject (1 = best)", series, "", 1000, 500);
}

}  // namespace rgbd_people::suites
