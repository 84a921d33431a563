// Options of re-identification (thesis ch. 4): short-term signatures, re-identification inside
// tracking, long-term body models and skeletons, frame selection and the face search.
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

/// Short-term re-identification: the Skeleton-based Person Signature (thesis 4.1) and its baselines.
struct ReidOptions {
  /// Descriptor at the joints: sift | opponent-sift | surf | orb | brisk | akaze | brief | freak (2D,
  /// thesis 4.1.4; opponent-sift is the project's: SIFT on intensity and the two opponent-colour
  /// channels), pfh | pfhrgb | fpfh | shot | shotrgb (3D, PCL) or a baseline: global-hist |
  /// local-hist | sift-keypoints (thesis 4.1.9). SIFT gave the thesis's best rank-1 (Table 4.1).
  /// Default: opponent-sift, which reaches multi-frame rank-1 100 % on the synthetic suites
  /// (docs/results.md); set "sift" for the thesis's own method.
  std::string method = "opponent-sift";
  /// R of eq. 4.1: metric radius of the descriptor around each joint, m; the pixel radius is
  /// r = f R / z (thesis 4.1.4; the thesis does not state R: project choice, swept in docs/results.md:
  /// with the background masked 0.2-0.3 m is best for SIFT on the synthetic suites).
  double radius_m = 0.3;
  /// R of the 3D descriptors (PFH, FPFH, SHOT and their colour variants): the radius of the
  /// neighbourhood on the person's cloud, m (thesis 4.1.4: a fixed metric radius; PFH's cost grows
  /// with the square of the points inside: project choice).
  double radius_3d_m = 0.10;
  /// z of eq. 4.1: "root" (the hip centre / torso depth, the target's distance) or "joint" (each joint's).
  std::string radius_depth = "root";
  /// Matching: "tj" (Tracked Joints: only joints tracked in the probe frame) or "aj" (All Joints: an
  /// untracked joint takes its tracked mirror's descriptor), thesis 4.1.5.
  std::string matching = "tj";
  /// No Hands and Feet: leave wrists, hands, ankles and feet out of the signature (thesis 4.1.9).
  bool no_hands_feet = false;
  /// 2D descriptors at the joints: pixels off the person's mask take the person's mean grey before
  /// describing, so patches over the silhouette do not describe the background (project extension;
  /// docs/reid-descriptors.md).
  bool mask_background = true;
  /// Which joint of a left/right pair a descriptor belongs to. "viewer": a skeleton whose torso front
  /// (shoulder + hip left axis x up) faces away from the camera is mirrored left/right before the
  /// descriptors are computed, so that "left" is always the joint a person facing the camera has on
  /// the left, as the Kinect SDK / NiTE trackers of the thesis's datasets label them (thesis
  /// Appendix A); descriptors of the same image side then pair up between front and back views.
  /// "skeleton": the skeleton's own sides as given. Project choice: with the project's
  /// side-agnostic estimator (the person's true sides) "skeleton" pairs a back view's left shoulder
  /// with a frontal gallery's left shoulder, patches of mirrored layout (docs/results.md).
  std::string sides = "viewer";
  /// Frames used: those with at least this many tracked joints (Table 4.1 BIWI: all frames, 10-20 tracked;
  /// IAS-Lab: all 15 tracked). 0 = every frame with a skeleton.
  int min_tracked_joints = 0;
  /// Frames with the person farther than this are not used, m (thesis 4.1.9, footnote 5).
  double max_range = 3.5;
  /// Frames with the person cut by the image's left or right border are not used (footnote 5): the
  /// person's mask may come this close to the border, px.
  int border_margin = 2;
  /// Gallery search: "brute", "index" (exact pruned search: a frame stops adding joints once it is
  /// worse than its subject's best so far; the same ranking as brute force, never slower) or "auto"
  /// (index from knn_min_gallery frames). The thesis used FLANN (4.1.9); an approximate kd-tree does
  /// not pay here (docs/reid-gallery-format.md).
  std::string search = "auto";
  int knn_min_gallery = 100;
  /// Bins per channel of the RGB colour histograms of the baselines (thesis 4.1.9 gives none: project choice).
  int hist_bins = 8;
  /// Lowe's ratio of the sift-keypoints baseline (object-recognition matching, thesis 4.1.9).
  double keypoint_ratio = 0.8;

  template <class V>
  void visit(V& v) {
    v("method", method, "-", "descriptor at the joints (sift opponent-sift surf orb brisk akaze brief freak pfh pfhrgb fpfh shot shotrgb) or baseline (global-hist local-hist sift-keypoints)", "thesis 4.1.4, Table 4.1 (sift best)");
    v("radius_m", radius_m, "m", "R of eq. 4.1: metric descriptor radius, r = f R / z pixels", "thesis eq. 4.1; R unstated: project choice (swept, docs/results.md)");
    v("radius_3d_m", radius_3d_m, "m", "R of the 3D descriptors: neighbourhood radius on the person's cloud", "thesis 4.1.4; value: project choice");
    v("radius_depth", radius_depth, "-", "z of eq. 4.1: root (the target's distance) | joint", "thesis eq. 4.1");
    v("matching", matching, "-", "tj (tracked joints of the probe) | aj (all joints, untracked replaced by the tracked mirror)", "thesis 4.1.5");
    v("no_hands_feet", no_hands_feet, "-", "leave wrists, hands, ankles and feet out (NHF)", "thesis 4.1.9");
    v("mask_background", mask_background, "-", "2D descriptors: pixels off the person's mask take the person's mean grey", "project extension (docs/reid-descriptors.md)");
    v("sides", sides, "-", "viewer (skeletons facing away mirrored: the trackers' image-side labels) | skeleton (sides as given)", "thesis Appendix A (trackers' convention); project choice (measured, docs/results.md)");
    v("min_tracked_joints", min_tracked_joints, "joints", "frames with fewer tracked joints are not used (0 = all)", "thesis 4.1.9, Fig. 4.3");
    v("max_range", max_range, "m", "frames with the person farther than this are not used", "thesis 4.1.9, footnote 5");
    v("border_margin", border_margin, "px", "frames with the person's mask this close to the left/right border are not used", "thesis 4.1.9, footnote 5");
    v("search", search, "-", "gallery nearest neighbour: auto | brute | index (exact pruned search)", "thesis 4.1.9 (FLANN); project choice (measured)");
    v("knn_min_gallery", knn_min_gallery, "frames", "auto search uses the pruned index from this gallery size", "project choice (measured)");
    v("hist_bins", hist_bins, "-", "bins per channel of the colour-histogram baselines", "thesis 4.1.9; count: project choice");
    v("keypoint_ratio", keypoint_ratio, "-", "Lowe's ratio of the sift-keypoints baseline", "Lowe 2004; thesis 4.1.9");
  }
  /// Throws Error("reid: <key>: ...") (defined in src/reid/options.cpp).
  void validate() const;
};

/// Re-identification inside tracking (beyond the thesis: its stated future work, 4.3): a new track is
/// compared with the tracks lost recently and takes the id of the one it matches.
struct ReidTrackOptions {
  /// `rgbd-people track` links tracks by default when this is on (or with --reid); the library's
  /// TrackingPipeline does not use it (the linker is a separate stage, docs/tracking.md).
  bool enabled = false;
  /// A new track is decided after this many frames with a usable signature (multi-frame voting, 4.1.8).
  int min_frames = 5;
  /// Lost tracks are candidates for this long, s.
  double max_lost_age = 60.0;
  /// Signatures kept per track in the gallery of lost tracks (the latest ones, every gallery_stride-th frame).
  int gallery_frames = 30;
  int gallery_stride = 3;
  /// Share of the new track's votes the best lost track must get.
  double vote_fraction = 0.6;
  /// Largest mean signature distance accepted, in the method's own units (0 = no limit).
  double max_distance = 0.0;
  /// A lost track whose last position is farther from the new track's first one than
  /// max_speed x the time between them cannot be the same person, m/s.
  double max_speed = 2.5;
  /// A new track that could still be linked (a candidate exists, not decided yet) is reported as New
  /// (held back from the output) for at most this long after its first frame, s, so that a link
  /// does not change a reported id (two ID switches instead of one). 0 = never held.
  double hold_time = 0.0;

  template <class V>
  void visit(V& v) {
    v("enabled", enabled, "-", "re-identify new tracks against recently lost ones", "thesis 4.3 (future work); project choice");
    v("min_frames", min_frames, "frames", "usable frames of a new track before it is decided", "thesis 4.1.8 (voting); project choice");
    v("max_lost_age", max_lost_age, "s", "how long a lost track stays a candidate", "project choice");
    v("gallery_frames", gallery_frames, "frames", "signatures kept per track", "project choice");
    v("gallery_stride", gallery_stride, "frames", "one signature kept every this many frames", "project choice");
    v("vote_fraction", vote_fraction, "-", "share of the new track's votes the chosen lost track needs", "project choice");
    v("max_distance", max_distance, "-", "largest mean signature distance accepted (0 = none)", "project choice (calibrated on ktp-like)");
    v("max_speed", max_speed, "m/s", "lost tracks farther than max_speed x elapsed time are not candidates", "project choice");
    v("hold_time", hold_time, "s", "an undecided new track with candidates is held back (reported New) this long at most", "project choice (measured on ktp-like: 0 is best)");
  }
  /// Throws Error("reid_track: <key>: ...") (defined in src/reid/options.cpp).
  void validate() const;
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
  std::string orientations = "tracker";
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
  std::string kinect_view_check = "face";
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
