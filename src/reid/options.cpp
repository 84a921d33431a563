// Validation of the re-identification options (reid/options.h, sections reid and reid_track).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "rgbd_people/core/error.h"
#include "rgbd_people/reid/options.h"

namespace rgbd_people {
namespace {

void require(bool ok, const char* section, const std::string& key, const std::string& problem) {
  if (!ok) throw Error(section, key + ": " + problem);
}
bool finite(double x) { return std::isfinite(x); }

// Every method name the project knows (a build without PCL lacks the 3D ones: makeExtractor says so).
const std::vector<std::string>& knownMethods() {
  static const std::vector<std::string> names{"sift",   "opponent-sift", "surf",   "orb",  "brisk", "akaze", "brief",
                                              "freak",  "pfh",    "pfhrgb", "fpfh", "shot", "shotrgb",
                                              "global-hist", "local-hist", "sift-keypoints"};
  return names;
}

}  // namespace

void ReidOptions::validate() const {
  const auto& names = knownMethods();
  if (std::find(names.begin(), names.end(), method) == names.end()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : " ") + n;
    throw Error("reid", "method: unknown method '" + method + "' (one of: " + list + ")");
  }
  require(finite(radius_m) && radius_m > 0, "reid", "radius_m", "must be > 0");
  require(finite(radius_3d_m) && radius_3d_m > 0, "reid", "radius_3d_m", "must be > 0");
  require(enumName(radius_depth)[0] != '?', "reid", "radius_depth", "must be root or joint");
  require(enumName(matching)[0] != '?', "reid", "matching", "must be tj or aj");
  require(enumName(sides)[0] != '?', "reid", "sides", "must be viewer or skeleton");
  require(min_tracked_joints >= 0 && min_tracked_joints <= 20, "reid", "min_tracked_joints", "must be in [0, 20]");
  require(finite(max_range) && max_range > 0, "reid", "max_range", "must be > 0");
  require(border_margin >= 0, "reid", "border_margin", "must be >= 0");
  require(enumName(search)[0] != '?', "reid", "search", "must be auto, brute or index");
  require(knn_min_gallery >= 1, "reid", "knn_min_gallery", "must be >= 1");
  require(hist_bins >= 2 && hist_bins <= 64, "reid", "hist_bins", "must be in [2, 64]");
  require(finite(keypoint_ratio) && keypoint_ratio > 0 && keypoint_ratio <= 1, "reid", "keypoint_ratio",
          "must be in (0, 1]");
}

void ReidTrackOptions::validate() const {
  require(min_frames >= 1, "reid_track", "min_frames", "must be >= 1");
  require(finite(max_lost_age) && max_lost_age > 0, "reid_track", "max_lost_age", "must be > 0");
  require(gallery_frames >= 1, "reid_track", "gallery_frames", "must be >= 1");
  require(gallery_stride >= 1, "reid_track", "gallery_stride", "must be >= 1");
  require(finite(vote_fraction) && vote_fraction > 0 && vote_fraction <= 1, "reid_track", "vote_fraction",
          "must be in (0, 1]");
  require(finite(max_distance) && max_distance >= 0, "reid_track", "max_distance", "must be >= 0");
  require(finite(max_speed) && max_speed > 0, "reid_track", "max_speed", "must be > 0");
  require(finite(hold_time) && hold_time >= 0, "reid_track", "hold_time", "must be >= 0");
}

}  // namespace rgbd_people
