// `rgbd-people track` and the demo: one input detected and tracked with its outputs (apps/cmd_track.cpp).
#pragma once

#include <cstddef>
#include <string>

#include <opencv2/core/mat.hpp>

#include "cli.h"
#include "rgbd_people/io/options.h"
#include "rgbd_people/track/tracker.h"

namespace rgbd_people::cli {

/// What `rgbd-people track` (and the demo) run: detection + tracking of one input with its outputs
/// (apps/cmd_track.cpp). Empty paths are not written.
struct TrackRunArgs {
  std::string input, output, mot, video, topview, detections, annotated;
  std::string images;   ///< folder of annotated frames (ImageFolder)
  bool force = false;   ///< --force: replace an --images folder this tool did not write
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
  std::size_t depth_only = 0;  ///< frames classified on depth only
  std::string ground;          ///< detect::GroundReport::summary()
  std::string empty_hint;      ///< DetectionReport::emptyHint(): why nobody was detected, else empty
  cv::Mat annotated;  ///< the annotated frame with the most tracks (when args.annotated and video are set)
};
TrackRunSummary runTracking(const TrackRunArgs& args, const Config& config, bool quiet);

}  // namespace rgbd_people::cli
