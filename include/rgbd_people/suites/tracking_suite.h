// The tracking benchmark on the synthetic world (`rgbd-people eval tracking --suite ktp-like`): the
// five KTP situations x four robot motions (thesis 3.9.3, Appendix B.1.2), detection + tracking,
// CLEAR MOT and identity metrics in 2D and 3D, the thesis's ablations and parameter sweeps
// (Tables 3.3-3.7, Fig. 3.17-3.19) and the multi-sensor stress test (thesis 3.9.4: 32 % of a
// 3 x 30 Hz stream processed). docs/tracking-benchmark.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "rgbd_people/config/fwd.h"
#include "rgbd_people/eval/hota.h"
#include "rgbd_people/eval/mot_eval.h"
#include "rgbd_people/reid/track_linker.h"
#include "rgbd_people/sim/scenario.h"

namespace rgbd_people::suites {

struct TrackingSuiteOptions {
  std::string suite = "ktp-like";
  std::uint64_t seed = 1;
  /// Frames per video (0: each scenario's whole duration at 30 Hz).
  std::size_t frames = 0;
  /// "none": the full method only; "tracker": also every variant that changes only the tracker
  /// (replayed on the same detections: appearance modes, colour spaces, weights, selectors,
  /// initialisation confidence, velocity term); "all": also the detector variants (no
  /// sub-clustering, voxel sizes), which detect every video again.
  std::string ablations = "tracker";
  bool stress = true;     ///< run the multi-sensor stress test
  /// Also run the full method with re-identification of new tracks against lost ones (variant
  /// "re-identification (<reid.method>)", group "reid": the full tracker's output through a
  /// reid::TrackLinker with config.reid / config.reid_track). Each detection's signature comes from
  /// the truth person nearest to it (mask and simulated skeletal-tracker skeleton), computed once
  /// while detecting. docs/tracking.md, "Re-identification in tracking".
  bool reid = false;
  int jobs = 2;           ///< videos simulated and detected in parallel
  double min_visible = 0.5;  ///< ground-truth people less visible than this are "don't care"
  /// Progress messages (one line each); may be empty.
  std::function<void(const std::string&)> log;
  void validate() const;  ///< Throws Error("tracking suite", ...).
};

/// One video of a suite.
struct SuiteVideo {
  std::string scenario;   ///< built-in scenario name, e.g. "ktp-group-rotation"
  std::string situation;  ///< "back-and-forth", "random-walk", "side-by-side", "running", "group"
  std::string motion;     ///< "still", "translation", "rotation", "arc"
};
/// The videos of a suite ("ktp-like": 20). Throws Error for an unknown suite.
std::vector<SuiteVideo> suiteVideos(const std::string& suite);

struct SequenceScore {
  SuiteVideo video;
  std::size_t frames = 0;
  eval::MotMetrics d2, d3;
  eval::HotaMetrics h2, h3;  ///< HOTA, 2D (IoU similarity) and 3D (1 - distance / 0.3 m)
};

/// One method variant over the whole suite.
struct VariantScore {
  std::string group;  ///< "full", "appearance", "color space", "detector", "weights", ...
  std::string name;   ///< e.g. "no sub-clustering", "appearance_weight=100"
  std::string key;    ///< parameter of a sweep (empty otherwise), e.g. "tracker.appearance_weight"
  double value = 0;   ///< its value
  std::vector<SequenceScore> videos;
  eval::MotMetrics d2, d3;  ///< overall (py-motmetrics' overall: summed counts)
  eval::HotaMetrics h2, h3; ///< overall HOTA (TrackEval's combination of the videos)
  bool reid = false;                ///< output passed through the track linker
  reid::TrackLinkerStats linker;    ///< its counts summed over the videos (reid variants)
};

/// 3D MOTP by distance from the sensor (thesis Fig. 3.17) for the full method.
struct RangeBin {
  double from = 0, to = 0;          ///< metres
  std::size_t instances = 0;        ///< required ground-truth instances in the range
  std::size_t matched = 0;          ///< of those, matched in the 3D evaluation
  double motp = 0;                  ///< mean ground-plane error of the matches, m
};

/// The multi-sensor stress test.
struct StressResult {
  std::string scenario;
  int sensors = 3;
  double keep_fraction = 0.32;     ///< fraction of the 3 x 30 Hz frames processed
  std::size_t frames_offered = 0, frames_processed = 0;
  eval::MotMetrics d2;             ///< on the processed images (thesis: MOTA "computed for those images")
};

struct TrackingSuiteResult {
  std::string suite;
  std::uint64_t seed = 1;
  std::size_t frames = 0;                ///< frames over all videos
  std::vector<VariantScore> variants;    ///< variants[0] is the full method
  std::vector<RangeBin> ranges;
  std::optional<StressResult> stress;
  double detect_ms = 0, track_ms = 0;    ///< medians per frame of the full method
  double signature_ms = 0;               ///< median signature time per detection (reid runs)
  std::size_t signatures = 0;            ///< usable signatures computed (reid runs)
  std::size_t signature_misses = 0;      ///< detections (above threshold) without a usable view
  double seconds = 0;                    ///< wall time of the run
  const VariantScore& full() const { return variants.front(); }
};

/// Runs the suite with `config` as the full method. Deterministic for a seed.
TrackingSuiteResult runTrackingSuite(const Config& config, const TrackingSuiteOptions& options);

/// Scenario `name` seen by static camera `camera` (0, 1, 2) of three calibrated cameras around the
/// lab looking at its middle (thesis 3.9.4's three Kinects; the RGB-D People set-up of Fig. 3.20):
/// the stress test's and the ROS tests' multi-camera scene. Throws Error for another camera number.
sim::Scenario staticCameraScenario(const std::string& name, int camera, std::uint64_t seed);

/// The CLEAR MOT frame of one fused tracker update (the stress test's and the ROS tests' evaluation):
/// the truth of the sensor frame that was fused (people less visible than `min_visible` are don't
/// care) against the validated and occluded tracks drawn as personBox boxes in that sensor's image
/// (camera pose `world_from_camera`, colour intrinsics `K`); `seq` numbers the frame.
eval::MotFrame fusedMotFrame(const FrameTruth& truth, const Pose& world_from_camera, const Intrinsics& K,
                             const TrackFrame& tracks, std::int64_t seq, double min_visible);

/// The report as Markdown: tables shaped like thesis Tables 3.3-3.7, sweeps, ranges, stress test.
std::string trackingReportMarkdown(const TrackingSuiteResult& result);
/// Writes report.md, the PNG plots (sweeps as Fig. 3.18, MOTP by range as Fig. 3.17) and
/// per-video CSV into `dir` (created). Throws Error(dir, ...).
void writeTrackingReport(const std::string& dir, const TrackingSuiteResult& result);

}  // namespace rgbd_people::suites
