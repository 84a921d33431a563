// Skeleton sequences (any skeleton dataset or tracker output) with their action labels: plain data,
// read by io/skeleton_io.h and used by action recognition and re-identification.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "rgbd_people/core/skeleton.h"

namespace rgbd_people {

/// A labelled action interval in a sequence, inclusive frame numbers as the dataset numbers them.
struct ActionSegment {
  std::string label;
  std::int64_t start = -1;
  std::int64_t end = -1;
};

/// The skeletons of one frame.
struct SkeletonFrame {
  std::int64_t frame = -1;  ///< frame number as in the file (0-based index when the file has none)
  double stamp = 0.0;       ///< seconds (frame / 30 Hz when the file has no time)
  std::vector<Skeleton> skeletons;
};

/// A skeleton sequence with optional labels.
struct SkeletonSequence {
  std::string name;          ///< e.g. "a01_s01_e01" or "s01_e01"
  std::string source;        ///< file read
  JointSet joint_set = JointSet::Kinect20;
  std::vector<SkeletonFrame> frames;
  std::vector<ActionSegment> segments;  ///< labelled actions (UTKinect), empty when none
  std::string action;        ///< whole-sequence action label (MSR Action3D), empty when none
  int subject = -1;          ///< subject number from the file name, -1 when unknown
  int execution = -1;        ///< execution / repetition number, -1 when unknown
  int action_index = -1;     ///< 1-based action number from the file name (MSR "aXX"), -1 when unknown
  std::size_t zero_frames = 0;         ///< frames whose joints were all exactly (0,0,0) (NotTracked)
  bool all_zero = false;               ///< every frame is a zero frame: discard in evaluation
  std::size_t dropped_duplicates = 0;  ///< rows dropped because their frame number repeated (UTKinect)
};

}  // namespace rgbd_people
