// Grid descriptors of the 3D motion flow (thesis 5.2.2): SUMFLOW and MEANFLOW on a grid centred on
// the person and scaled with the person's height. docs/actions.md, "3D motion flow".
#pragma once

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include <string>

#include "rgbd_people/action/motion_flow.h"
#include "rgbd_people/action/options.h"

namespace rgbd_people::action {

enum class FlowDescriptorKind { SumFlow, MeanFlow };
/// "sumflow" / "meanflow"; throws Error("flow descriptor", ...) for another name.
FlowDescriptorKind flowDescriptorKind(const std::string& name);

/// The grid: grid_x x grid_y x grid_z cubes, centred on `centre`, of size
/// (grid_width, grid_height, grid_depth) * person_height / grid_reference_height along
/// (x, y, z) of the flow's frame. Axis convention (as the thesis): the camera optical frame, x right
/// (width), y down (height), z forward (depth). Cube of a point: ix = floor((p.x - c.x) / w * gx +
/// gx / 2) and so on; points outside the grid are left out. Cube index c = (iz * grid_y + iy) * grid_x
/// + ix; its 3 values sit at columns 3c, 3c+1, 3c+2.
/// Returns -1 for a point outside the grid.
int gridCube(const Eigen::Vector3f& point, const Eigen::Vector3f& centre, double person_height,
             const ActionOptions& options);

/// SUMFLOW (per cube, the sum of the flow vectors of its points) or MEANFLOW (their mean; empty
/// cubes 0), all cubes concatenated (1 x 3 * gx * gy * gz, CV_32F) and L2-normalized (an all-zero
/// descriptor stays zero). Throws Error("flow descriptor", ...) for a non-finite centre, a
/// non-positive or non-finite height or invalid options.
cv::Mat flowDescriptor(const MotionFlow& flow, const Eigen::Vector3f& centre, double person_height,
                       FlowDescriptorKind kind, const ActionOptions& options);

}  // namespace rgbd_people::action
