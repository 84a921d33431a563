// Detection evaluation as in the thesis (3.4, Fig. 3.7): detections are matched to the ground truth
// frame by frame, and the DET curve relates the false positives per frame (FPPF) to the false
// rejection rate (FRR) over all confidence thresholds (docs/evaluation.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <opencv2/core/mat.hpp>
#include <vector>

#include "rgbd_people/core/detection.h"
#include "rgbd_people/core/truth.h"

namespace rgbd_people::eval {

/// How a detection is matched to a ground-truth person.
enum class MatchMethod {
  Box2D,       ///< box IoU >= min_iou (colour pixels)
  Position3D,  ///< distance <= max_distance on the ground plane
};

/// Which coordinates the 3D matching compares.
enum class PositionFrame {
  World,   ///< x, y of Detection::world_xyz vs PersonTruth::centroid_world (world frame, z up)
  Camera,  ///< x, z of Detection::camera_xyz vs PersonTruth::centroid_camera (optical frame, y down):
           ///< for detections without a world frame; exact only for a level camera
};

struct MatchOptions {
  MatchMethod method = MatchMethod::Box2D;
  double min_iou = 0.5;                      ///< Box2D: a match needs IoU >= this
  double max_distance = 0.3;                 ///< Position3D: a match needs distance <= this (metres)
  PositionFrame frame = PositionFrame::World;  ///< Position3D: coordinates compared
  double min_visible = 0.5;  ///< persons with visible_fraction >= this must be detected; others are "don't care"
};

/// Throws Error("match options", ...) for a NaN / out-of-range value.
void validate(const MatchOptions& options);

/// What a detection became in its frame.
enum class MatchKind {
  TruePositive,   ///< matched to a person that must be detected
  FalsePositive,  ///< matched to nobody (or a duplicate)
  DontCare,       ///< matched to a less visible person: neither TP nor FP
};

const char* toString(MatchKind kind);
const char* toString(MatchMethod method);  ///< "2d" / "3d"

struct DetectionMatch {
  std::size_t detection = 0;  ///< index into DetectionFrame::detections
  double confidence = 0.0;
  int truth = -1;             ///< index into FrameTruth::persons, -1 when unmatched
  MatchKind kind = MatchKind::FalsePositive;
  double score = 0.0;         ///< IoU (Box2D) or distance in metres (Position3D) of the match; 0 when unmatched
};

/// The matching of one frame.
struct FrameMatch {
  std::int64_t frame = -1;
  std::size_t required = 0;   ///< persons that must be detected
  std::size_t dont_care = 0;  ///< less visible persons
  std::vector<DetectionMatch> detections;  ///< in decreasing confidence (ties: file order)
  std::vector<int> truth_match;            ///< per truth person: index into `detections`, -1 when missed
};

/// Matches one frame. Greedy by decreasing confidence, one-to-one: each detection takes the unmatched
/// required person it matches best (largest IoU / smallest distance); failing that, the best unmatched
/// don't-care person; failing that it is a false positive. Because the order is fixed by confidence,
/// the matching of the detections above any threshold is the prefix of this one (one matching gives
/// the whole DET curve). Throws Error(source, "frame N, detection K: ...") for a non-finite
/// confidence, box or position in use, and Error(source, "frame N, person K: ...") for bad truth.
FrameMatch matchFrame(const DetectionFrame& detections, const FrameTruth& truth, const MatchOptions& options,
                      const std::string& source = "detections");

/// One point of the DET curve: all detections with confidence >= threshold are accepted.
struct DetPoint {
  double threshold = std::numeric_limits<double>::infinity();
  double fppf = 0.0;  ///< false positives per frame = fp / frames
  double frr = 0.0;   ///< false rejection rate = fn / required (0 when nobody is required)
  std::size_t tp = 0, fp = 0, fn = 0;
};

/// A DET curve and the counts behind it.
struct DetCurve {
  std::string label;
  MatchOptions options;
  std::size_t frames = 0;      ///< frames evaluated
  std::size_t required = 0;    ///< person instances that must be detected
  std::size_t dont_care = 0;   ///< less visible person instances
  std::size_t detections = 0;  ///< all detections in the evaluated frames
  /// One point per distinct confidence, threshold decreasing (FPPF non-decreasing, FRR
  /// non-increasing); the first point has threshold +inf (nothing accepted: FPPF 0, FRR 1).
  std::vector<DetPoint> points;

  /// The operating point accepting the detections with confidence >= threshold (-inf: all).
  DetPoint at(double threshold) const;
  /// FRR at a given FPPF: the staircase value, i.e. the FRR of the lowest-threshold point whose FPPF
  /// is <= fppf (no threshold lies between two points of the curve; Dollar's toolbox samples the
  /// same way). When even the first accepted detections exceed it, FRR of accepting nothing (1).
  double frrAtFppf(double fppf) const;
};

/// Matches every frame and sweeps the thresholds. Detection frames are paired with the truth of the
/// same index; throws Error(source, "frame N has no ground truth in <truth_source>") when a detection
/// frame has no truth, and Error when a frame index repeats (in either list) or is negative. Truth
/// frames without a detection frame are not evaluated (the evaluated frames are the detection
/// file's). `matches`, when given, receives the per-frame matching.
DetCurve evaluateDetections(const std::vector<DetectionFrame>& detections, const std::vector<FrameTruth>& truth,
                            const MatchOptions& options, const std::string& source = "detections",
                            const std::string& truth_source = "ground truth",
                            std::vector<FrameMatch>* matches = nullptr);

/// The curve from already matched frames.
DetCurve detCurve(const std::vector<FrameMatch>& frames, const MatchOptions& options);

/// The curve as CSV: header "threshold,fppf,frr,tp,fp,fn", one line per point; the first threshold is "inf".
std::string detCsv(const DetCurve& curve);
/// Writes detCsv atomically. Throws Error(path, ...).
void writeDetCsv(const std::string& path, const DetCurve& curve);

/// One curve of a plot.
struct PlotCurve {
  const DetCurve* curve = nullptr;
  std::string label;     ///< legend text (the curve's label when empty)
  bool dashed = false;   ///< e.g. the 3D matching of the same run
  int color_index = -1;  ///< palette entry; -1: the curve's position
  double threshold = -std::numeric_limits<double>::infinity();  ///< operating point marked with a circle
};

struct PlotOptions {
  int width = 800, height = 600;
  std::string title = "DET curve";
  double reference_fppf = 0.01;  ///< a vertical guide line (<= 0: none)
};

/// Draws the DET curves (log FPPF on x, FRR on y, legend) as a BGR image. FPPF 0 is drawn on the
/// left edge (a log axis has no 0).
cv::Mat plotDet(const std::vector<PlotCurve>& curves, const PlotOptions& options = {});
/// Writes plotDet as a PNG atomically. Throws Error(path, ...).
void writeDetPlot(const std::string& path, const std::vector<PlotCurve>& curves, const PlotOptions& options = {});

}  // namespace rgbd_people::eval
