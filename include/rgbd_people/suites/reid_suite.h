// Re-identification benchmarks on the synthetic world (thesis 4.1.9, Table 4.1), shaped like the
// thesis's datasets: biwi-like (BIWI RGBD-ID: 28 people, the still sequence as gallery, the walking
// one as probe, same clothes, Kinect-like skeletons) and ias-like-a / ias-like-b (IAS-Lab RGBD-ID:
// 11 people, NiTE-like skeletons; probe TestingA in other clothes, TestingB in another room under a
// strong brightness change in the same clothes). docs/reid.md, "Benchmarks".
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "rgbd_people/config/fwd.h"
#include "rgbd_people/eval/reid_eval.h"
#include "rgbd_people/reid/signature.h"

namespace rgbd_people::suites {

struct ReidSuiteOptions {
  /// biwi-like | ias-like-a | ias-like-b | biwi-like-longterm-still | biwi-like-longterm-walking
  /// (the long-term ones: suites/reid_longterm_suite.h, pipeline/reid_longterm.h)
  std::string suite = "biwi-like";
  std::uint64_t seed = 1;
  /// Methods to score (ReidOptions::method names); each with the config's `reid` section otherwise.
  std::vector<std::string> methods{"sift"};
  int people = 0;          ///< 0 = the suite's (28 / 11 / 50)
  int frames = 0;          ///< frames per sequence, 0 = the suite's default
  int jobs = 2;            ///< worker threads (rendering and extraction)
  /// Skeletons of the views: "tracker" (the world's Kinect SDK / NiTE-like tracker, as the thesis's
  /// datasets) or "estimated" (the project's own skeletal tracker, pose::SkeletonEstimator with
  /// config.skeleton, on the person's pixels: issue 10).
  std::string skeletons = "tracker";
  /// Draw faces on the heads (sim::Scenario::faces: each person keeps skin and hair across outfits);
  /// the long-term suites turn it on for the face baseline.
  bool faces = false;
  std::function<void(const std::string&)> log;  ///< progress lines; may be empty
  /// Called after each rendered sequence (done, total), from the worker threads one at a time; may
  /// throw to stop the run (the exception is rethrown by runReidSuite / generateReidViews). May be empty.
  std::function<void(std::size_t, std::size_t)> progress;
  void validate() const;   ///< Throws Error("reid suite", ...).
};

/// Names of the suites with a one-line description each.
std::vector<std::pair<std::string, std::string>> reidSuites();

struct ReidMethodResult {
  std::string method;
  eval::ReidScores scores;
  std::size_t gallery_frames = 0, probe_frames = 0;
  double extract_ms = 0;   ///< median time to compute one frame's signature, ms (one thread)
  double match_ms = 0;     ///< median time to rank one probe frame against the gallery, ms
};

struct ReidSuiteResult {
  std::string suite;
  std::uint64_t seed = 1;
  std::size_t gallery_views = 0, probe_views = 0;  ///< usable views generated (before method filters)
  std::vector<ReidMethodResult> methods;
};

/// Generates the suite's sequences from the world and scores every method on them.
ReidSuiteResult runReidSuite(const ReidSuiteOptions& options, const Config& config);

/// Scores one method (what runReidSuite does per method, also used by `reid eval`): a Gallery of
/// `gallery` (options.method = the signatures' method), every probe ranked against it (match_ms:
/// median time of one Gallery::rank), eval::scoreReid over the gallery's subjects. Probes of a
/// subject without a gallery frame are left out (`log` says how many); extract_ms is the median of
/// `extract_ms`. Throws Error("reid suite", ...) when the gallery is empty.
ReidMethodResult scoreSignatures(const ReidOptions& options, const std::vector<reid::Signature>& gallery,
                                 const std::vector<reid::Signature>& probes, std::vector<double> extract_ms,
                                 const std::function<void(const std::string&)>& log = {});

/// The views of a suite, generated: `sink(view, is_gallery)` for every person view (the person's
/// true mask; skeleton = the world's skeletal-tracker-like skeleton). Views that fail usableView()
/// are still passed on (the methods filter). Used by runReidSuite and `reid bench --write`.
/// Sequences are rendered on options.jobs threads; `sink` is called from them one call at a time
/// (serialized), sequences in any order, the frames of a sequence in order; the view owns its images.
/// person = subject id (1..people), sequence = subject * 10 + kind (0 Still, 1 Walking, 2 Training,
/// 3 TestingA, 4 TestingB; the long-term BIWI-like suites: 5 Training, 6 Still and 7 Walking on day two).
/// Suites with fewer probe people than people (biwi-like-longterm-*: 28 of 50) generate gallery
/// sequences only for the others.
void generateReidViews(const ReidSuiteOptions& options, const Config& config,
                       const std::function<void(const reid::PersonView&, bool is_gallery)>& sink);

}  // namespace rgbd_people::suites
