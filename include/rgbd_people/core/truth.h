// Ground truth of the synthetic world and of recordings that carry it (docs/recording-format.md,
// docs/simulator.md): people per frame and labelled actions. Plain data, shared by every room that
// produces truth (sim, io) or scores against it (eval, action, suites).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/types.hpp>

#include "rgbd_people/core/skeleton.h"

namespace rgbd_people {

/// Ground truth of one person in one frame (the synthetic world fills it; docs/simulator.md).
struct PersonTruth {
  int id = -1;
  Eigen::Vector3d head_world{0, 0, 0};      ///< top of the head, world frame (z up), metres
  Eigen::Vector3d centroid_world{0, 0, 0};  ///< body centroid, world frame
  Eigen::Vector3d head_camera{0, 0, 0};     ///< top of the head, camera optical frame
  Eigen::Vector3d centroid_camera{0, 0, 0}; ///< body centroid, camera optical frame
  double height = 0.0;                      ///< person's standing height, metres
  cv::Rect2d box;                           ///< KTP-convention box [x, y, w, h], colour pixels
  double visible_fraction = 1.0;            ///< fraction of the body's pixels that are visible
  bool occluded = false;
  std::optional<Skeleton> skeleton;          ///< the true skeleton (camera optical frame)
  std::optional<Skeleton> tracker_skeleton;  ///< as a skeletal tracker would report it
};

/// Ground truth of one frame.
struct FrameTruth {
  std::int64_t index = -1;
  double stamp = 0.0;
  std::vector<PersonTruth> persons;
  std::string person_mask;  ///< relative path of a 16-bit image of person ids (0 = none), or empty
  std::string part_labels;  ///< relative path of an 8-bit body-part label image, or empty
};

/// An action performed by one person between two frames (inclusive).
struct ActionTruth {
  int person = -1;
  std::string label;
  std::int64_t start = -1;
  std::int64_t end = -1;
};

}  // namespace rgbd_people
