// Ground-based RGB-D people detection (thesis 3.3-3.4): voxel grid, ground plane estimation and
// removal, Euclidean clustering, cluster merging, head-based sub-clustering, HOG+SVM on each
// candidate's theoretical box. Options: DetectorOptions (section `detector`) and GroundOptions
// (section `ground`) of the parameter table.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "rgbd_people/core/detection.h"
#include "rgbd_people/core/frame.h"
#include "rgbd_people/core/ground_plane.h"
#include "rgbd_people/detect/options.h"
#include "rgbd_people/detect/ground_estimator.h"

namespace rgbd_people::detect {

/// Milliseconds spent per stage in one frame (`rgbd-people bench detect --profile`).
struct DetectorProfile {
  double points_ms = 0;      ///< organized cloud from depth (when the frame has none)
  double voxel_ms = 0;       ///< voxel grid
  double ground_ms = 0;      ///< ground estimation + removal
  double cluster_ms = 0;     ///< Euclidean clustering, height/size filters, merging
  double subcluster_ms = 0;  ///< head-based sub-clustering
  double classify_ms = 0;    ///< HOG + SVM
  double total_ms = 0;
};

/// A candidate person before the confidence threshold (what --all-candidates writes).
struct Candidate {
  Detection detection;             ///< position, box, height, confidence, occluded
  bool accepted = false;           ///< passed the confidence threshold
  int points = 0;                  ///< voxels in its sub-cluster
};

/// One frame's result.
struct DetectionResult {
  DetectionFrame frame;                ///< accepted detections
  std::vector<Candidate> candidates;   ///< every candidate, accepted or not
  GroundResult ground;                 ///< the plane used (status NotFound: no detection attempted)
  bool image_used = false;             ///< false in depth-only mode (no colour, too dark, or configured)
  DetectorProfile profile;
};

class PeopleDetector {
 public:
  /// Throws Error for invalid options or an unreadable SVM file.
  explicit PeopleDetector(const DetectorOptions& detector = {}, const GroundOptions& ground = {});
  ~PeopleDetector();
  PeopleDetector(const PeopleDetector&) = delete;
  PeopleDetector& operator=(const PeopleDetector&) = delete;

  /// Detects people in one frame (depth and/or organized points; colour optional; depth may have a
  /// lower resolution than colour). world_xyz is in the frame's world (sensor_pose) when it has one,
  /// else in the ground-plane frame (GroundPlane::groundFromCamera). Throws Error naming the frame's
  /// source for frames that are not usable at all (no depth and no points, zero intrinsics).
  DetectionResult detect(const Frame& frame);
  /// The same with the frame's ground plane given from outside (e.g. the ROS node's ~ground_frame
  /// from tf): status Given with that plane, the estimator left as it is. Null: detect(frame).
  DetectionResult detect(const Frame& frame, const GroundPlane* given_ground);
  /// Forgets the tracked ground plane.
  void reset();

  const DetectorOptions& options() const;
  const GroundEstimator& ground() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rgbd_people::detect
