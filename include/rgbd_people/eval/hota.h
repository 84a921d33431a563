// HOTA, Higher Order Tracking Accuracy (Luiten et al., "HOTA: A Higher Order Metric for Evaluating
// Multi-Object Tracking", IJCV 2021), with TrackEval's definitions (the MOTChallenge / KITTI
// evaluation code): for each localisation threshold alpha in 0.05, 0.10, ..., 0.95,
//   matching per frame: Hungarian on the score A_global(gt, tr) x S (S the similarity; A_global the
//     Jaccard alignment of the two whole trajectories from the per-frame normalised similarities);
//     a pair is a true positive when S >= alpha;
//   DetA = TP / (TP + FN + FP), DetRe = TP / (TP + FN), DetPr = TP / (TP + FP);
//   for a true positive c between gt g and hypothesis h, TPA(c) = the frames where g and h are
//     matched, FNA(c) = frames of g - TPA(c), FPA(c) = frames of h - TPA(c);
//   AssA = mean over the TPs of TPA / (TPA + FNA + FPA), AssRe of TPA / (TPA + FNA), AssPr of
//     TPA / (TPA + FPA); LocA = mean similarity of the TPs;
//   HOTA = sqrt(DetA AssA).
// The reported HOTA, DetA, ... are the means over the 19 thresholds; HOTA(0) and LocA(0) are those at
// the lowest one (0.05). docs/evaluation.md, "HOTA".
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "rgbd_people/eval/mot_eval.h"

namespace rgbd_people::eval {

/// The localisation thresholds alpha: 0.05, 0.10, ..., 0.95.
constexpr std::size_t kHotaAlphas = 19;
const std::array<double, kHotaAlphas>& hotaAlphas();

/// One frame for HOTA: the ids present and their similarity, truth x hypotheses, in [0, 1] (0: cannot
/// match).
struct HotaFrame {
  std::vector<int> truth, hypotheses;
  Eigen::MatrixXd similarity;
};

/// The HOTA family of one sequence (or combined over several).
struct HotaMetrics {
  using PerAlpha = std::array<double, kHotaAlphas>;
  PerAlpha hota{}, deta{}, assa{}, detre{}, detpr{}, assre{}, asspr{}, loca{};
  PerAlpha tp{}, fn{}, fp{};  ///< counts per alpha
  /// Means over the alphas (what MOTChallenge reports as HOTA, DetA, ...).
  double HOTA = 0, DetA = 0, AssA = 0, DetRe = 0, DetPr = 0, AssRe = 0, AssPr = 0, LocA = 0;
  double HOTA0 = 0, LocA0 = 0, HOTALocA0 = 0;  ///< at alpha = 0.05; HOTALocA0 = HOTA(0) x LocA(0)
  std::size_t frames = 0;
};

/// HOTA of one sequence. Ids must be unique within a frame and the similarity sized truth x
/// hypotheses with values in [0, 1]; throws Error("hota", ...) otherwise. A sequence without
/// hypotheses (or without truth) gives HOTA 0 and LocA 1, as TrackEval does.
HotaMetrics computeHota(const std::vector<HotaFrame>& frames);

/// Several sequences as one (TrackEval's combine_sequences): TP, FN, FP summed; AssA, AssRe, AssPr and
/// LocA averaged weighted by each sequence's TP; the rest recomputed.
HotaMetrics combineHota(const std::vector<HotaMetrics>& sequences);

/// The similarity of the MOT frames: 2D, the IoU of the boxes; 3D, max(0, 1 - d / max_distance) with d
/// the distance on the ground plane (1 at the same place, 0 from options.max_distance on: the
/// similarity that CLEAR's 3D threshold would accept at alpha = 0). Don't-care truth is removed first as
/// accumulate() does (the hypotheses assigned to it are dropped). Throws Error(source, ...) as
/// motDistances does.
std::vector<HotaFrame> hotaFrames(const std::vector<MotFrame>& frames, const MotOptions& options,
                                  const std::string& source = "mot");

}  // namespace rgbd_people::eval
