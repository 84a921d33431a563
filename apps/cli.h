// Shared pieces of the rgbd-people command-line tool (thin: parsing, wiring, messages).
#pragma once

#include <CLI/CLI.hpp>

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "rgbd_people/config/config.h"
#include "rgbd_people/core/statistics.h"
#include "rgbd_people/io/frame_source.h"
#include "rgbd_people/track/tracker.h"

#include <opencv2/core/mat.hpp>

namespace rgbd_people::cli {

/// Options every subcommand shares.
struct Global {
  bool quiet = false;
  bool verbose = false;
  std::string config_file;
  std::vector<std::string> overrides;  ///< --set section.key=value
  Config config;                       ///< defaults, then the config file, then --set
};

/// Loads --config and applies --set onto global.config (throws Error on bad values).
void resolveConfig(Global& global);

/// Reader flags (--intrinsics, --intrinsics-file, --associations, --rotate90, --topics) added to a subcommand.
struct SourceFlags {
  std::string intrinsics;  ///< "fx,fy,cx,cy" or "fx,fy,cx,cy,width,height"
  std::string intrinsics_file;
  std::string associations;
  bool rotate90 = false;
  std::string topics;      ///< ROS bags: "depth=/a,color=/b,..." over the ros section (applyBagTopics)
  void add(CLI::App& app);
  SourceOptions options(const Global& global) const;
};

/// Applies `--topics depth=/a,color=/b,camera_info=/c,points=/d,odometry=/e,truth=/f` (any subset, an
/// empty value clears a topic, e.g. "color=" for depth-only bags) onto the ros section's bag_*_topic
/// values (docs/ros-bags.md). Throws Error("--topics ...") for an unknown key or a missing '='.
void applyBagTopics(const std::string& spec, RosOptions& ros);

/// Thrown by Progress::update() after SIGINT/SIGTERM: long loops stop there, and the outputs
/// they were writing (AtomicFile, RecordingWriter) are discarded by their destructors, so an
/// interrupted run leaves neither a half-written result nor temporary files.
struct Interrupted {};
/// Installs the SIGINT/SIGTERM handlers that Progress::update() checks.
void installInterruptHandlers();
/// Throws Interrupted when SIGINT/SIGTERM arrived (for long loops without a progress bar).
void throwIfInterrupted();

/// A progress bar on stderr, drawn only when stderr is a terminal and --quiet is off. `update()`
/// also checks for an interrupt (see Interrupted).
class Progress {
 public:
  Progress(std::string label, std::size_t total, bool enabled);
  ~Progress();
  void update(std::size_t done);

 private:
  std::string label_;
  std::size_t total_;
  bool enabled_;
  std::size_t last_percent_ = 101;
};

/// What `rgbd-people track` (and the demo) run: detection + tracking of one input with its outputs
/// (apps/cmd_track.cpp). Empty paths are not written.
struct TrackRunArgs {
  std::string input, output, mot, video, topview, detections, annotated;
  SourceOptions source_options;
  std::size_t max_frames = static_cast<std::size_t>(-1);
  bool print = false;  ///< no --output: print the JSON Lines on standard output
  bool skeletons = false;  ///< estimate a skeleton per track (--skeletons; docs/skeleton.md "In tracking")
};
struct TrackRunSummary {
  std::size_t frames = 0, detections = 0, tracks = 0, busiest = 0;
  double median_detect_ms = 0, median_track_ms = 0;
  double median_skeleton_ms = 0;  ///< per frame, all tracks (skeletons on)
  std::size_t skeletons = 0;      ///< skeletons estimated over the run
  track::TrackerStats stats;
  cv::Mat annotated;  ///< the annotated frame with the most tracks (when args.annotated and video are set)
};
TrackRunSummary runTracking(const TrackRunArgs& args, const Config& config, bool quiet);

/// Depth (and points) at a lower resolution, colour unchanged (what `bench detect --depth` and
/// `bench track --depth` do: the IAS-Lab QQVGA depth with VGA colour for the HOG).
Frame withDepthScale(const Frame& frame, double scale);

/// What annotated outputs are drawn on: a copy of the colour image, else the depth as grey
/// (0-8 m), BGR.
cv::Mat annotationCanvas(const Frame& frame);

// Subcommand registration (each in its own file).
void addInfo(CLI::App& app, Global& global);
void addConfig(CLI::App& app, Global& global);
void addConvert(CLI::App& app, Global& global);
void addDemo(CLI::App& app, Global& global);
void addSimulate(CLI::App& app, Global& global);
void addDetect(CLI::App& app, Global& global);
void addBench(CLI::App& app, Global& global);
void addEval(CLI::App& app, Global& global);
void addTrack(CLI::App& app, Global& global);
/// `reid` and its subcommands (apps/cmd_reid.cpp).
void addReid(CLI::App& app, Global& global);
/// The subcommand group `name` of `app` (e.g. "skeleton", "action"), created with `description` and
/// one required subcommand on first use, so that files adding subcommands to it register in any order.
CLI::App& commandGroup(CLI::App& app, const std::string& name, const std::string& description);
/// The "action" group's `action eval` (apps/cmd_action.cpp).
void addAction(CLI::App& app, Global& global);
/// `action recognize` and `action detect-eval` (apps/cmd_action_recognize.cpp): online action detection;
/// added to the "action" group, which it creates when absent.
void addActionRecognize(CLI::App& app, Global& global);
/// `action bench` (apps/cmd_action_bench.cpp): the synthetic IAS-Lab Action-like suite; creates the
/// "action" group when absent.
void addActionBench(CLI::App& app, Global& global);
/// The "skeleton" group (apps/cmd_skeleton.cpp: skeleton train, eval, bench; docs/skeleton.md).
void addSkeleton(CLI::App& app, Global& global);
/// `skeleton draw` (apps/cmd_skeleton_draw.cpp): added to the "skeleton" group, which it creates when
/// absent (call it after addSkeleton, which creates the group with its other subcommands).
void addSkeletonDraw(CLI::App& app, Global& global);
/// `eval mot` (apps/cmd_eval_mot.cpp), registered by addEval on its `eval` subcommand.
void addEvalMot(CLI::App& eval, Global& global);
/// `eval tracking` (apps/cmd_eval_tracking.cpp), registered by addEval.
void addEvalTracking(CLI::App& eval, Global& global);
/// `bench track` (apps/cmd_bench_track.cpp), registered by addBench on its `bench` subcommand.
void addBenchTrack(CLI::App& bench, Global& global);

}  // namespace rgbd_people::cli
