// Options of long-term re-identification (thesis 4.2): body segmentation, the standard pose, Point
// Cloud Matching, body models, the skeleton classifiers, the frame selection and the face search.
// (The short-term options are in reid/options.h.)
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

/// Link orientations Q_c of eq. 4.9 (LongTermReidOptions::orientations).
enum class LinkOrientations {
  Tracker,  ///< "tracker": the skeleton's own, computed from the joints when a joint has none
  Bones,  ///< "bones": always computed from the joint positions
};
template <>
struct EnumNames<LinkOrientations> {
  static constexpr std::pair<LinkOrientations, const char*> values[] = {
      {LinkOrientations::Tracker, "tracker"}, {LinkOrientations::Bones, "bones"}};
};

/// How Kinect20 back views are dropped (FrameSelectionOptions::kinect_view_check; thesis 4.2.7).
enum class KinectViewCheck {
  Face,  ///< "face": a face found near the head joint
  Pose,  ///< "pose": the skeleton faces the camera with its feet towards it
};
template <>
struct EnumNames<KinectViewCheck> {
  static constexpr std::pair<KinectViewCheck, const char*> values[] = {
      {KinectViewCheck::Face, "face"}, {KinectViewCheck::Pose, "pose"}};
};

/// Long-term re-identification (thesis 4.2): body segmentation from the skeleton, transformation to
/// a standard pose, Point Cloud Matching, skeleton descriptor and its classifiers
/// (docs/reid-longterm.md).
struct LongTermReidOptions {
  /// Segmentation (4.2.3): a point farther than this from every body link belongs to no part and is
  /// dropped, m (project choice: a limb point lies within its radius, < 0.2 m, of its link).
  double max_link_distance_m = 0.3;
  /// Standard pose (4.2.3, "a typical frontal pose of a person at rest"): arms hanging, turned out
  /// from the vertical by this angle, deg (project choice: keeps the arms off the torso).
  double arm_abduction_deg = 10.0;
  /// Standard pose: legs turned out from the vertical by this angle, deg (project choice).
  double leg_abduction_deg = 0.0;
  /// Standard pose: the ankle-to-foot link points forward and down by this angle, deg (project
  /// choice: the simulator's average body, 0.7 ankle height down over half a foot length forward).
  double foot_pitch_deg = 20.0;
  /// Link orientations Q_c of eq. 4.9: "tracker" (the skeleton's own, computed from the joints when
  /// a joint has none) or "bones" (always computed from the joint positions: bone direction, twist
  /// from the torso; project extension for trackers with unreliable orientations).
  LinkOrientations orientations = LinkOrientations::Tracker;
  /// "tracker": a joint's own orientation is used only when its y axis is within this angle of the
  /// bone (parent -> joint), else it is computed from the joints, deg (project choice: NiTE's hand and
  /// foot orientations are not those of its elbow-hand and knee-foot links).
  double max_orientation_error_deg = 30.0;
  /// Voxel grid of a test cloud before matching, m (4.2.3 "voxel grid filter"; size unstated:
  /// project choice, measured in docs/reid-longterm.md).
  double test_voxel_m = 0.03;
  /// Voxel grid of the body models, m (4.2.3; size unstated: project choice).
  double model_voxel_m = 0.01;
  /// Cell of the models' nearest-neighbour grid, m (project choice, speed only: results are exact).
  double grid_cell_m = 0.02;
  /// ICP refinement (4.2.3, [13]): at most this many iterations ("should converge in few
  /// iterations if the initial alignment is good enough"; PCL's default is 10).
  int icp_max_iterations = 10;
  /// ICP: pairs farther apart than this are not used to estimate the transform, m (project choice).
  double icp_max_correspondence_m = 0.05;
  /// ICP stops when an iteration moves every point by less than this, m (project choice).
  double icp_epsilon_m = 1e-4;
  /// ICP estimates the transform from at most this many test points (evenly spaced in the voxel-
  /// gridded cloud); the fitness uses them all (project choice: speed).
  int icp_max_points = 200;
  /// Fitness (eq. 4.7): a test point farther than this from the model counts this distance, m;
  /// 0 = no bound (project choice: bounds the cost of the nearest-neighbour search and the weight of
  /// outliers; a contained cloud still scores 0).
  double fitness_max_distance_m = 0.1;
  /// Body models (4.2.3, "Creation of Human Body Models"): each body part of a new frame is registered
  /// to the model built so far by a local ICP of at most this many iterations; 0 = no local ICP.
  int model_part_icp_iterations = 5;
  /// Body models: parts with fewer points than this are merged without the local ICP (project choice).
  int model_part_min_points = 30;
  /// Body models: radius of the final Moving Least Squares smoothing (a plane fitted to the
  /// neighbours, the point projected on it), m; 0 = none (4.2.3; radius unstated: project choice).
  double mls_radius_m = 0.03;
  /// SVMs of 4.2.6 (RBF kernel on z-scored descriptors; the thesis gives no kernel: project choice):
  /// soft-margin C.
  double svm_c = 10.0;
  /// RBF gamma; 0 = 1 / number of features (project choice).
  double svm_gamma = 0.0;
  /// Generic SVM (4.2.6): at most this many positive and as many negative training pairs, drawn
  /// deterministically (project choice: the kernel matrix grows with the square of the pairs).
  int generic_max_pairs = 1500;

  template <class V>
  void visit(V& v) {
    v("max_link_distance_m", max_link_distance_m, "m", "segmentation: points farther from every body link are dropped", "thesis 4.2.3; value: project choice");
    v("arm_abduction_deg", arm_abduction_deg, "deg", "standard pose: arms turned out from the vertical", "thesis 4.2.3 (frontal rest pose); value: project choice");
    v("leg_abduction_deg", leg_abduction_deg, "deg", "standard pose: legs turned out from the vertical", "thesis 4.2.3; value: project choice");
    v("foot_pitch_deg", foot_pitch_deg, "deg", "standard pose: ankle-to-foot link forward and down by this angle", "project choice (simulator's average body)");
    v("orientations", orientations, "-", "link orientations Q_c of eq. 4.9: tracker | bones (from joint positions)", "thesis eq. 4.9; bones: project extension");
    v("max_orientation_error_deg", max_orientation_error_deg, "deg", "tracker orientations farther than this from the bone are computed from the joints", "project choice");
    v("test_voxel_m", test_voxel_m, "m", "voxel grid of a test cloud before matching", "thesis 4.2.3; size: project choice");
    v("model_voxel_m", model_voxel_m, "m", "voxel grid of the body models", "thesis 4.2.3; size: project choice");
    v("grid_cell_m", grid_cell_m, "m", "cell of the models' exact nearest-neighbour grid (speed only)", "project choice");
    v("icp_max_iterations", icp_max_iterations, "-", "ICP refinement: at most this many iterations", "thesis 4.2.3 [13]; PCL's default");
    v("icp_max_correspondence_m", icp_max_correspondence_m, "m", "ICP: farther pairs do not vote for the transform", "project choice");
    v("icp_epsilon_m", icp_epsilon_m, "m", "ICP stops when an iteration moves every point by less", "project choice");
    v("icp_max_points", icp_max_points, "points", "ICP: at most this many test points estimate the transform (fitness: all)", "project choice (speed)");
    v("fitness_max_distance_m", fitness_max_distance_m, "m", "fitness: a test point counts at most this distance (0 = no bound)", "thesis eq. 4.7; bound: project choice");
    v("model_part_icp_iterations", model_part_icp_iterations, "-", "body models: local ICP iterations per body part of a new frame (0 = none)", "thesis 4.2.3; count: project choice");
    v("model_part_min_points", model_part_min_points, "points", "body models: smaller parts are merged without the local ICP", "project choice");
    v("mls_radius_m", mls_radius_m, "m", "body models: Moving Least Squares (plane) smoothing radius (0 = none)", "thesis 4.2.3; radius: project choice");
    v("svm_c", svm_c, "-", "skeleton SVMs (one-vs-all, generic): soft-margin C, RBF on z-scored descriptors", "thesis 4.2.6; value: project choice");
    v("svm_gamma", svm_gamma, "-", "skeleton SVMs: RBF gamma (0 = 1 / features)", "project choice");
    v("generic_max_pairs", generic_max_pairs, "pairs", "generic SVM: positive (and as many negative) training pairs at most", "thesis 4.2.6; count: project choice");
  }
  /// Throws Error("reid_longterm", "<key>: ...") (defined in src/reid/longterm_options.cpp).
  void validate() const;
};

/// Frame selection of long-term re-identification (thesis 4.2.7: "we discarded the frames with at least
/// one not tracked joint", kept Kinect frames with a face near the head joint, and NiTE's impossible
/// poses "are automatically detected by our algorithm and discarded"; docs/reid-longterm.md, "Frame
/// selection"). The thresholds are project choices: the thesis gives none.
struct FrameSelectionOptions {
  /// Every joint must be Tracked (4.2.7).
  bool require_all_tracked = true;
  /// Kinect20 only (back views come mirrored, thesis A.1): how back views are dropped. "face": a frame
  /// is kept only with a face found near the head joint (the thesis's test; reid::FaceFinder, section
  /// reid_face), when the views were searched for faces (views without colour fall back to "pose");
  /// "pose": the skeleton must face the camera (max_view_angle_deg) with its feet pointing towards it.
  KinectViewCheck kinect_view_check = KinectViewCheck::Face;
  /// Kinect20, "pose" check: the skeleton's front within this angle of the direction to the camera, deg.
  double max_view_angle_deg = 70.0;
  /// Kinect20, "pose" check: the feet (ankle -> foot, mean of both) must point towards the camera by at least
  /// this much, m; a mirrored back view keeps its feet where they are, pointing away.
  double min_feet_towards_camera_m = 0.0;
  /// A knee may bend backwards (foot in front of the thigh's line) by at most this angle, deg
  /// (anatomically ~10; the trackers' foot noise, 4 cm on a 45 cm shank, adds up to ~15).
  double max_knee_hyperextension_deg = 30.0;
  /// Legs crossing: the left knee or foot at most this far to the right of the right one, m.
  double max_leg_crossing_m = 0.05;
  /// Legs interpenetrating: the two shanks (knee-foot) at least this far apart, m.
  double min_leg_gap_m = 0.02;
  /// Left and right arm (leg) lengths may differ by at most this share of the longer one.
  double max_limb_asymmetry = 0.3;
  /// Sequences: a bone may differ from its median over the sequence's accepted frames by at most
  /// this share of the median or min_length_tolerance_m, whichever is larger (the trackers' joint
  /// noise is 2-8 cm per axis: a bone between two extremity joints varies by ~6 cm at one sigma).
  double max_length_deviation = 0.25;
  double min_length_tolerance_m = 0.15;

  template <class V>
  void visit(V& v) {
    v("require_all_tracked", require_all_tracked, "-", "drop frames with a joint not Tracked", "thesis 4.2.7");
    v("kinect_view_check", kinect_view_check, "-", "Kinect20: drop back views by a face near the head joint (face) or by the skeleton's front and feet (pose)", "thesis 4.2.7 (face); pose: project choice");
    v("max_view_angle_deg", max_view_angle_deg, "deg", "Kinect20, pose check: the skeleton's front at most this far from the direction to the camera", "project choice");
    v("min_feet_towards_camera_m", min_feet_towards_camera_m, "m", "Kinect20, pose check: the feet (ankle -> foot) point towards the camera by at least this (mirrored back views fail)", "thesis A.1; value: project choice");
    v("max_knee_hyperextension_deg", max_knee_hyperextension_deg, "deg", "impossible poses: a knee bent backwards by more is rejected", "thesis 4.2.7; value: project choice");
    v("max_leg_crossing_m", max_leg_crossing_m, "m", "impossible poses: left knee/foot at most this far right of the right one", "thesis 4.2.7; value: project choice");
    v("min_leg_gap_m", min_leg_gap_m, "m", "impossible poses: the shanks at least this far apart", "thesis 4.2.7; value: project choice");
    v("max_limb_asymmetry", max_limb_asymmetry, "-", "left and right arm (leg) lengths differ by at most this share", "project choice");
    v("max_length_deviation", max_length_deviation, "-", "sequences: a bone at most this share off its median over the accepted frames", "project choice");
    v("min_length_tolerance_m", min_length_tolerance_m, "m", "sequences: ... or this far, whichever is larger", "project choice (trackers' joint noise)");
  }
  /// Throws Error("reid_frames", "<key>: ...") (defined in src/reid/longterm_select.cpp).
  void validate() const;
};

/// The face search of long-term re-identification's face baseline (thesis 4.2.7 and A.1, Fig. A.3:
/// "the search region is limited to a small neighborhood of the 2D location of the head, as provided
/// by the skeletal tracker"; Viola-Jones [119]; docs/reid-longterm.md, "Faces").
struct FaceOptions {
  /// OpenCV's frontal-face Haar cascade (Debian package opencv-data). alt2 rather than default: on the
  /// BIWI-like walking views that pass the pose test it finds 32 faces of 60 against 24, with no false
  /// face in 48 back views for either (docs/results.md, "Faces in the benchmarks").
  std::string cascade = "/usr/share/opencv4/haarcascades/haarcascade_frontalface_alt2.xml";
  /// A nominal head width that sizes the search window from the head joint's depth, m (project
  /// choice: 0.088 of a 1.8 m stature).
  double head_width_m = 0.16;
  /// The search window: a square this many head widths wide centred on the projected head joint
  /// (project choice; the thesis gives no size).
  double search_head_widths = 3.0;
  /// The window is scaled so that a head is this many pixels wide before the cascade runs (its
  /// windows start at 24 px; heads at 3.5 m are about 25 px wide in VGA; project choice).
  double scaled_head_px = 72.0;
  /// Cascade: scale step between window sizes (OpenCV's default).
  double scale_factor = 1.1;
  /// Cascade: overlapping detections needed for a face (OpenCV's default).
  int min_neighbors = 3;
  /// Cascade: smallest face, pixels of the scaled window (project choice: 30 of a 72 px head).
  int min_face_px = 30;
  /// A face counts only when its centre is at most this many head widths from the head joint
  /// (project choice).
  double max_offset_head_widths = 0.5;

  template <class V>
  void visit(V& v) {
    v("cascade", cascade, "-", "Viola-Jones frontal-face cascade file", "thesis 4.2.7 [119]; Debian opencv-data");
    v("head_width_m", head_width_m, "m", "nominal head width sizing the search window from the head joint's depth", "project choice");
    v("search_head_widths", search_head_widths, "-", "face search window: this many head widths around the projected head joint", "thesis 4.2.7, A.1; size: project choice");
    v("scaled_head_px", scaled_head_px, "px", "the window is scaled so that a head is this wide before the cascade", "project choice (cascade windows start at 24 px)");
    v("scale_factor", scale_factor, "-", "cascade: scale step between window sizes", "OpenCV default");
    v("min_neighbors", min_neighbors, "-", "cascade: overlapping detections needed for a face", "OpenCV default");
    v("min_face_px", min_face_px, "px", "cascade: smallest face in the scaled window", "project choice");
    v("max_offset_head_widths", max_offset_head_widths, "-", "a face's centre at most this many head widths from the head joint", "project choice");
  }
  /// Throws Error("reid_face", "<key>: ...") (defined in src/reid/longterm_face.cpp).
  void validate() const;
};

}  // namespace rgbd_people
