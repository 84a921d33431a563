// Short-term re-identification (thesis 4.1): one person in one frame (PersonView), its
// Skeleton-based Person Signature (SPS, eqs. 4.2-4.4) and the extractors that compute it.
// docs/reid.md describes the methods; ReidOptions (reid/options.h, section `reid`) their defaults.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>
#include <opencv2/core/matx.hpp>

#include "rgbd_people/core/frame.h"
#include "rgbd_people/core/skeleton.h"

namespace rgbd_people {
struct ReidOptions;       // reid/options.h
struct ReidTrackOptions;  // reid/options.h
}  // namespace rgbd_people

namespace rgbd_people::reid {

/// One person in one frame. The frame's images are shared (cv::Mat reference counting), not copied.
struct PersonView {
  Frame frame;          ///< colour (BGR) registered to depth, depth (m), intrinsics, stamp
  cv::Mat mask;         ///< CV_8U, 0/255, depth-image size: the person's pixels
  Skeleton skeleton;    ///< camera optical frame, with the skeletal tracker's joint states
  int person = -1;      ///< subject id (gallery: the label; probe: the truth, -1 when unknown)
  int sequence = -1;    ///< sequence (probe: the unit of multi-frame voting, thesis 4.1.8)
};

/// How two signatures of a method are compared (thesis 4.1.7 and 4.1.9).
enum class Metric {
  L2,             ///< real-valued descriptors: Euclidean distance over the concatenation (eq. 4.5)
  Hamming,        ///< binary descriptors (CV_8U bytes): summed Hamming distance (eq. 4.6)
  Bhattacharyya,  ///< colour histograms (baselines): mean Bhattacharyya distance of the rows
  KeypointRatio   ///< sift-keypoints baseline: rows are SIFT descriptors at detected keypoints,
                  ///< distance = 1 / (1 + matches passing Lowe's ratio test)
};
const char* toString(Metric metric);

/// A person's signature in one frame.
struct Signature {
  std::string method;          ///< ReidOptions::method that computed it
  Metric metric = Metric::L2;
  bool per_joint = true;       ///< rows are the joints of `set` (row i = joint i of the set)
  JointSet set = JointSet::Kinect20;
  /// Per-joint methods: one row per joint of `set`; a row whose descriptor could not be computed
  /// (joint off the image or off the person, no 3D neighbourhood, left out by no_hands_feet) is
  /// zero with valid[i] = 0. Baselines: global-hist 1 row, local-hist one row per body link,
  /// sift-keypoints one row per keypoint. CV_32F (L2, Bhattacharyya, KeypointRatio) or CV_8U (Hamming).
  cv::Mat rows;
  std::vector<std::uint8_t> valid;   ///< one per row
  std::vector<JointState> state;     ///< per-joint methods: the skeleton's joint states; else empty
  int person = -1;
  int sequence = -1;
  std::int64_t frame = -1;
  double stamp = 0.0;
};

/// Eq. 4.1: descriptor radius in pixels, r = f R / z. Throws Error for f <= 0, R <= 0 or z <= 0 / NaN.
double keypointRadiusPx(double focal_px, double radius_m, double depth_m);

/// A joint as a keypoint of the colour image.
struct JointKeypoint {
  cv::Point2f pixel;        ///< colour-image position (Frame::color_intrinsics)
  float radius_px = 0.0f;   ///< eq. 4.1 radius r = f R / z (z per ReidOptions::radius_depth)
  bool valid = false;       ///< finite joint in front of the camera, pixel inside the colour image
};
/// Keypoints of every joint of the view's skeleton (one per joint, in the set's order). f is the
/// colour focal length (fx + fy) / 2; z is the root joint's depth (hip centre / torso) or each
/// joint's own (radius_depth). Throws Error when the view has no colour intrinsics.
std::vector<JointKeypoint> jointKeypoints(const PersonView& view, const ReidOptions& options);

/// Index of the root joint of a set: HipCenter (Kinect20) or Torso (Nite15).
int rootJoint(JointSet set);

/// Joints used by the signature: every joint of the set, or without wrists, hands, ankles and feet
/// (No Hands and Feet, thesis 4.1.9: 12 Kinect / 11 NiTE joints).
std::vector<int> signatureJoints(JointSet set, bool no_hands_feet);

/// Whether a skeleton's torso faces away from the camera: its front, (left minus right shoulders
/// plus hips) x up (ShoulderCenter - HipCenter; NiTE: Neck - Torso), points away from the camera as
/// seen from the root joint. False for a degenerate or non-finite torso.
bool facesAway(const Skeleton& skeleton);

/// The skeleton with the sides a viewer-side tracker (Kinect SDK, NiTE) would give it
/// (ReidOptions::sides "viewer"): mirrored left/right (each joint takes its mirror joint's position
/// and state; orientations dropped) when facesAway(), else unchanged.
Skeleton viewerSides(const Skeleton& skeleton);

/// All Joints (thesis 4.1.5): every joint that is not Tracked takes the row, validity and state of
/// its mirror joint (Skeleton::mirrorJoint) when that one is Tracked and valid.
Signature allJointsSubstitution(const Signature& signature);

/// Whether a view may be used (thesis 4.1.9 and footnote 5): a skeleton with finite joints and at
/// least min_tracked_joints tracked joints, the root (hip centre / torso) within max_range, a
/// non-empty mask not within border_margin of the left or right image border. `why` (optional)
/// receives the reason when it returns false.
bool usableView(const PersonView& view, const ReidOptions& options, std::string* why = nullptr);

/// Computes one method's signatures. Implementations are stateless after construction and safe to
/// call from several threads at once.
class Extractor {
 public:
  virtual ~Extractor() = default;
  virtual const std::string& name() const = 0;
  virtual Metric metric() const = 0;
  virtual bool perJoint() const = 0;
  /// Columns of a row (bytes for binary descriptors; bins for histograms).
  virtual int dims() const = 0;
  /// The signature of a view (person, sequence, frame and stamp copied from it). Joints whose
  /// descriptor cannot be computed get valid = 0; throws Error only for a malformed view
  /// (mask or image sizes that disagree, no colour where the method needs it).
  virtual Signature compute(const PersonView& view) const = 0;
};

/// The global-hist signature (options.hist_bins^3 RGB bins, Bhattacharyya) of colour samples such
/// as Detection::colors, the detector's cluster voxels: needs no skeleton and no mask, so it is
/// available for every detection from its first frame (re-identification in tracking without a
/// skeletal tracker). Signatures of views computed by the "global-hist" extractor compare with it.
Signature colorSamplesSignature(const std::vector<cv::Vec3b>& bgr, const ReidOptions& options);

/// The extractor of options.method (after options.validate()); throws Error("reid: method: ...")
/// listing the available methods for an unknown or unavailable one (3D methods need PCL).
std::unique_ptr<Extractor> makeExtractor(const ReidOptions& options);

/// Every method this build offers, in Table 4.1's order: 2D descriptors, 3D descriptors (with PCL),
/// baselines.
std::vector<std::string> methodNames();

}  // namespace rgbd_people::reid
