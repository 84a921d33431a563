// Options of short-term re-identification (thesis 4.1) and of re-identification inside tracking; the
// long-term ones (4.2) are in reid/longterm_options.h.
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

/// z of eq. 4.1 (ReidOptions::radius_depth).
enum class RadiusDepth {
  Root,  ///< "root": the hip centre / torso depth, the target's distance
  Joint,  ///< "joint": each joint's own depth
};
template <>
struct EnumNames<RadiusDepth> {
  static constexpr std::pair<RadiusDepth, const char*> values[] = {
      {RadiusDepth::Root, "root"}, {RadiusDepth::Joint, "joint"}};
};

/// Which joints are compared (ReidOptions::matching; thesis 4.1.5).
enum class JointMatching {
  TrackedJoints,  ///< "tj": Tracked Joints: only joints tracked in the probe frame
  AllJoints,  ///< "aj": All Joints: an untracked joint takes its tracked mirror's descriptor
};
template <>
struct EnumNames<JointMatching> {
  static constexpr std::pair<JointMatching, const char*> values[] = {
      {JointMatching::TrackedJoints, "tj"}, {JointMatching::AllJoints, "aj"}};
};

/// Which joint of a left/right pair a descriptor belongs to (ReidOptions::sides).
enum class JointSides {
  Viewer,  ///< "viewer": skeletons facing away are mirrored: the trackers' image-side labels
  Skeleton,  ///< "skeleton": the skeleton's own sides as given
};
template <>
struct EnumNames<JointSides> {
  static constexpr std::pair<JointSides, const char*> values[] = {
      {JointSides::Viewer, "viewer"}, {JointSides::Skeleton, "skeleton"}};
};

/// Nearest-neighbour search of a gallery (ReidOptions::search).
enum class GallerySearch {
  Auto,  ///< "auto": index from knn_min_gallery frames, else brute
  Brute,  ///< "brute": every frame
  Index,  ///< "index": exact pruned search
};
template <>
struct EnumNames<GallerySearch> {
  static constexpr std::pair<GallerySearch, const char*> values[] = {
      {GallerySearch::Auto, "auto"}, {GallerySearch::Brute, "brute"}, {GallerySearch::Index, "index"}};
};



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
  RadiusDepth radius_depth = RadiusDepth::Root;
  /// Matching: "tj" (Tracked Joints: only joints tracked in the probe frame) or "aj" (All Joints: an
  /// untracked joint takes its tracked mirror's descriptor), thesis 4.1.5.
  JointMatching matching = JointMatching::TrackedJoints;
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
  JointSides sides = JointSides::Viewer;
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
  GallerySearch search = GallerySearch::Auto;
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
  /// On: track::PeopleTracker (and so TrackingPipeline, `rgbd-people track`, the ROS tracker node)
  /// re-identifies new tracks against lost ones (`track --reid` turns it on; docs/tracking.md).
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




}  // namespace rgbd_people
