// The skeletal tracker's view of one person (issue 10, docs/skeleton.md): the person's depth pixels
// resampled to the forest's focal length, with everything off the person at a large constant depth.
#pragma once

#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

#include "rgbd_people/core/frame.h"
#include "rgbd_people/core/intrinsics.h"
#include "rgbd_people/pose/options.h"

namespace rgbd_people::pose {

/// One person's depth, resampled (nearest neighbour, never blending depths across an edge) so that
/// the focal length is SkeletonOptions::focal_px.
struct PersonCrop {
  cv::Mat depth;           ///< CV_32FC1, metres; background_depth off the person and where depth is missing
  cv::Mat mask;            ///< CV_8UC1 0/255: the person's pixels with a valid depth
  Intrinsics intrinsics;   ///< of the crop (camera optical frame of the source frame)
  cv::Rect source_box;     ///< the person's bounding box in the source depth image
  double scale = 1.0;      ///< crop pixels per source pixel
  int margin = 0;          ///< crop pixels added on each side of the scaled box
  /// Source depth pixel under crop pixel (x, y) (nearest neighbour), clamped into the source image.
  cv::Point sourcePixel(int x, int y, const cv::Size& source_size) const;
  /// Crop pixel -> 3D point (camera optical frame) from the crop's own depth; NaN off the person.
  Eigen::Vector3f pointAt(int x, int y) const;
};

/// Builds the crop of the person `mask` (CV_8UC1, non-zero = person, depth-image size) selects in
/// `depth` (CV_32FC1, metres, NaN missing) seen with `intrinsics` (the depth image's). The box is the
/// mask's bounding box grown by `margin_px` crop pixels on each side. Throws Error(source, ...) for a
/// mask or depth of the wrong type or size, zero intrinsics or focal_px <= 0. An empty mask gives an
/// empty crop (depth.empty()).
PersonCrop makePersonCrop(const cv::Mat& depth, const cv::Mat& mask, const Intrinsics& intrinsics,
                          const SkeletonOptions& options, const std::string& source = "person crop",
                          int margin_px = 4);
/// The same for a label image of the depth image's size (CV_8UC1, resampled like the depth; pixels
/// off the crop's mask become 255): training labels follow their depth exactly.
cv::Mat cropLabels(const cv::Mat& labels, const PersonCrop& crop);

}  // namespace rgbd_people::pose
