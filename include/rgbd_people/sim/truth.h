// Ground-truth geometry of the synthetic people (docs/simulator.md, "Ground truth").
#pragma once

#include <Eigen/Core>
#include <opencv2/core/types.hpp>
#include <vector>

#include "rgbd_people/core/frame.h"
#include "rgbd_people/core/intrinsics.h"
#include "rgbd_people/sim/body.h"

namespace rgbd_people::sim {

/// Top of the head (the vertex) in the world frame: the head centre moved half a head height along
/// the head's own up axis, so it follows a bent or tilted head.
Eigen::Vector3d headTop(const BodyShape& shape, const BodyFrames& frames);

/// Volume-weighted centre of a person's primitives (capsules, ellipsoids and boxes with
/// `person == id`); (0, 0, 0) when the person has none.
Eigen::Vector3d bodyCentroid(const std::vector<Primitive>& primitives, int id);

/// The KTP ground-truth box (thesis 3.9, KTP dataset convention): from the projection of the head top
/// down to the projection of the floor point below it, width half the height, centred on the head's
/// projected column, clipped to the image. Both points in the camera optical frame. An empty box
/// (width or height 0) when either point is behind the camera or the box lies outside the image.
cv::Rect2d ktpBox(const Eigen::Vector3d& head_top_camera, const Eigen::Vector3d& floor_below_head_camera,
                  const Intrinsics& intrinsics, bool clip = true);

/// ktpBox for a person of the world: the floor point is the floor below the head top along the
/// floor's normal (`floor_normal`, world, unit; `floor_height` = world z of the floor at the head's x, y).
cv::Rect2d ktpBoxWorld(const Eigen::Vector3d& head_top_world, const Eigen::Vector3d& floor_normal,
                       double floor_height, const Pose& T_world_camera, const Intrinsics& intrinsics,
                       bool clip = true);

}  // namespace rgbd_people::sim
