// Long-term re-identification benchmarks on the synthetic world (thesis 4.2.7, Tables 4.2 and 4.4,
// Figs. 4.17-4.19): people recorded on another "day" in other clothes, or in another room, matched by
// body shape (Point Cloud Matching of models in the standard pose), skeleton lengths and their
// combination. The views come from the re-identification suites (suites/reid_suite.h):
// biwi-like-longterm-still / -walking (50 people, Training vs Still / Walking of 28 of them on day
// two, Kinect 20-joint skeletons) and ias-like-a / ias-like-b (11 people, NiTE 15-joint skeletons).
// docs/reid-longterm.md, "Benchmarks".
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "rgbd_people/config/fwd.h"
#include "rgbd_people/pipeline/reid_longterm.h"
#include "rgbd_people/eval/reid_eval.h"
#include "rgbd_people/reid/longterm.h"
#include "rgbd_people/reid/signature.h"

namespace rgbd_people::suites {

using reid::LongTermMethodResult;
using reid::LongTermResult;
using reid::LongTermSample;
using reid::LongTermScoreOptions;

struct LongTermSuiteOptions {
  /// biwi-like-longterm-still | biwi-like-longterm-walking | ias-like-a | ias-like-b
  std::string suite = "biwi-like-longterm-walking";
  std::uint64_t seed = 1;
  int people = 0;   ///< 0 = the suite's (50 / 11)
  int frames = 0;   ///< frames per sequence, 0 = the suite's (60)
  LongTermScoreOptions score;
  std::function<void(std::size_t, std::size_t)> progress;  ///< after each rendered sequence; may throw
};

/// Names of the long-term suites with a description each.
std::vector<std::pair<std::string, std::string>> longTermSuites();

struct LongTermSuiteResult {
  std::string suite;
  std::uint64_t seed = 1;
  LongTermResult result;
};

/// The suite's views (suites::generateReidViews, faces drawn) as samples (longTermSample, clouds
/// voxel-gridded at half reid_longterm.model_voxel_m, faces searched with config.reid_face), appended
/// to `gallery` and `probes`. Throws Error("reid longterm", ...) for an unknown suite or invalid
/// options, and the FaceFinder's error for a missing cascade file.
void generateLongTermSamples(const LongTermSuiteOptions& options, const Config& config,
                             std::vector<LongTermSample>& gallery, std::vector<LongTermSample>& probes);

/// Generates the suite's views (generateLongTermSamples) and scores them (scoreLongTerm).
LongTermSuiteResult runLongTermSuite(const LongTermSuiteOptions& options, const Config& config);

/// Fig. 4.18: the mean rank of each probe subject per method (test set), as a PNG.
void writeMeanRankPlot(const std::string& path, const std::vector<LongTermMethodResult>& methods,
                       const std::string& title);

}  // namespace rgbd_people::suites
