// What a detecting command tells its user about the ground and the classification (issue 21):
// shared by detect, track and skeleton draw.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "cli.h"
#include "rgbd_people/detect/people_detector.h"

namespace rgbd_people::cli {

/// Per run: the ground statuses (detect::GroundReport, whose one warning on the first frame without
/// ground goes through the progress bar), the frames classified on depth only and the detections.
class DetectionReport {
 public:
  /// Counts one frame's detection result.
  void add(const detect::DetectionResult& result, std::int64_t frame, Progress& progress);
  const detect::GroundReport& ground() const { return ground_; }
  /// Frames with a ground plane that were classified without the image.
  std::size_t depthOnlyFrames() const { return depth_only_; }
  std::size_t detections() const { return detections_; }
  /// When nobody was detected: one line saying why and what to do (no ground, nobody in the frames
  /// with ground, depth-only classification); empty when people were found.
  std::string emptyHint() const;

 private:
  detect::GroundReport ground_;
  std::size_t depth_only_ = 0, detections_ = 0;
};

}  // namespace rgbd_people::cli
