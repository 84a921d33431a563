// The PCL baseline (issue 4, point 5): PCL's own pcl::people::GroundBasedPeopleDetectionApp run on
// one of our Frames, so that a benchmark can time it and our detector in the same process on the
// same frames (docs/baseline-pcl.md). No PCL type appears here: all of PCL stays in
// src/baseline/pcl_people.cpp. The room exists only when PCL was found at configure time; code
// using it checks RGBDP_HAVE_PCL_BASELINE (defined to 1 by the rgbd_people_baseline target).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "rgbd_people/core/detection.h"
#include "rgbd_people/core/frame.h"
#include "rgbd_people/detect/options.h"

namespace rgbd_people::baseline {

/// Settings of GroundBasedPeopleDetectionApp. Defaults: PCL's unit-test settings
/// (test_people_groundBasedPeopleDetectionApp.cpp), which are also the app's own defaults.
struct PclPeopleOptions {
  double voxel_size = 0.06;         ///< setVoxelSize, m
  double min_height = 1.3;          ///< setPersonClusterLimits, m
  double max_height = 2.3;
  double min_width = 0.1;
  double max_width = 8.0;
  double heads_min_distance = 0.3;  ///< setMinimumDistanceBetweenHeads, m
  double min_confidence = -1.5;     ///< detections keep confidence > min_confidence (PCL's test uses >)
  int sampling_factor = 1;          ///< setSamplingFactor: PCL's own cloud decimation (2 = QVGA, 4 = QQVGA)
  std::string svm_file;             ///< PCL's linear SVM (required), trainedLinearSVMForPeopleDetectionWithHOG.yaml

  /// Throws Error("pcl baseline", "<key>: ...") for a value out of range or an empty svm_file.
  void validate() const;
};

/// The same voxel, heights, widths, head distance, SVM file and PCL threshold
/// (min_confidence_pcl) as our detector's options. Throws Error("detector.svm_file", ...) when the
/// options name no SVM file: PCL's detector has no other classifier.
PclPeopleOptions fromDetectorOptions(const DetectorOptions& options);

/// Sizes inside PCL's pipeline on the last call (for comparing the work both detectors do).
struct PclPeopleStats {
  std::size_t input_points = 0;       ///< valid points of the converted cloud
  std::size_t voxels = 0;             ///< points after PCL's voxel grid (getFilteredCloud)
  std::size_t non_ground_voxels = 0;  ///< after PCL's ground removal (getNoGroundCloud)
  std::size_t candidates = 0;         ///< PersonClusters scored by the HOG
};

/// Wraps one pcl::people::GroundBasedPeopleDetectionApp<pcl::PointXYZRGBA> (pimpl). Single thread:
/// nothing in PCL's people pipeline (voxel grid, plane inliers, Euclidean clustering, head-based
/// sub-clustering, HOG) runs in parallel. Not thread-safe; one per thread.
class PclPeopleDetector {
 public:
  /// Validates the options and loads the SVM. Throws Error(svm_file, ...) when it is missing or is
  /// not a 64x128 window SVM with one weight per feature of PCL's HOG (3024).
  explicit PclPeopleDetector(const PclPeopleOptions& options);
  ~PclPeopleDetector();
  PclPeopleDetector(const PclPeopleDetector&) = delete;
  PclPeopleDetector& operator=(const PclPeopleDetector&) = delete;

  /// Runs PCL's detector on `frame`. It needs colour and depth (or organized points) of the same
  /// size (PCL reads the image out of the cloud) and valid colour intrinsics (the depth ones when
  /// colour has none); otherwise Error(frame.source, ...). `ground_coefficients`: (a, b, c, d) of
  /// the floor in the camera optical frame, either sign (PCL's convention: its normal may point
  /// down); set anew on every call, so PCL's per-frame plane refinement is not carried over.
  /// Returns the detections with confidence > min_confidence; lastCandidates() has them all.
  DetectionFrame detect(const Frame& frame, const Eigen::Vector4d& ground_coefficients);

  /// Every PersonCluster of the last call, before the threshold, in PCL's order.
  const std::vector<Detection>& lastCandidates() const;
  /// Milliseconds of the last call inside PCL's compute() only.
  double lastMilliseconds() const;
  /// Milliseconds of the last call spent building PCL's cloud from the Frame.
  double lastConversionMilliseconds() const;
  /// Point counts of the last call.
  const PclPeopleStats& lastStats() const;
  const PclPeopleOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rgbd_people::baseline
