// A person detection (thesis 3.3-3.4). The detection issue fills in how it is produced.
#pragma once

#include <Eigen/Core>
#include <opencv2/core/types.hpp>
#include <cstdint>
#include <string>
#include <vector>

namespace rgbd_people {

/// One detected person in one frame.
struct Detection {
  Eigen::Vector3d camera_xyz{0, 0, 0};  ///< person position in the camera optical frame, metres
  Eigen::Vector3d world_xyz{0, 0, 0};   ///< the same in the world / ground frame (z up), metres
  cv::Rect2d box;                       ///< head-to-feet box in colour pixels [x, y, w, h]
  double height = 0.0;                  ///< person height above the ground, metres
  double confidence = 0.0;              ///< detector confidence (HOG+SVM score; larger = more person-like)
  bool has_image_confidence = true;     ///< false in depth-only mode: `confidence` is then shape-based
  bool occluded = false;                ///< the person is not fully visible (cut by the image or occluded)
  std::string sensor_id;                ///< which sensor saw it (multi-camera setups)
  /// BGR colours of the person's points (the detector's voxelized cluster projected into the colour
  /// image), the input of the tracker's colour appearance (thesis 3.5). Empty without a colour image.
  std::vector<cv::Vec3b> colors;
};

/// All detections of one frame.
struct DetectionFrame {
  std::int64_t frame = -1;  ///< frame index
  double stamp = 0.0;       ///< frame time stamp, seconds
  std::string sensor_id;
  /// How the frame's ground plane was obtained (detect::toString(GroundStatus): given, initialised,
  /// tracked, kept, mount, not_found); empty when unknown. JSON Lines key "ground".
  std::string ground;
  std::vector<Detection> detections;
};

}  // namespace rgbd_people
