// One row of a MOTChallenge CSV file (docs/output-formats.md): plain data, read and written by
// io/mot.h and scored by eval/mot_eval.h.
#pragma once

#include <cstdint>

#include <Eigen/Core>
#include <opencv2/core/types.hpp>

namespace rgbd_people {

/// One row of a MOTChallenge CSV file.
struct MotRow {
  std::int64_t frame = 1;  ///< MOTChallenge frame number as in the file (1-based)
  int id = -1;             ///< track id; -1 for detections
  cv::Rect2d box;          ///< bb_left, bb_top, bb_width, bb_height in pixels
  /// 7th column: the confidence in the 10-column form; in the 9-column gt form the "consider"
  /// flag as written (0 = ignore, 1 = consider).
  double confidence = -1.0;
  Eigen::Vector3d xyz{-1.0, -1.0, -1.0};  ///< world x, y, z (10-column form; -1 = unknown)

  // The 9-column MOT16/17 ground-truth form only:
  bool ground_truth = false;  ///< read from a 9-column row
  bool consider = true;       ///< 7th column != 0
  int object_class = -1;      ///< 8th column (1 = pedestrian in MOT16/17)
  double visibility = -1.0;   ///< 9th column, visible fraction in [0, 1]

  /// The project's 0-based frame index (frame - 1).
  std::int64_t frameIndex() const { return frame - 1; }
};

}  // namespace rgbd_people
