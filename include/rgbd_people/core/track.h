// A tracked person (thesis 3.5-3.7). The tracking issue fills in how tracks are maintained.
#pragma once

#include <Eigen/Core>
#include <opencv2/core/types.hpp>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "rgbd_people/core/skeleton.h"

namespace rgbd_people {

/// Life cycle of a track (thesis 3.7).
enum class TrackState { New, Validated, Occluded, Deleted };

/// "new", "validated", "occluded", "deleted".
const char* toString(TrackState state);
/// Inverse of toString; throws Error("track state", ...) for an unknown name.
TrackState trackStateFromString(const std::string& name);

/// One track at one instant.
struct Track {
  int id = -1;
  TrackState state = TrackState::New;
  Eigen::Vector3d world_xyz{0, 0, 0};   ///< position in the world frame (z up), metres
  Eigen::Vector2d velocity{0, 0};       ///< ground-plane velocity (vx, vy), m/s
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Identity();  ///< of (x, y, vx, vy)
  cv::Rect2d box;                       ///< last box in colour pixels [x, y, w, h]
  double height = 0.0;                  ///< metres
  double confidence = 0.0;              ///< detector confidence of the last association
  double age = 0.0;                     ///< seconds since the track was created
  bool visible = true;                  ///< associated with a detection in this frame
  /// Index of that detection in the frame's input (TrackerInput::detections.detections); -1 when
  /// not associated in this frame.
  int detection = -1;
  double distance = 0.0;                ///< distance from the sensor, metres (for drawing)
  /// The person's skeleton in this frame (camera optical frame) when the pipeline estimates skeletons
  /// (SkeletonOptions, `rgbd-people track --skeletons`); empty otherwise.
  std::optional<Skeleton> skeleton;
};

/// All tracks of one frame.
struct TrackFrame {
  std::int64_t frame = -1;
  double stamp = 0.0;
  std::vector<Track> tracks;
};

}  // namespace rgbd_people
