// Online action detection from a continuous stream (beyond the thesis, its stated future work):
// a sliding-window clip classifier with a "no action" outcome that emits action segments per
// tracked person. docs/actions.md, "Online action detection".
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "rgbd_people/action/sequence.h"
#include "rgbd_people/action/options.h"
#include "rgbd_people/core/skeleton.h"

namespace rgbd_people::action {

/// A detected action segment. Times are stamps of the stream (s); frames are the stream's numbers.
struct DetectedAction {
  int label = -1;                 ///< class index of the classifier (never the no-action class)
  std::int64_t start_frame = -1;  ///< first frame of the segment (inclusive)
  std::int64_t end_frame = -1;    ///< last frame of the segment (inclusive)
  double start = 0, end = 0;      ///< segment boundaries (s): between window centres of different labels
  double score = 0;               ///< mean classifier score of the segment's windows
  int windows = 0;                ///< windows voting for the segment
};

/// One sliding-window decision.
struct WindowDecision {
  double stamp = 0;        ///< stamp of the newest frame of the window (when it was decided)
  double centre = 0;       ///< centre of the window (s); the decision labels the time around it
  int predicted = -1;      ///< classifier output
  double score = 0;        ///< classifier score of `predicted`
  int label = -1;          ///< outcome: predicted, or -1 (no action: low score or the no-action class)
  int frames = 0;          ///< frames in the window
};

/// Sliding-window detector for ONE person's stream (create one per tracked person).
///
/// Every window_step_s (on a fixed grid from the first stamp + window_s) the frames of the last
/// window_s are classified as one clip. With action.smooth_windows N > 1 the per-class scores of
/// the last N windows are averaged and the decision is the best averaged class, centred at the
/// mean of their centres (smooths isolated wrong windows; delay grows by (N-1) window_step_s / 2). The outcome labels the time around the window's centre
/// (a delay of window_s / 2): consecutive windows with the same outcome form a segment whose
/// boundaries lie half-way between the centres of differing windows; the first segment starts at
/// the first frame, the last ends at the last frame. A segment shorter than min_segment_s is
/// absorbed: into one segment when both neighbours share a label, else split half-way between
/// them (the first / last segment goes to its only neighbour). Segments are emitted (action labels
/// only) as soon as nothing can change them any more: when the following segment is at least
/// min_segment_s long, at a gap longer than window_s in the stamps, and by flush(). Deterministic.
class OnlineActionDetector {
 public:
  /// `no_action_class`: the classifier's class that means "no action / standing" (-1: none).
  /// Throws Error("online action", ...) for a null classifier or invalid options.
  OnlineActionDetector(std::shared_ptr<const ClipClassifier> classifier, const ActionOptions& options,
                       int no_action_class = -1);

  /// Adds the descriptor of one frame (one CV_32F row, the same width every time). Returns the
  /// segments closed by it. Throws Error("online action", ...) for a wrong row, a non-finite value
  /// or a stamp that does not increase.
  std::vector<DetectedAction> push(const cv::Mat& descriptor, double stamp, std::int64_t frame);
  /// Ends the stream: decides the remaining frames and returns every open segment. The detector
  /// is then empty and may receive a new stream.
  std::vector<DetectedAction> flush();

  /// Every window decision so far (for inspection / plots).
  const std::vector<WindowDecision>& decisions() const { return decisions_; }

 private:
  struct Run {
    int label = -1;
    double start = 0, end = 0;  ///< boundaries; `end` of the open run = centre of its last window
    double score_sum = 0;
    int windows = 0;
    bool closed = false;
  };
  void decide(double now);
  void addDecision(const WindowDecision& d);
  std::vector<DetectedAction> settle(bool final);
  DetectedAction toSegment(const Run& r, bool last) const;

  std::shared_ptr<const ClipClassifier> classifier_;
  ActionOptions options_;
  int no_action_;
  // Window buffer (frames of the last window_s) and the stamps/frames since the first unsettled run.
  std::deque<cv::Mat> rows_;
  std::deque<double> row_stamps_;
  std::deque<std::pair<double, std::int64_t>> history_;
  int width_ = -1;
  bool started_ = false;
  double first_stamp_ = 0, last_stamp_ = 0, next_decision_ = 0, last_decision_stamp_ = 0;
  bool decided_since_last_frame_ = false;
  std::vector<Run> runs_;
  std::vector<WindowDecision> decisions_;
  // Per-class scores and centres of the last action.smooth_windows windows (score smoothing).
  std::deque<std::pair<std::vector<double>, double>> recent_;
};

/// The whole stream through one detector (push every row, then flush): segments in time order.
std::vector<DetectedAction> detectActions(std::shared_ptr<const ClipClassifier> classifier,
                                          const ActionOptions& options, int no_action_class,
                                          const cv::Mat& frames, const std::vector<double>& stamps,
                                          const std::vector<std::int64_t>& frame_numbers);

// ---- continuous labelled streams: training windows and leave-one-person-out detection ----------

/// A labelled interval of a stream (inclusive frame numbers; label = class index).
struct StreamInterval {
  int label = -1;
  std::int64_t start = 0, end = 0;
};

/// One continuous stream of one person with its labelled actions (frames outside them: no action).
struct ActionStream {
  std::string name;                 ///< for messages, e.g. "s01_e01" or "recording person 2"
  int subject = -1;                 ///< person / actor (leave-one-person-out)
  cv::Mat frames;                   ///< one CV_32F row per frame
  std::vector<double> stamps;       ///< per frame, s, increasing
  std::vector<std::int64_t> frame_numbers;  ///< per frame
  std::vector<StreamInterval> truth;
};

/// Per-frame truth of a stream (-1 = no action; where intervals overlap the later-starting wins).
std::vector<int> streamFrameLabels(const ActionStream& stream);

/// Training clips cut from a labelled stream: windows of window_s ending every `step_s`; a window
/// takes the truth of its centre frame (no action -> `no_action_class`, skipped when that is -1)
/// and is kept only when at least half of its frames share that label. Clip subject / sequence /
/// name come from the stream. Throws Error(stream.name, ...) for inconsistent sizes.
std::vector<ClipFeatures> windowTrainingClips(const ActionStream& stream, const ActionOptions& options,
                                              int no_action_class, double step_s);

/// Per-frame descriptors of a person's skeletons in time order: one CV_32F row per skeleton (any
/// skeleton method; docs/actions.md).
using SkeletonDescriber = std::function<cv::Mat(const std::vector<Skeleton>& skeletons)>;

/// The project's baseline describer for online detection (works without any other skeleton
/// method): the 20 Kinect joints (NiTE skeletons converted) relative to the hip centre, in the
/// camera frame, scaled so that the stream's median hip-to-head plus hip-to-foot bone length
/// corresponds to `standard_height`: 60 columns.
cv::Mat relativeJointDescriptors(const std::vector<Skeleton>& skeletons, double standard_height);

/// Raw rows for clip-level skeleton methods: the 20 Kinect joint positions (NiTE converted) in the
/// skeleton's frame, metres, (x, y, z) per joint: 60 columns. rowsToSkeletons inverts it (joints
/// Tracked, stamps from the clip).
cv::Mat rawJointRows(const std::vector<Skeleton>& skeletons);
std::vector<Skeleton> rowsToSkeletons(const ClipFeatures& clip);

/// A window classifier for a clip-level skeleton method (isClipLevelMethod, e.g. "body"): windows
/// hold rawJointRows; each window is turned back into skeletons and described by
/// skeletonClipFeatures(method) before an inner classifier trained with skeletonMethodOptions(options,
/// method) (frames 1, z-scored, action.body_classifier and action.body_pca_variance). Throws
/// Error("action", ...) as trainClipClassifier does.
std::shared_ptr<const ClipClassifier> trainSkeletonWindowClassifier(const std::vector<ClipFeatures>& raw_clips,
                                                                    int classes, const std::string& method,
                                                                    const ActionOptions& options);

/// Describes `skeletons` into `stream.frames` with `describe` (one row per skeleton) and checks the
/// stream (sizes, increasing stamps): what the dataset adapters (pipeline/action_datasets.h) build
/// streams with. Throws Error(source, ...) for a describer that returns the wrong number of rows, or
/// Error(stream.name, ...) for an inconsistent stream.
void describeStream(ActionStream& stream, const SkeletonDescriber& describe, const std::vector<Skeleton>& skeletons,
                    const std::string& source);

/// Detections of one stream.
struct StreamDetections {
  std::size_t stream = 0;                ///< index into the stream list
  std::vector<DetectedAction> detected;
};

/// Leave-one-person-out online detection: for every subject, trains a clip classifier
/// (trainClipClassifier with `options`, `classes` classes including the no-action class) on the
/// window clips (windowTrainingClips, step `train_step_s`) of the other subjects' streams and runs
/// the detector over each held-out stream. `progress(done, total)` after each subject (may throw to
/// stop), `trainer` replacing trainClipClassifier when given. Throws Error("action", ...) for fewer
/// than two subjects.
/// Trains a window classifier from clips (labels 0..classes-1).
using ClassifierTrainer =
    std::function<std::shared_ptr<const ClipClassifier>(const std::vector<ClipFeatures>& clips, int classes)>;
/// `trainer` empty: trainClipClassifier(clips, classes, options).
std::vector<StreamDetections> detectLeaveOnePersonOut(
    const std::vector<ActionStream>& streams, int classes, int no_action_class, const ActionOptions& options,
    double train_step_s, const std::function<void(std::size_t, std::size_t)>& progress = {},
    const ClassifierTrainer& trainer = {});

/// A method of online detection: how a stream's frames are described and how window classifiers
/// are trained.
struct OnlineMethod {
  SkeletonDescriber describe;
  ClassifierTrainer train;  ///< empty: trainClipClassifier
};
/// "joints" (relativeJointDescriptors at options.standard_height), a clip-level skeleton method
/// (rawJointRows rows, trainSkeletonWindowClassifier) or a frame-level skeleton method (the rows of
/// skeletonClipFeatures). Throws Error("action", ...) naming the methods for an unknown one.
OnlineMethod onlineMethod(const std::string& method, const ActionOptions& options);

/// The window classifier of online detection trained on labelled streams: the windowTrainingClips
/// (step `step_s`) of every stream, then method.train (trainClipClassifier when empty) on `classes`
/// classes. `windows` receives the number of training windows. Throws Error(source, "no training
/// windows") when the streams give none.
std::shared_ptr<const ClipClassifier> trainOnlineClassifier(const std::vector<ActionStream>& streams, int classes,
                                                            int no_action_class, const OnlineMethod& method,
                                                            const ActionOptions& options, double step_s,
                                                            const std::string& source, std::size_t* windows = nullptr);

}  // namespace rgbd_people::action
