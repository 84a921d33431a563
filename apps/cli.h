// Shared pieces of the rgbd-people command-line tool (thin: parsing, wiring, messages).
#pragma once

#include <CLI/CLI.hpp>

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "rgbd_people/core/parameters.h"
#include "rgbd_people/io/frame_source.h"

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

/// Reader flags (--intrinsics, --intrinsics-file, --associations, --rotate90) added to a subcommand.
struct SourceFlags {
  std::string intrinsics;  ///< "fx,fy,cx,cy" or "fx,fy,cx,cy,width,height"
  std::string intrinsics_file;
  std::string associations;
  bool rotate90 = false;
  void add(CLI::App& app);
  SourceOptions options(const Global& global) const;
};

/// Thrown by Progress::update() after SIGINT/SIGTERM: long loops stop there, and the outputs
/// they were writing (AtomicFile, RecordingWriter) are discarded by their destructors, so an
/// interrupted run leaves neither a half-written result nor temporary files.
struct Interrupted {};
/// Installs the SIGINT/SIGTERM handlers that Progress::update() checks.
void installInterruptHandlers();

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

// Subcommand registration (each in its own file).
void addInfo(CLI::App& app, Global& global);
void addConfig(CLI::App& app, Global& global);
void addConvert(CLI::App& app, Global& global);
void addDemo(CLI::App& app, Global& global);
void addSimulate(CLI::App& app, Global& global);
void addDetect(CLI::App& app, Global& global);
void addBench(CLI::App& app, Global& global);
void addEval(CLI::App& app, Global& global);
/// `eval mot` (apps/cmd_eval_mot.cpp), registered by addEval on its `eval` subcommand.
void addEvalMot(CLI::App& eval, Global& global);

}  // namespace rgbd_people::cli
