// Options of the project's own skeletal tracker and of its training (docs/skeleton.md).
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

/// The project's own skeletal tracker (issue 10, docs/skeleton.md; beyond the thesis, which used the
/// Kinect SDK and NiTE, Appendix A): per-pixel body-part classification of the person's depth pixels
/// with a randomized decision forest on depth-difference features (Shotton et al., CVPR 2011), joint
/// proposals by mean shift, skeleton assembly with bone-length constraints, temporal smoothing and a
/// front/back stage. "Shotton" below is that paper.
struct SkeletonOptions {
  /// Forest model file; empty = the shipped models/skeleton_forest.rgbf (pose::defaultModelPath()).
  std::string model;
  /// The person's depth is resampled so that the focal length is this (the forest was trained at
  /// QVGA Kinect intrinsics; depth-difference offsets are in pixel x metre units), px.
  double focal_px = 262.5;
  /// Classify every stride-th pixel in x and y of the resampled person crop (Shotton: subsampled).
  int stride = 2;
  /// Trees of the model used (0 = all).
  int trees = 0;
  /// Depth given to probes that fall off the person mask or on missing depth (Shotton: a large constant), m.
  double background_depth = 10.0;
  /// Mean shift: Gaussian bandwidth on the world surface, m (Shotton: b_c about 0.065 m).
  double meanshift_bandwidth = 0.065;
  /// Pixels with a class probability below this do not vote for that class's joint (Shotton: lambda_c 0.14).
  double prob_threshold = 0.14;
  /// Modes kept per joint (the assembly picks among them).
  int max_proposals = 3;
  /// A joint whose best mode has less weight than this fraction of the person's median joint weight is
  /// Inferred (predicted from the bones / the previous frame), not Tracked.
  double tracked_min_weight = 0.1;
  /// A bone deviating more than this fraction from the person's expected length rejects the mode.
  double bone_tolerance = 0.3;
  /// Last stage: a bone shorter / longer than these multiples of its expected length (the person's
  /// running median or the standard body of the height) is brought to the nearest bound along its
  /// direction, its end joint (and the limb below it) moved with it and marked Inferred, so that no
  /// output has an impossible pose.
  double min_bone_ratio = 0.6;
  double max_bone_ratio = 1.6;
  /// Temporal smoothing: constant-velocity Kalman filter per joint; innovations farther than the gate
  /// restart the joint, m. 0 disables smoothing.
  double smoothing_gate_m = 0.3;
  double smoothing_process_noise = 2.0;   ///< acceleration std, m/s^2
  double smoothing_measurement_noise = 0.03;  ///< joint measurement std, m
  /// Front/back: frames of consistent evidence needed before the facing hypothesis switches (used only
  /// without side_agnostic).
  int facing_hysteresis = 5;
  /// Side-agnostic proposals: each left/right pair of classes is merged (probabilities summed) before the
  /// mean shift, and the sides are assigned afterwards from the person's heading (the forest's left/right
  /// evidence over all pixels, the walking direction, the previous frames) and the bone lengths.
  bool side_agnostic = true;
  /// Heading evidence: a pixel's left-minus-right probability votes with tanh(lateral offset / this), m.
  double heading_scale_m = 0.08;
  /// Heading evidence of the previous frames kept per frame (30 Hz; dt-scaled), in [0, 1).
  double heading_decay = 0.85;
  /// Weight of the walking direction (people walk forward; speed > 0.3 m/s) in the heading evidence.
  double heading_velocity_weight = 0.3;
  /// A person whose tracked state is older than this is forgotten (a new person then), s.
  double forget_after = 1.0;
  /// Person mask from a detection (pose/person_mask.h): depth pixels inside the detection's box whose
  /// point lies within this horizontal radius of the person's position and above the floor band, m.
  double mask_radius_m = 0.45;
  double mask_floor_band_m = 0.04;

  template <class V>
  void visit(V& v) {
    v("model", model, "-", "forest model file (empty = shipped models/skeleton_forest.rgbf)", "project (issue 10)");
    v("focal_px", focal_px, "px", "depth resampled to this focal length before classification", "Shotton et al. 2011 (QVGA Kinect depth)");
    v("stride", stride, "px", "classify every stride-th pixel of the resampled crop", "Shotton et al. 2011 (subsampling); value project choice (speed)");
    v("trees", trees, "-", "trees of the model used (0 = all)", "Shotton et al. 2011 (3 trees)");
    v("background_depth", background_depth, "m", "depth of probes off the person or on missing depth", "Shotton et al. 2011 (large constant b)");
    v("meanshift_bandwidth", meanshift_bandwidth, "m", "mean-shift bandwidth of the joint proposals", "Shotton et al. 2011 (b_c ~ 0.065 m)");
    v("prob_threshold", prob_threshold, "-", "pixels below this class probability do not vote for the joint", "Shotton et al. 2011 (lambda_c = 0.14)");
    v("max_proposals", max_proposals, "-", "mean-shift modes kept per joint", "project choice");
    v("tracked_min_weight", tracked_min_weight, "-", "joint Tracked when its mode weighs at least this x the median joint weight", "project choice");
    v("bone_tolerance", bone_tolerance, "-", "largest relative bone-length deviation of an accepted mode", "project choice");
    v("min_bone_ratio", min_bone_ratio, "-", "output bones shorter than this x expected are lengthened (end joint Inferred)", "project choice (issue 10: no impossible poses)");
    v("max_bone_ratio", max_bone_ratio, "-", "output bones longer than this x expected are shortened (end joint Inferred)", "project choice (issue 10: no impossible poses)");
    v("smoothing_gate_m", smoothing_gate_m, "m", "per-joint Kalman gate (0 = no smoothing)", "project choice");
    v("smoothing_process_noise", smoothing_process_noise, "m/s^2", "per-joint constant-velocity acceleration std", "project choice");
    v("smoothing_measurement_noise", smoothing_measurement_noise, "m", "per-joint measurement std", "project choice");
    v("facing_hysteresis", facing_hysteresis, "frames", "consistent frames before the front/back hypothesis switches (without side_agnostic)", "project choice");
    v("side_agnostic", side_agnostic, "-", "merge left/right classes before the proposals; sides from the heading and the bones", "project choice (issue 10: forest left/right confusion)");
    v("heading_scale_m", heading_scale_m, "m", "heading evidence: lateral offset scale of a pixel's left-minus-right vote", "project choice");
    v("heading_decay", heading_decay, "-", "heading evidence kept from the previous frame (per 1/30 s)", "project choice");
    v("heading_velocity_weight", heading_velocity_weight, "-", "weight of the walking direction in the heading", "project choice");
    v("forget_after", forget_after, "s", "a person unseen this long starts afresh", "project choice");
    v("mask_radius_m", mask_radius_m, "m", "person mask: horizontal radius around the detection", "project choice");
    v("mask_floor_band_m", mask_floor_band_m, "m", "person mask: points this close to the floor are not the person", "project choice (thesis 3.3.1 ground removal)");
  }
  /// Throws Error("skeleton", "<key>: ...") (defined in src/pose/options.cpp).
  void validate() const;
};

/// Training of the skeletal tracker's forest (`rgbd-people skeleton train`): data generated by the
/// synthetic world from a seed, bounded in time (issue 10: about 30 minutes on this machine).
struct SkeletonTrainOptions {
  int images = 10000;          ///< rendered person crops
  int pixels_per_image = 150;  ///< body pixels sampled per crop and tree (Shotton: 2000 per image)
  int trees = 3;               ///< Shotton: 3
  int max_depth = 20;          ///< Shotton: 20
  int candidate_features = 1000;   ///< features tried per node (Shotton: 2000)
  int candidate_thresholds = 32;   ///< thresholds tried per feature (Shotton: 50)
  double max_offset = 65.0;    ///< largest probe offset, px x m at focal_px (Shotton: 129 at VGA)
  int min_samples_leaf = 100;  ///< a node with fewer pixels becomes a leaf
  double min_gain = 0.01;      ///< a split gaining less entropy (bits) makes a leaf
  double budget_minutes = 30.0;  ///< pixels per tree shrink when the calibration predicts more
  int threads = 2;
  /// Body ids of the training people start here (the evaluation suites use ids below it).
  int first_body_id = 10000;

  template <class V>
  void visit(V& v) {
    v("images", images, "-", "rendered person crops for training", "project choice (budget, issue 10)");
    v("pixels_per_image", pixels_per_image, "-", "body pixels sampled per crop and tree", "Shotton et al. 2011 (2000); project choice (budget)");
    v("trees", trees, "-", "trees of the forest", "Shotton et al. 2011");
    v("max_depth", max_depth, "-", "deepest tree level", "Shotton et al. 2011");
    v("candidate_features", candidate_features, "-", "depth features tried per node", "Shotton et al. 2011 (2000); halved for the budget");
    v("candidate_thresholds", candidate_thresholds, "-", "thresholds tried per feature", "Shotton et al. 2011 (50)");
    v("max_offset", max_offset, "px m", "largest probe offset at focal_px", "Shotton et al. 2011 (129 px m at VGA)");
    v("min_samples_leaf", min_samples_leaf, "-", "nodes with fewer pixels become leaves", "project choice (model size)");
    v("min_gain", min_gain, "bits", "smallest information gain of a split", "project choice");
    v("budget_minutes", budget_minutes, "min", "training time bound; pixels per tree shrink to fit", "issue 10 (about 30 minutes)");
    v("threads", threads, "-", "training threads (the result does not depend on it)", "project choice (2 cores)");
    v("first_body_id", first_body_id, "-", "body ids of training people start here (evaluation uses lower ids)", "project choice");
  }
  /// Throws Error("skeleton_train", "<key>: ...") (defined in src/pose/train_options.cpp).
  void validate() const;
};

}  // namespace rgbd_people
