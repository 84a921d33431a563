// Options of people detection (thesis 3.3-3.4): the ground plane and the detector.
//
// Each options struct carries its defaults in its member initialisers, next to a comment naming the
// thesis section or table they come from, and lists its members once more in `visit()` with a dotted
// key, a unit, a one-line description and the source; that list drives YAML config files, --set,
// ROS parameters, `rgbd-people config dump` and docs/parameters.md (config/config.h). `validate()`
// throws Error("<section>", "<key>: <problem and allowed range>").
#pragma once

#include <string>

#include "rgbd_people/core/option_value.h"

namespace rgbd_people {

/// How the ground plane is obtained (GroundOptions::mode; thesis 3.3.1 / 3.8).
enum class GroundMode {
  Auto,    ///< "auto": estimate, then track frame to frame
  Locked,  ///< "locked": estimate once, then keep it
  Fixed,   ///< "fixed": the plane of GroundOptions::coefficients
  Points,  ///< "points": the plane through GroundOptions::points (thesis 3.8: the user clicks them)
  Mount,   ///< "mount": the plane of the camera's mount (camera_height, camera_pitch_deg, camera_roll_deg)
};
template <>
struct EnumNames<GroundMode> {
  static constexpr std::pair<GroundMode, const char*> values[] = {
      {GroundMode::Auto, "auto"}, {GroundMode::Locked, "locked"}, {GroundMode::Fixed, "fixed"}, {GroundMode::Points, "points"},
      {GroundMode::Mount, "mount"}};
};

/// The height map of the sub-clustering (DetectorOptions::height_map; thesis 3.3.2).
enum class HeightMap {
  X,   ///< "x": along the image x axis (the thesis)
  XZ,  ///< "xz": a 2D map on the ground plane (the thesis's proposed extension)
};
template <>
struct EnumNames<HeightMap> {
  static constexpr std::pair<HeightMap, const char*> values[] = {{HeightMap::X, "x"}, {HeightMap::XZ, "xz"}};
};

/// The people classifier on the image (DetectorOptions::classifier; thesis 3.4).
enum class ImageClassifier {
  OpenCV,  ///< "opencv": the Dalal-Triggs HOG + SVM built into OpenCV (needs no file)
  Pcl,     ///< "pcl": a linear SVM file in PCL's format (DetectorOptions::svm_file)
  None,    ///< "none": depth only
};
template <>
struct EnumNames<ImageClassifier> {
  static constexpr std::pair<ImageClassifier, const char*> values[] = {
      {ImageClassifier::OpenCV, "opencv"}, {ImageClassifier::Pcl, "pcl"}, {ImageClassifier::None, "none"}};
};

/// When the colour image is used for classification (DetectorOptions::use_image).
enum class UseImage {
  Auto,    ///< "auto": when the frame has colour and it is bright enough
  Never,   ///< "never"
  Always,  ///< "always"
};
template <>
struct EnumNames<UseImage> {
  static constexpr std::pair<UseImage, const char*> values[] = {
      {UseImage::Auto, "auto"}, {UseImage::Never, "never"}, {UseImage::Always, "always"}};
};

/// Ground plane estimation and tracking (thesis 3.3.1: RANSAC + least squares on the voxelized cloud,
/// updated every frame from the previous estimate). Planes are in the camera optical frame.
struct GroundOptions {
  /// auto (estimate + track), locked (estimate once), fixed (`coefficients`), points (`points`),
  /// mount (`camera_height`, `camera_pitch_deg`, `camera_roll_deg`).
  GroundMode mode = GroundMode::Auto;
  /// The camera's mount, what every robot knows (issue 27): its height above the floor, m (0: not
  /// given), and its pitch (positive: looking up) and roll (positive: turned clockwise as seen from
  /// behind the camera), degrees. In mode auto a given mount is the prior: the floor is refined from
  /// it when floor points are visible, and the mount plane itself is used when they are not
  /// (docs/detection-ground.md); mode mount always uses the mount plane.
  double camera_height = 0.0;
  double camera_pitch_deg = 0.0;
  double camera_roll_deg = 0.0;
  /// Use the input's gravity (Frame::up, from an IMU) for the up direction when it has one: it
  /// replaces the mount's pitch and roll and the expected up (up_x, up_y, up_z) in that frame.
  bool use_gravity = true;
  /// a,b,c,d of a fixed plane a x + b y + c z + d = 0 (camera frame; any sign convention and scale,
  /// PCL's included), for mode fixed; text "a,b,c,d".
  NumberList<4> coefficients;
  /// x1,y1,z1,x2,y2,z2,x3,y3,z3: three floor points in the camera frame, for mode points.
  NumberList<9> points;
  /// RANSAC hypotheses per initialisation (project choice: 99.9 % success at 20 % floor points needs ~860).
  int ransac_iterations = 1000;
  /// Distance of a point to the plane to count as floor, m (project choice: Kinect noise at 5 m ~ 4 cm).
  double inlier_distance = 0.05;
  /// Expected up direction in the camera frame (optical frame: y down, so up is -y).
  double up_x = 0.0;
  double up_y = -1.0;
  double up_z = 0.0;
  /// Largest angle between the floor normal and the expected up, degrees (project choice: camera tilt).
  double max_tilt_deg = 35.0;
  /// Camera height range above the floor, m (project choice: robots and tripods).
  double min_camera_height = 0.3;
  double max_camera_height = 2.5;
  /// Least floor points for a plane to be accepted: absolute and as a fraction of the cloud.
  int min_inliers = 60;
  double min_inlier_fraction = 0.04;
  /// Tracking: points within this distance of the previous plane are refitted, m (thesis 3.3.1).
  double track_band = 0.15;
  /// Tracking: largest change per frame before the estimate is rejected (then re-initialised).
  double max_change_deg = 8.0;
  double max_change_height = 0.15;  ///< m

  template <class V>
  void visit(V& v) {
    v("mode", mode, "-", "auto (estimate + track) | locked (estimate once) | fixed | points", "thesis 3.3.1 / 3.8");
    v("coefficients", coefficients, "-", "a,b,c,d of a fixed ground plane (camera frame), mode fixed", "PCL people app convention");
    v("points", points, "m", "three floor points x1,y1,z1,...,z3 (camera frame), mode points", "thesis 3.8 (ground initialisation)");
    v("camera_height", camera_height, "m", "camera height above the floor (0: not given); the prior in mode auto, the plane in mode mount", "project choice (issue 27: what the robot knows)");
    v("camera_pitch_deg", camera_pitch_deg, "deg", "camera pitch of the mount, positive looking up", "project choice (issue 27)");
    v("camera_roll_deg", camera_roll_deg, "deg", "camera roll of the mount, positive turned clockwise seen from behind", "project choice (issue 27)");
    v("use_gravity", use_gravity, "-", "an IMU's up direction replaces the mount's pitch / roll and the expected up", "issue 27 (gravity)");
    v("ransac_iterations", ransac_iterations, "-", "RANSAC hypotheses per initialisation", "project choice (thesis 3.3.1: RANSAC)");
    v("inlier_distance", inlier_distance, "m", "largest point-plane distance of a floor point", "project choice");
    v("up_x", up_x, "-", "expected up direction in the camera frame, x", "optical frame convention");
    v("up_y", up_y, "-", "expected up direction in the camera frame, y (-1: camera roughly level)", "optical frame convention");
    v("up_z", up_z, "-", "expected up direction in the camera frame, z", "optical frame convention");
    v("max_tilt_deg", max_tilt_deg, "deg", "largest angle between floor normal and expected up", "project choice");
    v("min_camera_height", min_camera_height, "m", "lowest accepted camera height above the floor", "project choice");
    v("max_camera_height", max_camera_height, "m", "highest accepted camera height above the floor", "project choice");
    v("min_inliers", min_inliers, "points", "least floor points of an accepted plane", "project choice");
    v("min_inlier_fraction", min_inlier_fraction, "-", "least floor points as a fraction of the voxelized cloud", "project choice");
    v("track_band", track_band, "m", "points this close to the previous plane are refitted each frame", "thesis 3.3.1 (tracking)");
    v("max_change_deg", max_change_deg, "deg", "largest plane rotation between frames while tracking", "project choice");
    v("max_change_height", max_change_height, "m", "largest camera-height change between frames while tracking", "project choice");
  }
  /// Throws Error("ground", "<key>: ...") for a value out of range, a missing plane or points of the
  /// fixed / points modes, or ones that give no plane, a mode mount without camera_height.
  void validate() const;
  /// True when a mount is given (camera_height > 0).
  bool hasMount() const { return camera_height > 0; }
};

/// People detection (thesis 3.3-3.4, Table 3.8; PCL's GroundBasedPeopleDetectionApp defaults where the
/// thesis gives none).
struct DetectorOptions {
  /// Voxel grid size, m (thesis 3.3.1: 0.06; Table 3.8: < 0.1).
  double voxel_size = 0.06;
  /// Person height above the ground, m (PCL people test: 1.3-2.3).
  double min_height = 1.3;
  double max_height = 2.3;
  /// Person width in ground-plane coordinates, m (PCL: 0.1-8).
  double min_width = 0.1;
  double max_width = 8.0;
  /// Euclidean clustering distance as a multiple of the voxel size (PCL: 2 voxels).
  double cluster_tolerance_voxels = 2.0;
  /// Cluster size limits at voxel 0.06 m, scaled by (0.06 / voxel_size)^2 (PCL: 30 / 5000).
  int min_points = 30;
  int max_points = 5000;
  /// Sub-clustering (thesis 3.3.2): heads closer than this in ground coordinates are one person (the
  /// intimate distance, 0.3 m; Table 3.8); also the merge distance of clusters.
  double heads_min_distance = 0.3;
  bool subclustering = true;
  /// Height map of the sub-clustering: "x" (thesis: along the image x axis) or "xz" (the thesis's
  /// proposed extension: a 2D map on the ground plane, separating people one behind the other).
  HeightMap height_map = HeightMap::X;
  /// Height-map bin size, m (PCL HeightMap2D: 0.06).
  double height_map_bin = 0.06;
  /// Beyond the thesis: ground cells (voxel-sized columns) holding a point between max_height -
  /// structure_band and max_height are walls, shelves or door frames, not people; their points are
  /// removed before clustering, so that a person touching a wall is separated from it.
  bool remove_tall_structures = true;
  double structure_band = 0.1;  ///< m
  /// People classifier on the image: "opencv" (Dalal-Triggs built into OpenCV, needs no file), "pcl"
  /// (a linear SVM file in PCL's format, `svm_file`) or "none" (depth only).
  ImageClassifier classifier = ImageClassifier::OpenCV;
  std::string svm_file;
  /// Confidence thresholds per classifier (thesis Table 3.8: -1.25 on PCL's SVM scale; PCL test -1.5).
  double min_confidence_opencv = -1.0;
  double min_confidence_pcl = -1.5;
  /// Depth-only candidates: confidence is shape-based in [0, 1]; threshold.
  double min_confidence_depth = 0.5;
  /// The person position is the head points' centroid pushed this far along the viewing ray, m (thesis 3.4).
  double head_offset = 0.1;
  /// Use the image: "auto" (when the frame has colour and it is bright enough), "never", "always".
  UseImage use_image = UseImage::Auto;
  /// Mean luminance (0-255) below which "auto" falls back to depth only (OpenPTrack's luminance gate).
  double min_luminance = 20.0;

  template <class V>
  void visit(V& v) {
    v("voxel_size", voxel_size, "m", "voxel grid filter size", "thesis 3.3.1 (0.06), Table 3.8 (< 0.1)");
    v("min_height", min_height, "m", "lowest person height above the ground", "PCL people test (1.3)");
    v("max_height", max_height, "m", "highest person height; taller clusters are removed", "PCL people test (2.3)");
    v("min_width", min_width, "m", "narrowest person", "PCL GroundBasedPeopleDetectionApp (0.1)");
    v("max_width", max_width, "m", "widest candidate", "PCL GroundBasedPeopleDetectionApp (8.0)");
    v("cluster_tolerance_voxels", cluster_tolerance_voxels, "voxels", "Euclidean clustering distance in voxel sizes", "PCL GroundBasedPeopleDetectionApp (2)");
    v("min_points", min_points, "points", "smallest cluster at voxel 0.06 m (scaled with the voxel)", "PCL GroundBasedPeopleDetectionApp (30)");
    v("max_points", max_points, "points", "largest cluster at voxel 0.06 m (scaled with the voxel)", "PCL GroundBasedPeopleDetectionApp (5000)");
    v("heads_min_distance", heads_min_distance, "m", "intimate distance: heads closer are one person; cluster merge distance", "thesis 3.3.2, Table 3.8 (0.3)");
    v("subclustering", subclustering, "-", "head-based sub-clustering of merged groups", "thesis 3.3.2");
    v("height_map", height_map, "-", "sub-clustering height map: x (image x axis) or xz (ground plane)", "thesis 3.3.2 / Fig. 3.9 text");
    v("height_map_bin", height_map_bin, "m", "height-map bin size", "PCL HeightMap2D (0.06)");
    v("remove_tall_structures", remove_tall_structures, "-", "remove ground cells reaching max_height (walls) before clustering", "project choice (beyond the thesis)");
    v("structure_band", structure_band, "m", "a cell with a point within this band below max_height is a tall structure", "project choice");
    v("classifier", classifier, "-", "image classifier: opencv (built-in Dalal-Triggs) | pcl (svm_file) | none", "thesis 3.4");
    v("svm_file", svm_file, "-", "linear SVM in PCL's YAML format, classifier pcl", "PCL (trainedLinearSVMForPeopleDetectionWithHOG.yaml)");
    v("min_confidence_opencv", min_confidence_opencv, "score", "detection threshold on OpenCV's Dalal-Triggs score", "project: below 0.01 FPPF on ktp-still (docs/results.md); OpenCV detect() uses 0");
    v("min_confidence_pcl", min_confidence_pcl, "score", "detection threshold on PCL's SVM score", "PCL people test (-1.5); thesis Table 3.8 (-1.25)");
    v("min_confidence_depth", min_confidence_depth, "-", "threshold on the shape confidence in depth-only mode", "project choice");
    v("head_offset", head_offset, "m", "person position: head centroid pushed along the viewing ray", "thesis 3.4 (0.1)");
    v("use_image", use_image, "-", "auto | never | always: use the colour image for classification", "OpenPTrack (luminance gate)");
    v("min_luminance", min_luminance, "0-255", "mean luminance under which auto mode goes depth-only", "project choice (OpenPTrack gate)");
  }
  /// Throws Error("detector", "<key>: ...") for a value out of range.
  void validate() const;
  /// The detection threshold of the image classifier in use (min_confidence_pcl for pcl, else
  /// min_confidence_opencv).
  double imageThreshold() const { return classifier == ImageClassifier::Pcl ? min_confidence_pcl : min_confidence_opencv; }
};

}  // namespace rgbd_people
