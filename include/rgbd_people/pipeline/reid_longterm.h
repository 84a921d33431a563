// Long-term re-identification as the CLI runs it on any views (thesis 4.2.7; docs/reid-longterm.md):
// person views reduced to clouds + skeletons (+ faces), frames selected per sequence, body models of
// the gallery in the standard pose, every probe frame matched against all of them and classified by
// its skeleton lengths and faces. Used on real recordings (`reid eval`, `reid model build`) and by
// the synthetic benchmarks (suites/reid_longterm_suite.h).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "rgbd_people/config/fwd.h"
#include "rgbd_people/eval/reid_eval.h"
#include "rgbd_people/reid/longterm.h"
#include "rgbd_people/reid/signature.h"

namespace rgbd_people::reid {

/// The long-term methods: pcm (Point Cloud Matching in the standard pose), pcm-no-warp (the same with
/// the rough alignment alone, Fig. 4.17's ablation), skeleton (the descriptor of 4.2.4), pcm+skeleton
/// (eq. 4.11), face (the face descriptor at facial points, one-vs-all SVMs; 4.2.7) and face+skeleton
/// (the two descriptors concatenated, the same SVMs). The face methods use the selected frames whose
/// face was found only.
const std::vector<std::string>& longTermMethods();
bool isLongTermMethod(const std::string& method);

/// One person view reduced to what the long-term methods use.
struct LongTermSample {
  int person = -1, sequence = -1;
  reid::Cloud points;      ///< the person's points, camera frame (voxel-gridded by longTermSample)
  Skeleton skeleton;       ///< camera frame
  Eigen::Vector3d up{0, -1, 0};  ///< ground plane in the camera frame: height = up . p + offset
  double offset = 0;
  /// The face search near the head joint (reid::FaceFinder) and, when Found, the face descriptor
  /// (reid::faceDescriptor, reid::kFaceDescriptorSize values; empty otherwise).
  reid::FaceCheck face_check = reid::FaceCheck::NotSearched;
  std::vector<double> face;
};

/// The sample of a view: the points under the mask (Frame::pointAt), voxel-gridded at `voxel` m
/// (0: all), the ground from the frame's sensor pose (world z up, floor at z = 0); with `faces`, the
/// face search at the skeleton's head joint in the colour image (colour intrinsics; NotSearched when
/// the view has no colour image or no finite head joint) and the face's descriptor. Throws
/// Error("reid longterm", ...) for a frame without a sensor pose or a mask of the wrong size.
LongTermSample longTermSample(const reid::PersonView& view, double voxel, reid::FaceFinder* faces = nullptr);

struct LongTermScoreOptions {
  std::vector<std::string> methods{"pcm", "pcm-no-warp", "skeleton", "pcm+skeleton"};
  /// Classifier of the skeleton descriptor (4.2.6): nn | svm (one-vs-all) | generic.
  std::string skeleton_classifier = "nn";
  /// Cross validation on the gallery (Tables 4.2 / 4.4): every gallery sequence's selected frames
  /// are cut into this many contiguous blocks; each block is tested against models built without
  /// it. 0 or 1: no cross validation.
  int folds = 2;
  /// Body models from at most this many frames per person, evenly spaced (0: all selected frames).
  int model_frames = 0;
  /// Point Cloud Matching refines only this many best models per probe frame (reid::matchAll's
  /// cascade; 0: all, the thesis's way).
  int refine_best = 0;
  int jobs = 2;
  std::function<void(const std::string&)> log;
  void validate() const;  ///< Throws Error("reid longterm", ...).
};

struct LongTermMethodResult {
  std::string method;
  bool has_cv = false;
  eval::ReidScores cv;     ///< cross validation on the gallery (when folds >= 2)
  eval::ReidScores test;   ///< the probe sequences against models of the whole gallery
  std::size_t gallery_frames = 0, probe_frames = 0;
  double match_ms = 0;     ///< median time to rank one probe frame against every subject, ms
};

/// Median times of the per-frame pipeline of Table 4.5 (one thread), ms.
struct LongTermTimings {
  double segmentation_ms = 0, transformation_ms = 0, filtering_ms = 0, matching_ms = 0;
  std::size_t models = 0;  ///< models a probe frame was matched against
  double fps() const;      ///< 1000 / (the sum)
};

struct LongTermResult {
  std::size_t gallery_views = 0, probe_views = 0;        ///< views given
  std::size_t gallery_selected = 0, probe_selected = 0;  ///< views kept by the frame selection
  std::map<std::string, std::size_t> rejected;           ///< rejection reasons (their first words) and counts
  std::size_t gallery_subjects = 0, probe_subjects = 0;
  double model_points = 0;                               ///< mean points of the standard-pose models
  std::vector<LongTermMethodResult> methods;
  LongTermTimings timings;
};

/// Scores the long-term methods: frames selected per sequence (reid::selectFrames with
/// config.reid_frames and the samples' face checks), each sequence's
/// standard pose from its frame whose bones are nearest the sequence's medians, body models of the
/// gallery (reid::BodyModelBuilder; for pcm-no-warp the frames in the root frame, no part ICP),
/// every probe frame matched against every model (reid::matchAll) and classified by its skeleton
/// descriptor and (face methods, frames with a face) by its face descriptor; eval::scoreReid over the
/// gallery's subjects (sequence = the unit of voting; a subject without a gallery face ranks last for
/// the face methods). Probes of subjects without a gallery frame are left out. Throws Error("reid longterm", ...) when no gallery
/// frame survives the selection.
LongTermResult scoreLongTerm(const std::vector<LongTermSample>& gallery, const std::vector<LongTermSample>& probes,
                             const LongTermScoreOptions& options, const Config& config);

/// The standard-pose body model of every subject of `samples`, built as scoreLongTerm builds the
/// gallery's for pcm: frames selected per sequence (config.reid_frames), each sequence's standard
/// pose, reid::BodyModelBuilder on at most options.model_frames kept frames per subject (evenly
/// spaced). Throws Error("reid longterm", ...) when no frame survives the selection.
std::map<int, reid::BodyModel> buildBodyModels(const std::vector<LongTermSample>& samples,
                                               const LongTermScoreOptions& options, const Config& config);

}  // namespace rgbd_people::reid
