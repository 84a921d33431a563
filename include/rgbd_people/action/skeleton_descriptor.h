// Skeleton descriptors for action recognition (thesis 5.3.1: d_P, d_O, d_TOT) and the project's
// view-invariant "body" descriptor (clip-level temporal pyramid). docs/actions.md.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include "rgbd_people/action/sequence.h"
#include "rgbd_people/action/options.h"
#include "rgbd_people/core/skeleton.h"

namespace rgbd_people::action {

/// Skeleton methods: "dP", "dO", "dTOT" (thesis 5.3.1, per-frame rows, F sampled frames), "body"
/// (project's own) and "ftp" (relative geometry + Fourier temporal pyramid), one clip-level row each
/// (use frames = 1).
const std::vector<std::string>& skeletonMethods();
bool isSkeletonMethod(const std::string& method);
/// True for methods whose ClipFeatures hold one clip-level row (classify with frames = 1).
bool isClipLevelMethod(const std::string& method);

/// Index of the root joint: hip centre (Kinect20) or torso (Nite15).
int rootJoint(JointSet set);

/// Height of the skeleton from bone lengths (posture-invariant): head..root along the spine plus the
/// mean of the two legs (hip..foot), plus the half-head above the head joint assumed at 0.1 m for a
/// 1.75 m person. 0 when the needed joints are not finite or the chain is degenerate.
double skeletonHeight(const Skeleton& skeleton);

/// Scale that brings a clip to `standard_height`: standard_height / median skeletonHeight over the
/// frames with a usable height; 1 when none has one.
double clipScale(const std::vector<Skeleton>& frames, double standard_height);

/// Orientation of the link ending at `joint` (Joint::orientation convention): when the joint carries
/// one it is returned; otherwise the shortest rotation taking the optical frame's "up" (0, -1, 0)
/// to the bone direction parent -> joint. The root joint gets the body frame (x = person's left hip ->
/// right hip, y = down the spine (optical-like), z = x cross y). Canonical sign: w >= 0.
Eigen::Quaterniond linkOrientation(const Skeleton& skeleton, int joint);

/// The skeleton mirrored left/right through the plane x = 0 of its frame (the camera's optical frame:
/// x right): x -> -x, every left joint swapped with its right twin (Skeleton::mirrorJoint), link
/// orientations reflected ((w, x, y, z) -> (w, x, -y, -z)). The same person doing the same action
/// with the other hand. mirrorSkeleton(mirrorSkeleton(s)) == s.
Skeleton mirrorSkeleton(const Skeleton& skeleton);
std::vector<Skeleton> mirrorClip(const std::vector<Skeleton>& frames);

/// d_P (eq. 5.4): joint positions relative to the root, times `scale`; 3 x joints values (CV_32F row).
cv::Mat jointPositionDescriptor(const Skeleton& skeleton, double scale);
/// d_O (eq. 5.5): linkOrientation of every joint as (w, x, y, z); 4 x joints values.
cv::Mat linkOrientationDescriptor(const Skeleton& skeleton);
/// d_TOT (eq. 5.6): per joint [x y z w qx qy qz], 7 x joints values.
cv::Mat combinedDescriptor(const Skeleton& skeleton, double scale);

/// Per-frame rows (dP, dO, dTOT) or one clip-level row (body) for a clip of skeletons (all the same
/// joint set). Throws Error(source, ...) for an empty clip, a non-finite joint, mixed joint sets or
/// an unknown method (the message lists the names). With options.mirror_train or mirror_test the
/// rows of mirrorClip(frames) are computed too (ClipFeatures::mirrored). body uses
/// options.body_levels pyramid levels.
ClipFeatures skeletonClipFeatures(const std::vector<Skeleton>& frames, const std::string& method,
                                  const ActionOptions& options, const std::string& source = "action");

/// The project's "body" descriptor of a clip (see docs/actions.md): body-centred, scale-normalized
/// joint positions, joint velocities and selected pairwise distances, summarized by a temporal
/// pyramid of means (`levels` levels: 1, 2, 4, ... segments; 3 gives 1 + 2 + 4) plus per-feature
/// standard deviation over the clip. Throws Error("action", ...) for levels outside 1..6.
cv::Mat bodyClipDescriptor(const std::vector<Skeleton>& frames, double standard_height, int levels = 3);

/// The "ftp" descriptor of a clip (docs/actions.md): the relative geometry of the body (every joint
/// pair's relative position, in the clip's body frame, scaled to the standard height, smoothed over
/// time by options.ftp_smooth) summarized by a Fourier temporal pyramid (options.ftp_levels levels, the
/// magnitudes of the first options.ftp_coefficients DFT coefficients per segment and feature; Wang et
/// al. 2012, Vemulapalli et al. 2014). One CV_32F row.
cv::Mat ftpClipDescriptor(const std::vector<Skeleton>& frames, const ActionOptions& options);

/// The options a skeleton method is evaluated with: z-scoring on (thesis 5.3.1); for clip-level
/// methods (body) frames = 1, classifier = body_classifier and pca_variance = body_pca_variance.
/// Other fields as in `base`.
ActionOptions skeletonMethodOptions(const ActionOptions& base, const std::string& method);

/// Per-feature z-scoring (thesis 5.3.1) fitted on training clips' frames only.
struct FeatureScaling {
  cv::Mat mean;     ///< 1 x D CV_32F
  cv::Mat inv_std;  ///< 1 x D CV_32F, 1 for constant features
  bool empty() const { return mean.empty(); }
};
/// Fits on every frame row of the clips (all the same width). Throws Error("action", ...) when empty.
FeatureScaling fitFeatureScaling(const std::vector<ClipFeatures>& clips);
/// (frames - mean) * inv_std, row by row; frames returned unchanged when the scaling is empty.
/// Throws Error("action", ...) when the width differs.
cv::Mat applyFeatureScaling(const FeatureScaling& scaling, const cv::Mat& frames);

}  // namespace rgbd_people::action
