// A small built-in scene for `rgbd-people demo`: a room with a floor, three walls and three
// people (upright cylinders with a head) walking on straight lines, seen by a Kinect v1 on a robot.
// Rendered by ray casting with exact ground truth. This is not the synthetic world of
// docs/simulator.md (articulated bodies, sensor noise): it only gives the demo real frames to move
// through the data path when no other input is given.
#pragma once

#include <cstdint>
#include <vector>

#include "rgbd_people/core/frame.h"
#include "rgbd_people/io/recording.h"

namespace rgbd_people::cli {

struct DemoFrame {
  Frame frame;
  FrameTruth truth;
  cv::Mat person_mask;  ///< CV_16UC1 person id per pixel (0 = none)
};

/// Renders frame `index` (30 Hz) of the demo scene.
DemoFrame renderDemoFrame(std::int64_t index);

}  // namespace rgbd_people::cli
