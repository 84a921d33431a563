// The top-view trajectory plot (thesis Fig. 3.21 / 3.25 style).
#pragma once

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "rgbd_people/viz/options.h"
#include "rgbd_people/core/track.h"

namespace rgbd_people {

/// Renders the world-frame trajectories of the tracks, seen from above (x to the right, y up), on
/// a white background with a metric grid and axes labelled in metres. Each track id is one
/// polyline in colorForId(id) with a hollow circle at its start and its id at its end; the
/// optional robot path (world x, y) is drawn in black. Tracks in state Deleted and non-finite
/// positions are left out. The scale is OutputOptions::topview_pixels_per_metre (reduced when the
/// plot would exceed 4000 px per side) and OutputOptions::topview_margin metres are kept around
/// the data (at least a 2 m x 2 m area is shown).
cv::Mat renderTopView(const std::vector<TrackFrame>& tracks, const std::vector<Eigen::Vector2d>& robot_path = {},
                      const OutputOptions& options = OutputOptions());

/// renderTopView() written as a PNG at `path` through AtomicFile. Throws Error(path, ...).
void plotTopView(const std::string& path, const std::vector<TrackFrame>& tracks,
                 const std::vector<Eigen::Vector2d>& robot_path = {}, const OutputOptions& options = OutputOptions());

}  // namespace rgbd_people
