// Shared pieces of the rgbd-people command-line tool (thin: parsing, wiring, messages).
#pragma once

#include <CLI/CLI.hpp>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "rgbd_people/config/fwd.h"
#include "rgbd_people/core/atomic_file.h"
#include "rgbd_people/core/statistics.h"
#include "rgbd_people/io/frame_source.h"

#include <opencv2/core/mat.hpp>

namespace rgbd_people {
struct RosOptions;  // io/options.h
}  // namespace rgbd_people

namespace rgbd_people::cli {

/// Options every subcommand shares.
struct Global {
  /// `config` is the configuration the commands read (main() owns it): defaults, then the config
  /// file, then --set (resolveConfig). A reference, so that this header needs no room's options: a
  /// command that reads a section includes rgbd_people/config/config.h.
  explicit Global(Config& c) : config(c) {}
  bool quiet = false;
  bool verbose = false;
  std::string config_file;
  std::vector<std::string> overrides;  ///< --set section.key=value
  Config& config;
};

/// Loads --config and applies --set onto global.config (throws Error on bad values).
void resolveConfig(Global& global);

/// Input flags of every command that reads frames (docs/cli.md, "Input"): --intrinsics,
/// --intrinsics-file, --associations, --rotate90, --topics, --max-frames.
struct SourceFlags {
  std::string intrinsics;  ///< "fx,fy,cx,cy" or "fx,fy,cx,cy,width,height"
  std::string intrinsics_file;
  std::string associations;
  bool rotate90 = false;
  std::string topics;      ///< ROS bags: "depth=/a,color=/b,..." over the ros section (applyBagTopics)
  std::size_t max_frames = 0;  ///< --max-frames; 0: all
  /// Adds the flags; `max_frames` false leaves --max-frames out (commands with their own count).
  void add(CLI::App& app, bool max_frames = true);
  SourceOptions options(const Global& global) const;
  /// The frame limit: --max-frames, or no limit when it is 0.
  std::size_t frameLimit() const { return max_frames == 0 ? static_cast<std::size_t>(-1) : max_frames; }
};

/// Detector and ground flags of every command that detects people (docs/cli.md, "Detection"):
/// --ground a,b,c,d, --camera-height H, --camera-pitch DEG, --camera-roll DEG, --svm FILE,
/// --min-confidence T. `apply` writes them into the config's ground and detector sections.
struct DetectorFlags {
  std::string ground;  ///< fixed plane a,b,c,d (ground.mode fixed)
  std::string svm;     ///< PCL's SVM file (detector.classifier pcl)
  // NaN: not given (the config's value stays).
  double camera_height = kNotGiven, camera_pitch = kNotGiven, camera_roll = kNotGiven;
  double min_confidence = kNotGiven;
  void add(CLI::App& app);
  /// Throws Error("--ground ...") / Error("--camera-height ...") for bad values.
  void apply(Config& config) const;
  static constexpr double kNotGiven = std::numeric_limits<double>::quiet_NaN();
};

/// Applies `--topics depth=/a,color=/b,camera_info=/c,points=/d,odometry=/e,imu=/g,truth=/f` (any subset, an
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
  /// A warning line (spdlog) that does not land inside the bar: the bar's line is cleared first and
  /// redrawn at the next update.
  void warn(const std::string& message);
  /// Ends the bar's line, so that a summary printed next starts on its own line; idempotent.
  void finish();

 private:
  std::string label_;
  std::size_t total_;
  bool enabled_;
  std::size_t last_percent_ = 101;
};

/// An --images folder of annotated frames (<index, 6 digits>.png), written whole or not at all
/// (AtomicFolder, marker ".rgbd-people-images"): a re-run replaces it; a folder this tool did not
/// write is refused unless `force`.
class ImageFolder {
 public:
  ImageFolder(const std::string& folder, bool force);
  /// Writes frame `index`'s picture (writeAnnotatedPng).
  void write(std::int64_t index, const cv::Mat& image);
  /// Path of a further file in the folder (written before commit()).
  std::string file(const std::string& name) const;
  void commit();

 private:
  std::unique_ptr<AtomicFolder> folder_;
};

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
