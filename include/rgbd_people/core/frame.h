// One RGB-D frame: colour, depth (or an organized cloud), intrinsics, time stamp and poses.
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>
#include <cstdint>
#include <optional>
#include <string>

#include "rgbd_people/core/intrinsics.h"

namespace rgbd_people {

/// A rigid transform; `T_a_b` maps points from frame b into frame a.
using Pose = Eigen::Isometry3d;

/// One frame of an RGB-D stream.
///
/// Frames (docs/conventions.md): camera data are in the camera optical frame (x right, y down,
/// z forward, metres). `sensor_pose` maps it into the world frame (z up, floor at z = 0).
///
/// Any of `color`, `depth` and `points` may be empty, but not all three:
/// - `color`: CV_8UC3, BGR, registered to the depth image (same viewpoint); may have a higher
///   resolution than depth (e.g. 640x480 colour with 160x120 depth), each with its own intrinsics.
/// - `depth`: CV_32FC1, metres along the optical axis, NaN where there is no measurement.
/// - `points`: CV_32FC3 organized cloud (x, y, z per depth pixel, camera optical frame, NaN where
///   missing), as read from an organized PCD. When set, `depth` holds its z channel.
struct Frame {
  std::int64_t index = -1;  ///< position in the sequence, 0-based
  double stamp = 0.0;       ///< acquisition time, seconds (real stamps; never assume a fixed period)
  std::string frame_id = "camera_optical";  ///< name of the camera optical frame
  std::string source;       ///< file(s) the frame was read from, for messages

  cv::Mat color;
  cv::Mat depth;
  cv::Mat points;
  Intrinsics color_intrinsics;
  Intrinsics depth_intrinsics;

  std::optional<Pose> sensor_pose;  ///< T_world_camera: true/known pose of the camera in the world
  std::optional<Pose> odometry;     ///< T_odom_base: the robot's (possibly drifting) odometry
  /// Measured up direction (unit vector, camera optical frame), from an IMU's accelerometer (a bag's
  /// sensor_msgs/Imu topic, the detector node's ~ros/imu_topic); empty when the input has no gravity.
  std::optional<Eigen::Vector3d> up;

  bool hasColor() const { return !color.empty(); }
  bool hasDepth() const { return !depth.empty(); }
  bool hasPoints() const { return !points.empty(); }

  /// Number of depth pixels holding a finite, positive depth.
  std::size_t validDepthCount() const;
  /// Checks types, sizes and intrinsics agree; throws Error(source, problem) otherwise.
  void validate() const;
  /// The 3D point at depth pixel (u, v) in the camera frame (from `points` when present, else
  /// back-projected from `depth`); NaN when missing.
  Eigen::Vector3f pointAt(int u, int v) const;
};

/// Converts a metric depth image to an organized cloud (CV_32FC3) with the given intrinsics.
cv::Mat depthToPoints(const cv::Mat& depth, const Intrinsics& intrinsics);

/// Estimates pinhole intrinsics from an organized cloud by least squares on u = fx x/z + cx,
/// v = fy y/z + cy over its valid points. Throws Error(source, ...) with fewer than 100 valid points.
Intrinsics estimateIntrinsicsFromPoints(const cv::Mat& points, const std::string& source);

}  // namespace rgbd_people
