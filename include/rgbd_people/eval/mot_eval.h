// Multi-object tracking evaluation: CLEAR MOT (MOTA, MOTP, FP, FN, ID switches), MT/PT/ML,
// fragmentations and the identity metrics IDF1/IDP/IDR, with py-motmetrics' definitions
// (docs/evaluation.md, "Tracking metrics"), in 2D (box IoU) and 3D (ground-plane distance, thesis 3.9.1).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/types.hpp>

#include "rgbd_people/core/detection.h"
#include "rgbd_people/core/track.h"
#include "rgbd_people/core/mot_row.h"
#include "rgbd_people/core/truth.h"

namespace rgbd_people::eval {

/// What an object / hypothesis became in one frame.
enum class MotEventType {
  Match,          ///< matched to the same hypothesis as before (or its first match)
  Switch,         ///< matched to a hypothesis other than the last one it was matched to
  Miss,           ///< object not matched (false negative)
  FalsePositive,  ///< hypothesis not matched
};
const char* toString(MotEventType type);  ///< "MATCH", "SWITCH", "MISS", "FP" (py-motmetrics' names)

struct MotEvent {
  std::int64_t frame = 0;
  MotEventType type = MotEventType::Match;
  int object = -1;      ///< -1 for FalsePositive
  int hypothesis = -1;  ///< -1 for Miss
  double distance = std::numeric_limits<double>::quiet_NaN();  ///< Match / Switch only
  bool reentry = false;  ///< Switch only: the object had been absent from the truth for >= reentry_frames
};

/// Frame-by-frame event accumulator with the semantics of py-motmetrics' MOTAccumulator (current
/// version, with the MOTChallenge devkit's carry-over rule):
///  1. an object matched in the previous update to a hypothesis that is present again, at a finite
///     distance, keeps it (MATCH), even if a closer hypothesis exists;
///  2. the remaining objects and hypotheses are assigned by solveAssignment (most pairs, then least
///     total distance) on the finite distances; a pair whose object was last matched (in any earlier
///     frame) to another hypothesis is a SWITCH, otherwise a MATCH;
///  3. unmatched objects are MISS, unmatched hypotheses FP.
/// Each SWITCH is also classified: "re-entry" when the object was absent from the ground truth for at
/// least `reentry_frames` frames before this one (it left and came back, thesis Table 3.5), else "swap".
class MotAccumulator {
 public:
  /// Which earlier correspondences step 1 carries over.
  enum class Carryover {
    PreviousUpdate,  ///< only those of the previous update (py-motmetrics >= 1.2, MOTChallenge devkit)
    LastMatch,       ///< the last match of the object, however old (py-motmetrics before PR #127)
  };

  explicit MotAccumulator(int reentry_frames = 30, Carryover carryover = Carryover::PreviousUpdate);

  /// One frame. distances(o, h) is the distance of objects[o] to hypotheses[h], NaN (or +inf) when the
  /// pair cannot match (the caller applies the threshold). Frames must increase strictly; ids must be
  /// unique within the frame and the matrix objects x hypotheses, no -infinity (an empty matrix
  /// is accepted when either list is empty). Throws Error("mot accumulator", ...) otherwise.
  void update(const std::vector<int>& objects, const std::vector<int>& hypotheses,
              const Eigen::MatrixXd& distances, std::int64_t frame);

  /// Marks the distances as 1 - IoU, so that the metrics also report motp_iou = mean IoU of matches.
  void setIouDistances(bool iou) { iou_distances_ = iou; }
  bool iouDistances() const { return iou_distances_; }

  int reentryFrames() const { return reentry_frames_; }
  const std::vector<MotEvent>& events() const { return events_; }
  std::size_t frameCount() const { return frames_; }

  // --- raw counts behind the identity metrics (py-motmetrics' RAW events) ---
  /// Frames in which each object / hypothesis was present.
  const std::map<int, std::size_t>& objectFrames() const { return object_frames_; }
  const std::map<int, std::size_t>& hypothesisFrames() const { return hypothesis_frames_; }
  /// Frames in which object o and hypothesis h were both present at a finite distance.
  const std::map<std::pair<int, int>, std::size_t>& pairFrames() const { return pair_frames_; }

 private:
  int reentry_frames_;
  Carryover carryover_;
  bool iou_distances_ = false;
  std::size_t frames_ = 0;
  bool have_frame_ = false;
  std::int64_t last_frame_ = 0;
  std::vector<MotEvent> events_;
  std::map<int, int> last_hypothesis_;           // object -> hypothesis of its last match
  std::map<int, std::int64_t> last_match_frame_;  // object -> frame of its last match
  std::map<int, std::int64_t> last_seen_;         // object -> last frame it was present
  std::map<int, std::size_t> object_frames_, hypothesis_frames_;
  std::map<std::pair<int, int>, std::size_t> pair_frames_;
};

/// The metrics of one sequence (or the overall of several). Names follow py-motmetrics where they
/// exist (num_matches = matches, num_false_positives = fp, num_misses = fn, num_switches = idsw, ...).
/// Ratios are NaN (or -inf for mota) when their denominator is 0, as in py-motmetrics.
struct MotMetrics {
  std::size_t frames = 0;          ///< num_frames
  std::size_t objects = 0;         ///< num_objects: ground-truth instances (matches + idsw + fn)
  std::size_t predictions = 0;     ///< num_predictions: hypothesis instances (matches + idsw + fp)
  std::size_t matches = 0;         ///< num_matches (switches not included)
  std::size_t fp = 0, fn = 0;      ///< num_false_positives, num_misses
  std::size_t idsw = 0;            ///< num_switches
  std::size_t idsw_swap = 0;       ///< switches that are not re-entries
  std::size_t idsw_reentry = 0;    ///< switches of objects absent for >= reentry_frames
  std::size_t detections = 0;      ///< num_detections = matches + idsw
  std::size_t unique_objects = 0;  ///< num_unique_objects
  std::size_t mt = 0, pt = 0, ml = 0;  ///< tracked >= 80 % (devkit: > 80 %), in [20, 80) %, < 20 % of the frames present
  std::size_t frag = 0;            ///< num_fragmentations: tracked -> missed transitions within each track span
  std::size_t idtp = 0, idfp = 0, idfn = 0;
  double distance_sum = 0.0;       ///< sum of the distances of matches and switches
  double mota = std::numeric_limits<double>::quiet_NaN();  ///< 1 - (fn + idsw + fp) / objects
  double motp = std::numeric_limits<double>::quiet_NaN();  ///< distance_sum / detections (py-motmetrics form)
  double motp_iou = std::numeric_limits<double>::quiet_NaN();  ///< 2D: mean IoU of matches = 1 - motp (the thesis's MOTP)
  double idf1 = std::numeric_limits<double>::quiet_NaN();  ///< 2 idtp / (objects + predictions)
  double idp = std::numeric_limits<double>::quiet_NaN();   ///< idtp / (idtp + idfp)
  double idr = std::numeric_limits<double>::quiet_NaN();   ///< idtp / (idtp + idfn)
  double recall = std::numeric_limits<double>::quiet_NaN();     ///< detections / objects
  double precision = std::numeric_limits<double>::quiet_NaN();  ///< detections / (detections + fp)
  bool iou_distances = false;      ///< motp_iou is defined
};

/// How the tracked ratio of a ground-truth trajectory (frames matched / frames present) is binned into
/// mostly tracked, partially tracked and mostly lost. The two differ at exactly 80 % only.
enum class TrackedRatioRule {
  Motmetrics,  ///< py-motmetrics: MT >= 0.8, ML < 0.2, PT between
  Devkit,      ///< the MOTChallenge devkit (TrackEval's CLEAR): MT > 0.8, PT >= 0.2 and not MT, ML the rest
};
const char* toString(TrackedRatioRule rule);  ///< "motmetrics" / "devkit"

/// The metrics of one accumulator. IDF1/IDP/IDR come from the global minimum-cost bipartite matching of
/// object and hypothesis trajectories (py-motmetrics' id_global_assignment), solved with solveAssignment.
/// MT / PT / ML with `rule`.
MotMetrics computeMetrics(const MotAccumulator& acc, TrackedRatioRule rule = TrackedRatioRule::Motmetrics);

/// py-motmetrics' generate_overall: counts (including idtp/idfp/idfn, mt/pt/ml, frag, unique objects,
/// frames) summed over the sequences, ratios recomputed from the sums; motp = summed distances over
/// summed detections.
MotMetrics overallMetrics(const std::vector<MotMetrics>& sequences);
MotMetrics overallMetrics(const std::vector<const MotAccumulator*>& sequences,
                          TrackedRatioRule rule = TrackedRatioRule::Motmetrics);

// ---- from boxes / positions to accumulators ---------------------------------------------------

/// A ground-truth object or a hypothesis in one frame.
struct MotObject {
  int id = -1;
  cv::Rect2d box;  ///< [x, y, w, h] pixels (Box2D mode)
  Eigen::Vector2d ground{std::numeric_limits<double>::quiet_NaN(),
                         std::numeric_limits<double>::quiet_NaN()};  ///< world (x, y), metres (Position3D mode)
  /// Truth only: neither to be tracked nor a false positive when tracked (a hypothesis matched to it is
  /// dropped, see accumulate()).
  bool dont_care = false;
};

struct MotFrame {
  std::int64_t frame = 0;
  std::vector<MotObject> truth, hypotheses;
};

enum class MotMode {
  Box2D,       ///< distance 1 - IoU, a match needs IoU >= min_iou
  Position3D,  ///< distance on the ground plane, a match needs distance <= max_distance (height ignored)
};
const char* toString(MotMode mode);  ///< "2d" / "3d"

struct MotOptions {
  MotMode mode = MotMode::Box2D;
  double min_iou = 0.5;       ///< Box2D
  double max_distance = 0.3;  ///< Position3D, metres (thesis 3.9.1)
  int reentry_frames = 30;    ///< a switch after >= this many frames of absence is a re-entry
  bool devkit_preprocess = false;  ///< MOTChallenge inputs: the official devkit's preprocessing (motFramesFromRows)
  void validate() const;      ///< Throws Error("mot options", ...).
};

/// Distance matrix truth x hypotheses of one frame under `options` (NaN = cannot match). Throws
/// Error(source, "frame N, ...") for a non-finite or negative box (2D) or a non-finite position (3D).
Eigen::MatrixXd motDistances(const std::vector<MotObject>& truth, const std::vector<MotObject>& hypotheses,
                             const MotOptions& options, std::int64_t frame, const std::string& source = "mot");

/// The frame without its don't-care truth: all truth objects and hypotheses are assigned with
/// solveAssignment on the distances, the hypotheses assigned to a don't-care object are removed, and the
/// don't-care objects are removed (the devkit's treatment of distractors). Throws as motDistances when
/// the frame has don't-care truth (it computes the distances then).
MotFrame withoutDontCare(const MotFrame& frame, const MotOptions& options, const std::string& source = "mot");

/// Feeds the frames (in increasing frame order) to a new accumulator. Per frame, first the don't-care
/// truth: all truth objects and hypotheses are assigned with solveAssignment on the distances, the
/// hypotheses assigned to a don't-care object are removed, and the don't-care objects are removed (the
/// devkit's treatment of distractors); then the rest is accumulated. Throws Error(source, ...) for bad
/// values, frames out of order, or repeated ids within a frame.
MotAccumulator accumulate(const std::vector<MotFrame>& frames, const MotOptions& options,
                          const std::string& source = "mot");

/// Frames from MOTChallenge rows (readMot / parseMot). Frame numbers: the union of those of both
/// lists, as 0-based indices (MotRow::frameIndex()), in increasing order. Boxes are moved by (-1, -1)
/// (py-motmetrics' loader: MOTChallenge pixels are 1-based; IoUs are unchanged). `ground` is the
/// row's world (x, y) for 10-column rows, NaN for 9-column rows. Every row is kept (as py-motmetrics'
/// loadtxt with its default min_confidence = -1, except that rows with a confidence below -1 are kept
/// too; the consider flag is not applied).
/// With `devkit_preprocess` (9-column MOT16/17 gt required, Error("mot gt", ...) otherwise): per frame,
/// all gt rows and the predictions are assigned (IoU >= 0.5, solveAssignment), the predictions assigned
/// to a gt row of a distractor class (2 person on vehicle, 7 static person, 8 distractor, 12
/// reflection) are dropped, and only gt rows of class 1 with consider (>= 0.99) are kept as truth.
std::vector<MotFrame> motFramesFromRows(const std::vector<MotRow>& gt, const std::vector<MotRow>& pred,
                                        bool devkit_preprocess);

/// Frames from the project's own outputs. Hypotheses: tracks in state Validated or Occluded whose box
/// has a positive area (New tracks are not reported yet, Deleted ones no more), with box and world
/// (x, y). Truth: the persons of the FrameTruth with the same index (box, centroid_world x, y); persons
/// with visible_fraction < min_visible are don't care. Track frames without truth are an Error; truth
/// frames without tracks are evaluated with no hypotheses (the tracker reported nothing).
std::vector<MotFrame> motFramesFromTracks(const std::vector<TrackFrame>& tracks, const std::vector<FrameTruth>& truth,
                                          double min_visible);

/// Frames of a recording's ground truth (truth and don't care as in motFramesFromTracks) against
/// MOTChallenge tracker rows (10-column form, e.g. `track --mot`): every row is a hypothesis of frame
/// MotRow::frameIndex() with its box and world (x, y). A row of a frame without truth, or a 9-column
/// ground-truth row, is Error(pred_source, ...). `eval mot --gt RECORDING` uses it.
std::vector<MotFrame> motFramesFromTruth(const std::vector<FrameTruth>& truth, const std::vector<MotRow>& pred,
                                         double min_visible, const std::string& pred_source);

/// The tracker's output as detections, so that evaluateDetections / detCurve / plotDet / writeDetCsv
/// give the tracker's DET curve (thesis Fig. 3.7): per frame, the tracks in state Validated, or
/// Occluded and visible (associated with a detection in this frame), as detections with the track's
/// box, world_xyz and confidence.
std::vector<DetectionFrame> tracksAsDetections(const std::vector<TrackFrame>& tracks);

}  // namespace rgbd_people::eval
