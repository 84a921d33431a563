// The pixels of one detected person (issue 10: the skeletal tracker's input; also re-identification
// and action recognition on live data). docs/skeleton.md, "Person masks".
#pragma once

#include <opencv2/core/mat.hpp>

#include "rgbd_people/core/detection.h"
#include "rgbd_people/core/frame.h"
#include "rgbd_people/core/ground_plane.h"
#include "rgbd_people/pose/options.h"

namespace rgbd_people::pose {

/// CV_8UC1 mask (0/255) of the depth image's size: the depth pixels whose 3D point lies within
/// options.mask_radius_m (horizontally, on the ground plane) of the detection's position, higher than
/// options.mask_floor_band_m above the ground and below the detection's height + 0.15 m, inside the
/// detection's box (mapped from colour to depth pixels) grown by 10 %; the largest depth-connected
/// component is kept (other people and objects within the radius but separated in depth are not).
/// Throws Error(frame.source, ...) for a frame without depth or with zero intrinsics.
cv::Mat personMask(const Frame& frame, const Detection& detection, const GroundPlane& ground,
                   const SkeletonOptions& options = {});

}  // namespace rgbd_people::pose
