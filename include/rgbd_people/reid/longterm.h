// Long-term re-identification (thesis 4.2, docs/reid-longterm.md): body segmentation from the
// skeleton, transformation of a person's cloud to a standard pose, Point Cloud Matching (rough
// alignment, ICP, fitness), the skeleton descriptor of 4.2.4 with its classifiers (nearest neighbour,
// one-vs-all SVMs, the Generic SVM of 4.2.6) and the combination of eq. 4.11.
//
// Clouds are plain lists of points (metres) in the skeleton's frame (the camera optical frame for a
// tracker's skeleton); the standard pose lives in the person's standard frame (see StandardPose).
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "rgbd_people/core/ground_plane.h"
#include "rgbd_people/core/intrinsics.h"
#include "rgbd_people/reid/longterm_options.h"
#include "rgbd_people/core/skeleton.h"
#include "rgbd_people/reid/signature.h"

namespace rgbd_people::reid {

using Cloud = std::vector<Eigen::Vector3f>;

// ---- body links and segmentation (thesis 4.2.3, Fig. 4.9 a) -------------------------------------

/// One body link: a segment between two joints. Links are Skeleton::bones(set) in their order, then
/// the two fictitious hip-to-shoulder links of 4.2.3 (left, then right).
struct BodyLink {
  int parent = 0;           ///< joint the link starts at (the bone's parent)
  int child = 0;            ///< joint the link ends at; a bone's orientation is the child joint's
  bool torso = false;       ///< moves with the root joint (footnote 9: torso links share its orientation)
  bool fictitious = false;  ///< one of the two hip-to-shoulder links
};

/// The links of a joint set: 19 bones + 2 fictitious = 21 (Kinect20), 14 + 2 = 16 (Nite15). Torso
/// links: HipCenter-Spine, Spine-ShoulderCenter, ShoulderCenter-Shoulder, HipCenter-Hip and the
/// fictitious ones (Kinect20); Torso-Neck, Neck-Shoulder, Torso-Hip and the fictitious ones (Nite15).
const std::vector<BodyLink>& bodyLinks(JointSet set);

/// The reference joint of the rough alignment and of the torso's orientation is reid::rootJoint
/// (reid/signature.h): HipCenter (Kinect20), Torso (Nite15).

/// Distance from p to the segment a-b (to a when a == b).
double pointSegmentDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b);

/// Body segmentation: the index into bodyLinks(set) of the link nearest to each point
/// (point-to-segment distance), or -1 for a non-finite point or one farther than
/// options.max_link_distance_m from every usable link. A link is usable when both its joints are
/// finite and not NotTracked. Throws Error("reid::segmentBody", ...) for a skeleton with a non-finite
/// root or no usable link.
std::vector<int> segmentBody(const Cloud& points, const Skeleton& skeleton, const LongTermReidOptions& options);

// ---- standard pose (thesis 4.2.3, eqs. 4.9-4.10) -------------------------------------------------

/// The skeleton with a link orientation at every joint: with options.orientations == "tracker" the
/// joints that have one keep it (unless its y axis is more than options.max_orientation_error_deg
/// off the bone) and the others get one computed from the positions; with "bones"
/// every joint gets the computed one. Computed orientations follow the trackers' convention
/// (docs/conventions.md): the root's frame has y up (root -> neck/shoulder centre), x to the
/// person's left (right hip -> left hip, made orthogonal) and z = x cross y forward; a link's frame
/// has y along the bone (parent -> joint) and z towards the root's forward (its up for the foot links),
/// made orthogonal. Throws Error("reid::withLinkOrientations", ...) for a non-finite joint.
Skeleton withLinkOrientations(const Skeleton& skeleton, const LongTermReidOptions& options);

/// A person's standard pose. The standard frame: origin at the root joint, axes those of the root's
/// link frame in the standard pose: x to the person's left, y up, z forward. Link orientations
/// (Q_s of eq. 4.9) are the same for everybody (a frontal rest pose, standardLinkOrientations); link
/// lengths and the torso's shape are the person's, taken from one valid frame and kept fixed.
struct StandardPose {
  JointSet set = JointSet::Kinect20;
  std::vector<Eigen::Vector3d> joints;     ///< joint positions in the standard frame (root at 0)
  std::vector<Eigen::Quaterniond> links;   ///< Q_s per joint: orientation of the link ending there

  /// From a valid frame: bone lengths |child - parent| of `reference`, the torso joints (those on
  /// torso links) placed as they are in the reference's root frame. Throws
  /// Error("reid::StandardPose", ...) for a non-finite joint or a bone shorter than 1 cm.
  static StandardPose fromSkeleton(const Skeleton& reference, const LongTermReidOptions& options);
};

/// Q_s of every joint of a set (identity at the root and the torso/head joints; limbs hang down, arms
/// turned out by options.arm_abduction_deg, legs by leg_abduction_deg, feet forward and down by
/// foot_pitch_deg), with the link frame convention of withLinkOrientations.
std::vector<Eigen::Quaterniond> standardLinkOrientations(JointSet set, const LongTermReidOptions& options);

/// The rigid transform of eq. 4.10 for a link: p' = T_s + R (p - T_c), R = Q_s Q_c^-1 (eq. 4.9), T_c /
/// T_s the link's parent joint in the current frame / in the standard pose; torso links use the
/// root's orientation and position. `current` must have orientations (withLinkOrientations).
Eigen::Isometry3d linkTransform(const Skeleton& current, const StandardPose& standard, std::size_t link);

/// Transformation to the standard pose: every point with a label (segmentBody) moved by its link's
/// transform; points with label -1 are dropped. `kept_labels`, when given, receives the labels of the
/// returned points. Throws Error("reid::toStandardPose", ...) when the sizes or joint sets differ.
Cloud toStandardPose(const Cloud& points, const std::vector<int>& labels, const Skeleton& current,
                     const StandardPose& standard, const LongTermReidOptions& options,
                     std::vector<int>* kept_labels = nullptr);

/// The ablation without the standard pose (the rough alignment alone): every finite point moved
/// rigidly into the root's frame, p' = Q_root^-1 (p - T_root).
Cloud toRootFrame(const Cloud& points, const Skeleton& current, const LongTermReidOptions& options);

// ---- Point Cloud Matching (thesis 4.2.3, eqs. 4.7-4.8) -------------------------------------------

/// Voxel grid filter: one point per occupied cube of side `voxel` (the centroid of its points), in
/// the order of the cubes' first points. voxel <= 0 returns the finite points unchanged.
Cloud voxelGrid(const Cloud& points, double voxel);

/// A model cloud indexed for exact nearest-neighbour queries (a uniform grid of cells).
class CloudModel {
 public:
  CloudModel();
  /// Throws Error("reid::CloudModel", ...) for an empty cloud, a non-finite point or a cell <= 0.
  CloudModel(Cloud points, double cell);
  ~CloudModel();
  CloudModel(const CloudModel&);
  CloudModel& operator=(const CloudModel&);
  CloudModel(CloudModel&&) noexcept;
  CloudModel& operator=(CloudModel&&) noexcept;

  const Cloud& points() const;
  bool empty() const;
  /// Index of the model point nearest to q and its distance (exact); when no model point lies within
  /// `max_distance`, {kNone, +inf} (the bound makes far queries O(1)).
  std::pair<std::size_t, float> nearest(const Eigen::Vector3f& q,
                                        float max_distance = std::numeric_limits<float>::infinity()) const;
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  /// Indices of the model points within `radius` of q (any order), into `out` (cleared first).
  void withinRadius(const Eigen::Vector3f& q, float radius, std::vector<std::size_t>& out) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Fitness of eq. 4.7-4.8 as the thesis's text defines it: the MEAN distance of the points of
/// `test` to their nearest model point (0 when test is contained in the model). With
/// `max_distance` > 0 a point contributes at most max_distance (options.fitness_max_distance_m in
/// matchCloud). Throws Error("reid::fitness", ...) for an empty model or test cloud.
double fitness(const Cloud& test, const CloudModel& model, double max_distance = 0.0);

struct MatchResult {
  double fitness = 0;                                      ///< eq. 4.7 after the ICP refinement
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();  ///< applied to the test cloud
  int iterations = 0;
  std::size_t points = 0;                                  ///< test points after the voxel grid
};

/// Point Cloud Matching of a test cloud with a model, both already roughly aligned (both in the
/// standard frame, or both in the root frame for the ablation): the test cloud is voxel-gridded
/// (options.test_voxel_m), registered with point-to-point ICP (options.icp_*: an evenly spaced
/// subset of at most icp_max_points points, pairs within icp_max_correspondence_m) and scored by
/// fitness() of all its points with options.fitness_max_distance_m.
MatchResult matchCloud(const Cloud& test, const CloudModel& model, const LongTermReidOptions& options);

/// matchCloud against every model; the fitness per model (classification: the minimum). The test
/// cloud is voxel-gridded once. With refine_best > 0 (a cascade, project extension for speed): every
/// model first gets the bounded fitness of the ICP's point subset as roughly aligned (no ICP), and only
/// the refine_best models with the lowest such scores are refined by matchCloud; the others keep that
/// rough score (rank-1 is unchanged whenever the true model is among the refined ones).
std::vector<double> matchAll(const Cloud& test, const std::vector<CloudModel>& models,
                             const LongTermReidOptions& options, std::size_t refine_best = 0);

// ---- body models (thesis 4.2.3, "Creation of Human Body Models") ------------------------------

/// A body model: its points in the person's standard frame and the body link of each point (an
/// index into bodyLinks(set)).
struct BodyModel {
  JointSet set = JointSet::Kinect20;
  Cloud points;
  std::vector<int> labels;
};

/// A person's body model built from the frames of a sequence, each already transformed to the
/// person's standard pose: the first frame is taken as it is; every later frame's body parts (each
/// limb link; the torso links together as one rigid part) are registered to the same part of the
/// model built so far by a local point-to-point ICP (options.model_part_icp_iterations; parts with
/// fewer than model_part_min_points points, and corrections larger than icp_max_correspondence_m
/// or 20 degrees, are left as the warp placed them), merged, and the union is voxel-gridded
/// (model_voxel_m; each voxel keeps its points' majority label). finish() smooths the result by MLS
/// (mls_radius_m). 180-degree models come from frontal frames only (Kinect-like skeletons), 360-degree
/// ones from all frames (NiTE-like): which frames to add is the caller's choice.
class BodyModelBuilder {
 public:
  /// Throws Error("reid_longterm", ...) for invalid options.
  BodyModelBuilder(JointSet set, const LongTermReidOptions& options);
  /// standard_points / labels: toStandardPose's output and kept labels (indices into
  /// bodyLinks(set); -1 points are skipped). Throws Error("reid::BodyModelBuilder", ...) for
  /// mismatched sizes or labels out of range.
  void add(const Cloud& standard_points, const std::vector<int>& labels);
  std::size_t frames() const { return frames_; }
  const Cloud& points() const { return points_; }      ///< the merged, voxel-gridded cloud so far
  const std::vector<int>& labels() const { return labels_; }
  /// The model: points() smoothed by MLS. Throws when no frame was added.
  Cloud finish() const;
  /// finish() with labels() and the joint set.
  BodyModel model() const;

 private:
  JointSet set_;
  LongTermReidOptions options_;
  Cloud points_;
  std::vector<int> labels_;
  std::size_t frames_ = 0;
};

/// Moving Least Squares smoothing of order 1: every point with at least 5 neighbours within
/// `radius` is projected onto the least-squares plane of its neighbourhood (radius 0: unchanged).
/// Throws Error("reid::smoothMls", ...) for a negative or non-finite radius.
Cloud smoothMls(const Cloud& points, double radius);

/// The colour of a body link in saved and rendered models (BGR; left parts warm, right parts cool).
cv::Vec3b bodyLinkColor(JointSet set, int link);

/// A picture of a model: three orthographic views side by side (front, the person's left side,
/// back), each `size` x `size` pixels, points splatted with a depth buffer in their link's colour,
/// shaded by depth. Throws Error("reid::renderBodyModel", ...) for an empty model or size < 32.
cv::Mat renderBodyModel(const BodyModel& model, int size = 400);

// ---- frame selection (thesis 4.2.7) ----------------------------------------------------------------

/// Which frames are used (thesis 4.2.7): the thresholds are the parameter table's section
/// reid_frames (reid/longterm_options.h).
using FrameSelectionOptions = rgbd_people::FrameSelectionOptions;

struct FrameVerdict {
  bool ok = false;
  std::string reason;  ///< why the frame was rejected (empty when ok)
};

/// What a face search near the head joint (FaceFinder) gave for a frame.
enum class FaceCheck : std::uint8_t {
  NotSearched,  ///< no colour image, or no search made
  Found,
  Missing
};

/// One frame on its own: every joint tracked; every NiTE bone (Kinect20 converted) within a human
/// range; left/right limbs of similar length; hips not flipped against the shoulders; legs neither
/// crossed nor interpenetrating; knees not bent backwards. Kinect20 skeletons also must not be a
/// (mirrored) back view: with options.kinect_view_check "face" and a searched frame, a face must have
/// been found near the head joint (thesis 4.2.7); otherwise ("pose", or `face` NotSearched) the
/// skeleton must face the camera (which sits at the origin of the skeleton's frame) with the feet
/// pointing towards it.
FrameVerdict frameVerdict(const Skeleton& skeleton, const FrameSelectionOptions& options = {},
                          FaceCheck face = FaceCheck::NotSearched);

/// frameVerdict of every frame of a sequence (faces[i]: frame i's face search; empty = none searched),
/// then the accepted frames whose bone lengths differ from the sequence's median (over the accepted
/// frames, when at least 3) by more than max_length_deviation. Throws Error("reid::selectFrames", ...)
/// when `faces` is neither empty nor of the sequence's size.
std::vector<FrameVerdict> selectFrames(const std::vector<Skeleton>& sequence, const FrameSelectionOptions& options = {},
                                       const std::vector<FaceCheck>& faces = {});

// ---- faces (thesis 4.2.7, A.1: the face baseline) ------------------------------------------------

/// Viola-Jones face detection guided by the skeleton (thesis A.1, Fig. A.3): the face is searched in
/// a square window of options.search_head_widths nominal head widths around the head joint's
/// projection only, scaled so that a head is options.scaled_head_px wide. Not thread-safe (the
/// cascade keeps state): one FaceFinder per thread.
class FaceFinder {
 public:
  /// Loads options.cascade. Throws Error("reid_face", ...) for invalid options and Error(<cascade
  /// path>, ...) when the file is missing or not a cascade.
  explicit FaceFinder(const FaceOptions& options);
  ~FaceFinder();
  FaceFinder(FaceFinder&&) noexcept;
  FaceFinder& operator=(FaceFinder&&) noexcept;

  /// The search window (image pixels, clipped to the image; empty when the head joint is behind the
  /// camera or projects outside the image) for a head joint at `head` (colour camera frame, m).
  cv::Rect window(const Eigen::Vector3d& head, const Intrinsics& intrinsics, cv::Size image) const;
  /// The face nearest the head joint's projection, in image pixels, when the cascade finds one in the
  /// window within options.max_offset_head_widths of it; an empty rect otherwise. `bgr`: CV_8UC3.
  /// Throws Error("reid::FaceFinder", ...) for another image type.
  cv::Rect find(const cv::Mat& bgr, const Intrinsics& intrinsics, const Eigen::Vector3d& head);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The face descriptor (the project's method: the thesis's regression-forest fiducial detector [31]
/// and its SURF are not available): the face box resampled to 64 x 64 grey pixels; at 10 fixed
/// fiducial places of the box (eye corners 4, nostrils 2, mouth corners 2, upper and lower lip; the
/// mean layout of a frontal face) a HOG block of 16 x 16 pixels (2 x 2 cells of 8, 9 orientation
/// bins, L2-Hys; OpenCV's HOGDescriptor); then the mean BGR of the left cheek and of the left eye
/// region / 255 (skin and brow tones): 10 x 36 + 6 = 366 values. Throws
/// Error("reid::faceDescriptor", ...) for a colour image that is not CV_8UC3 or a box not inside it.
constexpr std::size_t kFaceDescriptorSize = 10 * 36 + 6;
std::vector<double> faceDescriptor(const cv::Mat& bgr, const cv::Rect& face);

// ---- skeleton descriptor (thesis 4.2.4) -----------------------------------------------------------

constexpr std::size_t kSkeletonFeatureCount = 13;
using SkeletonDescriptor = std::array<double, kSkeletonFeatureCount>;

/// The 13 features a-m of 4.2.4, on the skeleton's NiTE joints (a Kinect20 skeleton is converted,
/// Skeleton::toJointSet): a head height, b neck height, c |neck - left shoulder|, d |neck - right
/// shoulder|, e |torso - right shoulder|, f right arm |shoulder - elbow| + |elbow - hand|, g left arm,
/// h right upper leg |hip - knee|, i left upper leg, j torso length |neck - mid-hip| (mid-hip = mean of
/// the hips), k |right hip - left hip|, l = j / h, m = j / i. Heights are up . p + offset (the ground
/// plane in the skeleton's frame, |up| = 1). Throws Error("reid::skeletonDescriptor", ...) for a
/// non-finite joint, a non-unit normal or a zero upper-leg length.
SkeletonDescriptor skeletonDescriptor(const Skeleton& skeleton, const Eigen::Vector3d& up, double offset);
SkeletonDescriptor skeletonDescriptor(const Skeleton& skeleton, const GroundPlane& ground);

/// Classifiers of 4.2.6. All give, for a test descriptor, one distance per training subject (in
/// the ascending order of subjects()); the smallest wins.
class SkeletonClassifier {
 public:
  virtual ~SkeletonClassifier() = default;
  const std::vector<int>& subjects() const { return subjects_; }
  virtual std::vector<double> distances(const SkeletonDescriptor& test) const = 0;

 protected:
  std::vector<int> subjects_;
};

/// Nearest neighbour on the Euclidean distance: d_skel^i = the smallest distance to a descriptor of
/// subject i. Throws Error("reid::SkeletonNearestNeighbour", ...) for no data or mismatched sizes.
class SkeletonNearestNeighbour : public SkeletonClassifier {
 public:
  SkeletonNearestNeighbour(std::vector<SkeletonDescriptor> descriptors, std::vector<int> labels);
  std::vector<double> distances(const SkeletonDescriptor& test) const override;

 private:
  std::vector<SkeletonDescriptor> x_;
  std::vector<int> label_index_;
};

/// A binary soft-margin SVM with an RBF kernel, trained by SMO (the project's: the reid room has no
/// OpenCV ml). decision(x) > 0 means the positive class.
class RbfSvm {
 public:
  RbfSvm() = default;
  /// rows: samples (all of one length); y: +1 / -1. Throws Error("reid::RbfSvm", ...) for empty or
  /// mismatched data, labels other than +-1, one class only, or C, gamma <= 0.
  void train(const std::vector<std::vector<double>>& rows, const std::vector<int>& y, double c, double gamma);
  double decision(const std::vector<double>& x) const;
  std::size_t supportVectors() const { return sv_.size(); }

 private:
  friend class OneVsAllSvm;  // trains its machines on one shared kernel matrix
  std::vector<std::vector<double>> sv_;
  std::vector<double> coef_;  // alpha_i y_i
  double b_ = 0, gamma_ = 1;
};

/// One-vs-all RBF SVMs (one per subject, its rows positive, the others' negative) on z-scored rows
/// of any fixed length (faces, face + skeleton; options.svm_c, svm_gamma with 0 = 1 / length):
/// distance = -decision value, per subject in ascending order. Throws Error("reid::OneVsAllSvm", ...)
/// for no data, mismatched sizes or lengths, a non-finite value or fewer than two subjects.
class OneVsAllSvm {
 public:
  OneVsAllSvm(const std::vector<std::vector<double>>& rows, const std::vector<int>& labels,
              const LongTermReidOptions& options);
  const std::vector<int>& subjects() const { return subjects_; }
  std::vector<double> distances(const std::vector<double>& test) const;

 private:
  std::vector<int> subjects_;
  std::vector<double> mean_, scale_;
  std::vector<RbfSvm> svms_;
};

/// One-vs-all SVMs (OneVsAllSvm) on the skeleton descriptors.
class SkeletonOneVsAllSvm : public SkeletonClassifier {
 public:
  SkeletonOneVsAllSvm(const std::vector<SkeletonDescriptor>& descriptors, const std::vector<int>& labels,
                      const LongTermReidOptions& options);
  std::vector<double> distances(const SkeletonDescriptor& test) const override;

 private:
  std::unique_ptr<OneVsAllSvm> svm_;
};

/// The Generic SVM (eqs. 4.12-4.13): one SVM that tells whether |d1 - d2| comes from the same person;
/// a test descriptor takes, per subject, the highest confidence over that subject's descriptors
/// (distance = -confidence). New people are added without retraining (add()).
class SkeletonGenericSvm : public SkeletonClassifier {
 public:
  /// Trains on pairs of `descriptors` (at least two subjects, one with two descriptors); the
  /// descriptors also form the gallery.
  SkeletonGenericSvm(const std::vector<SkeletonDescriptor>& descriptors, const std::vector<int>& labels,
                     const LongTermReidOptions& options);
  /// Adds gallery descriptors (of new or known subjects) without retraining.
  void add(const std::vector<SkeletonDescriptor>& descriptors, const std::vector<int>& labels);
  std::vector<double> distances(const SkeletonDescriptor& test) const override;
  /// The SVM's confidence that two descriptors are of the same person.
  double sameness(const SkeletonDescriptor& a, const SkeletonDescriptor& b) const;

 private:
  SkeletonDescriptor scale_{};
  RbfSvm svm_;
  std::vector<SkeletonDescriptor> x_;
  std::vector<int> label_index_;
};

/// Eq. 4.11: d^i = f_ICP^i * d_skel^i per training subject. Throws Error("reid::combineDistances",
/// ...) when the sizes differ.
std::vector<double> combineDistances(const std::vector<double>& fitness, const std::vector<double>& skeleton);

/// Index of the smallest value (the classification), -1 for an empty list.
int argmin(const std::vector<double>& values);

}  // namespace rgbd_people::reid
