// The parameter table: every tunable default of the project, each defined exactly once.
//
// Each component has one plain options struct whose members carry their defaults in their
// initialisers, next to a comment naming the thesis section or table they come from. The struct
// lists its members once more in a `visit()` template, with a dotted key, a one-line description
// and the source; that single list drives YAML loading, `rgbd-people config dump` and the table in
// docs/parameters.md (a test checks the document against the code).
//
// Usage: `template <class V> void visit(V& v) { v("voxel_size", voxel_size, "m", "why", "Table 3.8"); }`
#pragma once

#include <string>
#include <vector>

namespace rgbd_people {

/// Defaults of the I/O layer (readers and writers). Members in the order of docs/parameters.md.
struct IoOptions {
  // Kinect v1 factory intrinsics at VGA (thesis 2.4.1; PCL's people test uses the same values).
  double kinect_fx = 525.0;
  double kinect_fy = 525.0;
  double kinect_cx = 319.5;
  double kinect_cy = 239.5;
  int kinect_width = 640;
  int kinect_height = 480;
  /// Metres per unit of a 16-bit depth image (OpenNI / TUM-style millimetre PNG or TIFF).
  double depth_scale = 0.001;
  /// Nominal frame period of a sequence with no time stamps (Kinect v1 runs at 30 Hz, thesis 2.4.1).
  double default_frame_period = 1.0 / 30.0;
  /// Kinect v1 raw 11-bit disparity to depth: z = 1 / (a * raw + b) (Freiburg RGB-D People dataset,
  /// thesis Table 3.9 data; see ../shared/data/freiburg-rgbd-people/SOURCE.md).
  double disparity_a = -0.0030711016;
  double disparity_b = 3.3309495161;
  /// Raw disparity value that marks a missing measurement (Kinect v1: 2047).
  int disparity_invalid = 2047;

  template <class V>
  void visit(V& v) {
    v("kinect_fx", kinect_fx, "px", "default focal length x for sources without intrinsics", "thesis 2.4.1, Kinect v1");
    v("kinect_fy", kinect_fy, "px", "default focal length y", "thesis 2.4.1, Kinect v1");
    v("kinect_cx", kinect_cx, "px", "default principal point x", "Kinect v1 (PCL people test)");
    v("kinect_cy", kinect_cy, "px", "default principal point y", "Kinect v1 (PCL people test)");
    v("kinect_width", kinect_width, "px", "default image width", "thesis 2.4.1 (640x480)");
    v("kinect_height", kinect_height, "px", "default image height", "thesis 2.4.1 (640x480)");
    v("depth_scale", depth_scale, "m/unit", "metres per unit of 16-bit depth images", "OpenNI / TUM RGB-D convention (mm)");
    v("default_frame_period", default_frame_period, "s", "frame period assumed when a source has no time stamps", "thesis 2.4.1 (30 Hz)");
    v("disparity_a", disparity_a, "1/(m*unit)", "Kinect v1 disparity to depth z = 1/(a*raw+b): a", "Freiburg RGB-D People (thesis Table 3.9 data)");
    v("disparity_b", disparity_b, "1/m", "Kinect v1 disparity to depth: b", "Freiburg RGB-D People (thesis Table 3.9 data)");
    v("disparity_invalid", disparity_invalid, "raw", "raw disparity value meaning no measurement", "Kinect v1 (2047)");
  }
};

/// Defaults of the writers and drawings.
struct OutputOptions {
  /// Frames per second of written MP4 videos when the source has no time stamps (thesis 2.4.1: 30 Hz).
  double video_fps = 30.0;
  /// Pixels per metre of the top-view trajectory plot (thesis Fig. 3.21 style).
  double topview_pixels_per_metre = 80.0;
  /// Margin around the plotted trajectories, metres.
  double topview_margin = 1.0;

  template <class V>
  void visit(V& v) {
    v("video_fps", video_fps, "Hz", "frame rate of written videos when stamps are missing", "thesis 2.4.1 (30 Hz)");
    v("topview_pixels_per_metre", topview_pixels_per_metre, "px/m", "scale of the top-view trajectory plot", "project choice (thesis Fig. 3.21)");
    v("topview_margin", topview_margin, "m", "margin around the plotted trajectories", "project choice");
  }
};

/// The whole configuration: one section per component. Later components add their section here.
struct Config {
  IoOptions io;
  OutputOptions output;

  template <class V>
  void visit(V& v) {
    v.section("io", io);
    v.section("output", output);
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

/// The configuration as YAML (every key, with its description as a comment).
std::string dumpConfigYaml(const Config& config);
/// The parameter table as Markdown (the body of docs/parameters.md).
std::string parametersMarkdown();

}  // namespace rgbd_people
