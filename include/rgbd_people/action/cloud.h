// Coloured point clouds of a person for the 3D motion flow (thesis 5.2.1): extraction from a frame
// and a person mask, voxel-grid filtering. docs/actions.md, "3D motion flow".
#pragma once

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include <cstddef>
#include <string>
#include <vector>

#include "rgbd_people/core/frame.h"

namespace rgbd_people::action {

/// An unorganized coloured cloud: xyz (camera optical frame of the frame it came from, metres) and
/// the BGR colour of every point; `stamp` is the frame's acquisition time (s).
struct ColoredCloud {
  std::vector<Eigen::Vector3f> xyz;
  std::vector<cv::Vec3b> bgr;
  double stamp = 0.0;

  std::size_t size() const { return xyz.size(); }
  bool empty() const { return xyz.empty(); }
};

/// Throws Error(source, ...) when xyz and bgr differ in size, a point is not finite or the stamp is
/// not finite.
void validateCloud(const ColoredCloud& cloud, const std::string& source);

/// The points of the depth pixels where `mask` (CV_8UC1, the depth image's size, non-zero = person)
/// is set and the depth is valid, with the colour of the registered colour image at the point's
/// projection (nearest pixel; the colour image may have another resolution: its own intrinsics are
/// used when valid, else the pixel is scaled by the size ratio). Points without colour (projection
/// outside the colour image) are skipped; a frame without colour gives grey points (128).
/// stamp = frame.stamp. Throws Error(frame.source, ...) for a mask of another type or size or a frame
/// without depth/points.
ColoredCloud personCloud(const Frame& frame, const cv::Mat& mask);

/// Voxel-grid filter: one point per occupied voxel of edge `voxel_size` (cells floor(p / voxel_size)),
/// at the centroid of the voxel's points with their mean colour (rounded). Output order is
/// deterministic: voxels sorted by (x, y, z) cell index. Throws Error("voxelize", ...) for a
/// non-positive or non-finite size, an invalid cloud or cell indices that overflow 32 bits.
ColoredCloud voxelize(const ColoredCloud& cloud, double voxel_size);

/// Mean of the points; throws Error("cloud", ...) for an empty cloud.
Eigen::Vector3f cloudCentroid(const ColoredCloud& cloud);

}  // namespace rgbd_people::action
