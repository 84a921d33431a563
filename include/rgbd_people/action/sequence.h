// Sequence descriptors and clip classification (thesis 5.4): F frame descriptors evenly spaced in a
// pre-segmented clip, concatenated, optional PCA (99 % of the variance), nearest neighbour (Euclidean)
// or SVM. Evaluation protocols and scores (thesis 5.5). docs/actions.md.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "rgbd_people/action/options.h"

namespace rgbd_people::action {

/// One pre-segmented clip as per-frame descriptors (any method: flow grid, skeleton, ...).
struct ClipFeatures {
  cv::Mat frames;          ///< one CV_32F row per frame (all clips of a method have the same width)
  std::vector<double> stamps;  ///< per frame, s (may be empty: evenly spaced)
  int label = -1;          ///< action class index (-1 unknown)
  int subject = -1;        ///< actor / person (leave-one-person-out, cross-subject)
  int sequence = -1;       ///< repetition / sequence (leave-one-sequence-out)
  std::string name;        ///< e.g. the file it came from, for messages
  /// Rows of the same clip mirrored left/right (the action done with the other side: mirrorClip in
  /// skeleton_descriptor.h), same width; empty when not computed. trainClipClassifier adds it as one
  /// more training clip of the same label (action.mirror_train); predict averages the class scores of
  /// both (action.mirror_test). It travels with its clip, so a protocol never trains on the mirror of
  /// a test clip.
  cv::Mat mirrored;
};

/// Thesis 5.4: `frames` rows of the clip evenly spaced (linear index interpolation, nearest frame)
/// concatenated into one row (CV_32F, frames x width). Throws Error(clip.name, ...) for an empty clip.
cv::Mat sequenceDescriptor(const ClipFeatures& clip, int frames);

/// The fewest leading principal components whose eigenvalues (descending, CV_32F column) hold at least
/// `variance` (0..1] of their sum; all of them when the sum is 0. (cv::PCA's retainedVariance
/// constructor keeps one fewer, and at least 2.)
int componentsForVariance(const cv::Mat& eigenvalues, double variance);

/// A trained clip classifier (ActionOptions: frames, pca_variance, classifier).
class ClipClassifier {
 public:
  virtual ~ClipClassifier() = default;
  /// Class index of a clip and a score in [0, 1] (nn: 1 / (1 + d / d_median); svm: the winning
  /// one-vs-rest margin squashed), and the per-class scores when `scores` is given.
  virtual int predict(const ClipFeatures& clip, double* score = nullptr, std::vector<double>* scores = nullptr) const = 0;
  virtual int classes() const = 0;
};

/// Trains on labelled clips (labels 0..classes-1). Throws Error("action", ...) for no clips, clips of
/// different widths or an unknown classifier.
std::unique_ptr<ClipClassifier> trainClipClassifier(const std::vector<ClipFeatures>& clips, int classes,
                                                    const ActionOptions& options);

/// One train/test split of a protocol.
struct Split {
  std::string name;                 ///< e.g. "subject 3"
  std::vector<std::size_t> train, test;  ///< indices into the clip list
};
/// Protocols: "leave-one-person-out" (one split per subject), "leave-one-sequence-out" (one split per
/// clip: train on every other clip), "cross-subject" (MSR Action3D: odd subjects train, even test;
/// one split), "cross-subject:1,3,5" (the named subjects train, the others test; one split). Throws Error("action", ...) for an unknown name (the message lists the names).
std::vector<Split> protocolSplits(const std::vector<ClipFeatures>& clips, const std::string& protocol);

/// Accuracy and confusion over all splits of a protocol.
struct ActionScores {
  double accuracy = 0;              ///< correct / tested clips, over all splits
  double mean_split_accuracy = 0;   ///< mean over splits (the thesis reports the mean over the folds)
  std::vector<double> per_class;    ///< recall per class
  cv::Mat confusion;                ///< classes x classes CV_32S counts, rows = truth, cols = predicted
  std::size_t tested = 0;
};
ActionScores evaluateProtocol(const std::vector<ClipFeatures>& clips, int classes, const std::string& protocol,
                              const ActionOptions& options);

/// evaluateProtocol over given splits, with the clips (the same clips in the same order, described
/// one way or another) and options that `pick` returns for each split (settings chosen per split:
/// action/selection.h).
ActionScores evaluateSplits(const std::vector<Split>& splits, int classes, const std::string& protocol,
                            const std::function<std::pair<const std::vector<ClipFeatures>*, ActionOptions>(const Split&)>& pick);

/// Confusion matrix as CSV (header row of class names, one row per true class) and as a PNG
/// (row-normalized, labelled). Written atomically; throw Error(path, ...) on failure.
void writeConfusionCsv(const std::string& path, const cv::Mat& confusion, const std::vector<std::string>& names);
void writeConfusionPng(const std::string& path, const cv::Mat& confusion, const std::vector<std::string>& names);

}  // namespace rgbd_people::action
