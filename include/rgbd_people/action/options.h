// Options of action recognition (thesis ch. 5, docs/actions.md).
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

/// Classifier of sequence descriptors (ActionOptions::classifier, body_classifier; thesis 5.4).
enum class ActionClassifier {
  NearestNeighbour,  ///< "nn": Euclidean nearest neighbour (thesis 5.4)
  Svm,               ///< "svm": one-vs-rest SVMs (ActionOptions::svm_kernel, svm_c)
};
template <>
struct EnumNames<ActionClassifier> {
  static constexpr std::pair<ActionClassifier, const char*> values[] = {{ActionClassifier::NearestNeighbour, "nn"},
                                                                        {ActionClassifier::Svm, "svm"}};
};

/// Kernel of the action SVMs (ActionOptions::svm_kernel).
enum class SvmKernel { Linear, Rbf };
template <>
struct EnumNames<SvmKernel> {
  static constexpr std::pair<SvmKernel, const char*> values[] = {{SvmKernel::Linear, "linear"}, {SvmKernel::Rbf, "rbf"}};
};

/// Action recognition (thesis ch. 5): 3D motion flow on coloured person clouds (5.2.1), the gridded
/// flow descriptors (5.2.2), skeleton descriptors (5.3.1), sequence classification (5.4) and online
/// action detection (beyond the thesis: its stated future work). docs/actions.md.
struct ActionOptions {
  // 3D motion flow (5.2.1)
  double voxel_size = 0.02;     ///< person clouds are voxelized at this size, m (thesis 5.2.1)
  int flow_knn = 50;            ///< K nearest neighbours in XYZ among the source points (thesis 5.2.1)
  double min_speed = 0.3;       ///< flow vectors slower than this are dropped, m/s (thesis 5.2.1)
  double isolated_speed = 0.75; ///< a moving point with no neighbour faster than this is dropped, m/s (5.2.1)
  double isolated_radius = 0.04;///< neighbourhood of that test, m (project choice: 2 voxels)
  // Grid descriptor (5.2.2)
  int grid_x = 4, grid_y = 4, grid_z = 4;
  double grid_width = 2.0;      ///< m, for a person of grid_reference_height (thesis 5.2.2)
  double grid_height = 2.3;
  double grid_depth = 1.8;
  double grid_reference_height = 1.75;
  // Sequence descriptor and classification (5.4)
  int frames = 30;              ///< frames evenly spaced in a clip (thesis 5.4)
  double pca_variance = 0.99;   ///< PCA keeps this share of the variance (thesis 5.4); 0 = no PCA
  ActionClassifier classifier = ActionClassifier::NearestNeighbour;  ///< nn (thesis 5.4) | svm
  std::string method = "sumflow";  ///< descriptor used by default (see docs/actions.md)
  double standard_height = 1.75;   ///< skeleton descriptors are scaled to this height (thesis 5.3.1), m
  bool zscore = false;          ///< z-score each per-frame feature with training-clip statistics (thesis 5.3.1; action eval turns it on for skeleton methods)
  SvmKernel svm_kernel = SvmKernel::Linear;  ///< linear | rbf (project choice)
  double svm_c = 1.0;           ///< SVM soft-margin C on standardized features (project choice)
  bool mirror_train = false;    ///< add every training clip mirrored left/right (the other hand) to the training set (project choice)
  bool mirror_test = false;     ///< average the class scores of a clip and of its mirror (project choice)
  int body_levels = 3;          ///< temporal pyramid levels of the body descriptor: 1, 2, 4, ... segments (project choice)
  ActionClassifier body_classifier = ActionClassifier::Svm;  ///< classifier of clip-level skeleton methods (body) in skeletonMethodOptions (project choice)
  double body_pca_variance = 0.0;       ///< PCA of clip-level skeleton methods in skeletonMethodOptions; 0 = none (project choice)
  // Relative geometry + Fourier temporal pyramid ("ftp", Wang et al. 2012; Vemulapalli et al. 2014)
  int ftp_levels = 2;           ///< pyramid levels: 1, 2, 4, ... segments (Vemulapalli et al. 2014: 3; 2 chosen by cross-validation on MSR Action3D's training subjects)
  bool ftp_rotations = true;    ///< also every bone pair's relative rotation (axis x angle; Vemulapalli et al. 2014's rotation part; +2.8 points of cross-validation accuracy on MSR Action3D's training subjects)
  int ftp_coefficients = 6;     ///< low-frequency Fourier coefficients kept per segment and feature (Wang et al. 2012: the low ones; 6 chosen by cross-validation on MSR Action3D's training subjects)
  double ftp_smooth = 0.0;      ///< temporal Gaussian smoothing of the joints before the features, std in frames (0 = off: smoothing 2 frames lost 3-4 points of cross-validation accuracy on MSR Action3D's training subjects)
  // Online action detection (beyond the thesis)
  double window_s = 2.0;        ///< sliding window length, s
  double window_step_s = 0.25;  ///< window step, s
  double min_score = 0.0;       ///< below this the window is "no action" (0: the no-action class decides; 0.5 lost 3 points of F1 on UTKinect)
  double min_segment_s = 2.0;   ///< shorter segments are merged into their neighbours, s (UTKinect LOPO: 1.5 / 2.5 worse)
  int smooth_windows = 13;      ///< online detection: per-class scores averaged over this many windows (1 = off; UTKinect LOPO: 9 / 17 worse)
  std::string online_method = "ftp";  ///< online detection: default descriptor (joints | dP | dO | dTOT | body | ftp; UTKinect leave-one-person-out: ftp 75.1 % frames / F1 58.6 %, body 72.9 / 59.5 %)
  double train_step_s = 2.0;    ///< online detection: training windows end every this many seconds

  template <class V>
  void visit(V& v) {
    v("voxel_size", voxel_size, "m", "person clouds voxelized at this size", "thesis 5.2.1");
    v("flow_knn", flow_knn, "-", "XYZ nearest neighbours searched before the HSV match", "thesis 5.2.1 (K = 50)");
    v("min_speed", min_speed, "m/s", "flow slower than this is dropped", "thesis 5.2.1");
    v("isolated_speed", isolated_speed, "m/s", "moving points without a neighbour this fast are dropped", "thesis 5.2.1");
    v("isolated_radius", isolated_radius, "m", "neighbourhood of the isolated-point test", "project choice (2 voxels)");
    v("grid_x", grid_x, "-", "grid cells across (x)", "thesis 5.2.2 (4x4x4)");
    v("grid_y", grid_y, "-", "grid cells vertically", "thesis 5.2.2 (4x4x4)");
    v("grid_z", grid_z, "-", "grid cells in depth", "thesis 5.2.2 (4x4x4)");
    v("grid_width", grid_width, "m", "grid width for a person of the reference height", "thesis 5.2.2");
    v("grid_height", grid_height, "m", "grid height for a person of the reference height", "thesis 5.2.2");
    v("grid_depth", grid_depth, "m", "grid depth for a person of the reference height", "thesis 5.2.2");
    v("grid_reference_height", grid_reference_height, "m", "person height the grid sizes refer to", "thesis 5.2.2");
    v("frames", frames, "-", "frames evenly spaced in a clip", "thesis 5.4");
    v("pca_variance", pca_variance, "-", "PCA keeps this share of the variance (0 = no PCA)", "thesis 5.4");
    v("classifier", classifier, "-", "nn | svm", "thesis 5.4 (nearest neighbour)");
    v("method", method, "-", "default descriptor (docs/actions.md)", "thesis 5.5; project choice");
    v("standard_height", standard_height, "m", "skeleton descriptors scaled to this height", "thesis 5.3.1");
    v("zscore", zscore, "-", "z-score per-frame features with training statistics", "thesis 5.3.1");
    v("svm_kernel", svm_kernel, "-", "linear | rbf (one-vs-rest SVMs)", "project choice");
    v("svm_c", svm_c, "-", "SVM soft-margin C on standardized features", "project choice");
    v("mirror_train", mirror_train, "-", "skeleton methods: train also on every clip mirrored left/right", "project choice");
    v("mirror_test", mirror_test, "-", "skeleton methods: average the class scores of a clip and its mirror", "project choice");
    v("body_levels", body_levels, "-", "body descriptor: temporal pyramid levels (1, 2, 4, ... segments)", "project choice");
    v("body_classifier", body_classifier, "-", "clip-level skeleton methods (body): nn | svm", "project choice");
    v("body_pca_variance", body_pca_variance, "-", "clip-level skeleton methods (body): PCA variance share (0 = none)", "project choice");
    v("ftp_levels", ftp_levels, "-", "ftp: Fourier temporal pyramid levels", "Vemulapalli et al. 2014; MSR Action3D training subjects' cross-validation");
    v("ftp_rotations", ftp_rotations, "-", "ftp: add every bone pair's relative rotation", "Vemulapalli et al. 2014; MSR Action3D training subjects' cross-validation");
    v("ftp_coefficients", ftp_coefficients, "-", "ftp: low-frequency Fourier coefficients per segment and feature", "Wang et al. 2012; MSR Action3D training subjects' cross-validation");
    v("ftp_smooth", ftp_smooth, "frames", "ftp: temporal Gaussian smoothing std of the joints (0 = off)", "MSR Action3D training subjects' cross-validation");
    v("window_s", window_s, "s", "online detection: sliding window length", "project choice (beyond the thesis)");
    v("window_step_s", window_step_s, "s", "online detection: window step", "project choice");
    v("min_score", min_score, "-", "online detection: windows scoring below this are no action", "project choice (UTKinect leave-one-person-out, docs/actions.md)");
    v("min_segment_s", min_segment_s, "s", "online detection: shorter segments are merged away", "project choice (UTKinect leave-one-person-out)");
    v("smooth_windows", smooth_windows, "-", "online detection: class scores averaged over this many windows (1 = off)", "project choice (UTKinect leave-one-person-out)");
    v("online_method", online_method, "-", "online detection: default descriptor (joints | dP | dO | dTOT | body | ftp)", "issue 23 (the clip classifier's method)");
    v("train_step_s", train_step_s, "s", "online detection: training windows end every this many seconds", "project choice");
  }
  /// Throws Error("action", "<key>: ...") (defined in src/action/options.cpp).
  void validate() const;
};

}  // namespace rgbd_people
