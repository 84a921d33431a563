// The whole configuration: one section per component, each the options struct of its room
// (<room>/options.h), with loading (YAML files, --set), dumping (`config dump`, docs/parameters.md)
// and one validation of every value. Only the top-level users include this header: the pipelines,
// suites, the CLI, the ROS adapters and tests; a component takes its own options struct.
#pragma once

#include <string>
#include <vector>

#include "rgbd_people/action/options.h"
#include "rgbd_people/detect/options.h"
#include "rgbd_people/io/options.h"
#include "rgbd_people/pose/options.h"
#include "rgbd_people/reid/longterm_options.h"
#include "rgbd_people/reid/options.h"
#include "rgbd_people/sim/options.h"
#include "rgbd_people/track/options.h"
#include "rgbd_people/viz/options.h"

namespace rgbd_people {

/// The whole configuration: one section per component. Later components add their section here.
struct Config {
  IoOptions io;
  OutputOptions output;
  SensorOptions sensor;
  SimSkeletonOptions sim_skeleton;
  GroundOptions ground;
  DetectorOptions detector;
  ColorClassifierOptions color_classifier;
  TrackerOptions tracker;
  ReidOptions reid;
  ReidTrackOptions reid_track;
  LongTermReidOptions reid_longterm;
  FrameSelectionOptions reid_frames;
  FaceOptions reid_face;
  SkeletonOptions skeleton;
  SkeletonTrainOptions skeleton_train;
  ActionOptions action;
  RosOptions ros;

  template <class V>
  void visit(V& v) {
    v.section("io", io);
    v.section("output", output);
    v.section("sensor", sensor);
    v.section("sim_skeleton", sim_skeleton);
    v.section("ground", ground);
    v.section("detector", detector);
    v.section("color_classifier", color_classifier);
    v.section("tracker", tracker);
    v.section("reid", reid);
    v.section("reid_track", reid_track);
    v.section("reid_longterm", reid_longterm);
    v.section("reid_frames", reid_frames);
    v.section("reid_face", reid_face);
    v.section("skeleton", skeleton);
    v.section("skeleton_train", skeleton_train);
    v.section("action", action);
    v.section("ros", ros);
  }
};

/// One row of the parameter table.
struct ParameterInfo {
  std::string key;          ///< dotted key, e.g. "io.depth_scale"
  std::string type;         ///< "double", "int", "bool", "string"
  std::string default_value;///< the default, as YAML text
  std::string unit;         ///< unit or "-"
  std::string description;  ///< one line
  std::string source;       ///< thesis section / table or other origin
};

/// Every parameter of `Config` with its current value (defaults for a default-constructed Config).
std::vector<ParameterInfo> listParameters(const Config& config = Config());

/// Loads a YAML config file over `config`: keys absent from the file keep their value. Unknown keys,
/// wrong types and non-finite numbers throw Error naming the file and the key.
void loadConfigFile(const std::string& path, Config& config);
/// The same from YAML text; `source` names it in errors.
void loadConfigText(const std::string& yaml, const std::string& source, Config& config);
/// Sets one parameter from "section.key=value" text (command-line overrides).
void setParameter(Config& config, const std::string& assignment);
/// Sets parameter `key` ("section.key") from its text form: what the ROS parameter server gives.
/// Throws Error("<section>", "<key>: <problem> (got '<text>')") for a value its type does not take,
/// Error(key, "unknown parameter ...") for an unknown key; `config` is unchanged then.
void setParameter(Config& config, const std::string& key, const std::string& text);

/// The configuration as YAML (every key, with its description as a comment).
std::string dumpConfigYaml(const Config& config);
/// The parameter table as Markdown (the body of docs/parameters.md).
std::string parametersMarkdown();

/// Every value out of its allowed range, one line each "<section>.<key>: <problem and allowed range>"
/// (each section's validate(), all sections checked); empty when the configuration is valid.
std::vector<std::string> configProblems(const Config& config);
/// Throws Error("config", "<section>.<key>: ...") for the first value configProblems reports.
void validate(const Config& config);

}  // namespace rgbd_people
