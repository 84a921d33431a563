// Online action detection scores (docs/actions.md, "Online action detection"): frame-level accuracy
// and segment-level precision / recall / F1 with a one-to-one temporal-IoU match, per class and overall.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace rgbd_people::eval {

/// An action interval: class index (>= 0) and inclusive frame numbers as the stream numbers them.
struct LabelledInterval {
  int label = -1;
  std::int64_t start = 0;
  std::int64_t end = 0;
};

/// Temporal IoU of two inclusive frame intervals (frame numbers): |A n B| / |A u B|, counting frame
/// numbers. 0 when they do not overlap.
double temporalIoU(const LabelledInterval& a, const LabelledInterval& b);

/// Per-class segment and frame counts.
struct ClassDetectionScores {
  std::size_t truths = 0;          ///< true segments of the class
  std::size_t detections = 0;      ///< detected segments of the class
  std::size_t matched = 0;         ///< one-to-one matches (same class, IoU >= min_iou)
  double precision = 0, recall = 0, f1 = 0;  ///< 0 when undefined (no detections / no truths)
  std::size_t truth_frames = 0;    ///< stream frames whose true label is the class
  std::size_t correct_frames = 0;  ///< of them, frames labelled the class by the detections
};

/// Scores of a set of streams (accumulated with ActionDetectionAccumulator).
struct ActionDetectionScores {
  std::size_t frames = 0;          ///< stream frames scored
  std::size_t correct_frames = 0;  ///< frames whose detected label (or no action) equals the truth
  double frame_accuracy = 0;       ///< correct_frames / frames (no-action frames included)
  std::size_t truths = 0, detections = 0, matched = 0;
  double precision = 0, recall = 0, f1 = 0;  ///< pooled over classes (micro)
  double macro_f1 = 0;             ///< mean F1 over the classes with a truth or a detection
  std::vector<ClassDetectionScores> per_class;  ///< index = class
  std::size_t no_action_frames = 0, no_action_correct = 0;  ///< frames without a true action
};

/// Accumulates streams. Each stream is the list of its frame numbers (the frames that exist, in any
/// order, no repeats needed), its true intervals and its detected intervals. A frame's label is that
/// of the interval covering it; where true intervals overlap the one starting later wins (UTKinect's
/// label file has touching ranges), the same for detections; no interval = no action.
/// Segments are matched greedily by decreasing IoU (ties: earlier truth, then earlier detection),
/// same class, IoU >= min_iou, one to one.
class ActionDetectionAccumulator {
 public:
  /// `classes` = number of action classes (labels 0..classes-1). Throws Error("action eval", ...) for
  /// classes < 1 or min_iou outside (0, 1].
  explicit ActionDetectionAccumulator(int classes, double min_iou = 0.5);
  /// Throws Error(stream, ...) for a label outside 0..classes-1 or an interval with end < start.
  void add(const std::vector<std::int64_t>& frames, const std::vector<LabelledInterval>& truth,
           const std::vector<LabelledInterval>& detected, const std::string& stream = "stream");
  ActionDetectionScores scores() const;

 private:
  int classes_;
  double min_iou_;
  ActionDetectionScores s_;
};

/// One stream scored alone (see ActionDetectionAccumulator).
ActionDetectionScores scoreActionDetection(const std::vector<std::int64_t>& frames,
                                           const std::vector<LabelledInterval>& truth,
                                           const std::vector<LabelledInterval>& detected, int classes,
                                           double min_iou = 0.5);

/// Per-frame labels of a stream from intervals (-1 = no action; later-starting intervals win).
std::vector<int> frameLabels(const std::vector<std::int64_t>& frames, const std::vector<LabelledInterval>& intervals);

}  // namespace rgbd_people::eval
