// The online colour appearance classifier of a track (thesis 3.5): a 3D colour histogram of the
// detection's points, a pool of weak classifiers that are random axis-aligned parallelepipeds in the
// histogram (eq. 3.1-3.2), and an online Adaboost strong classifier built from selectors
// (Grabner & Bischof 2006), trained with the track's detection as positive and the other
// detections of the same frame as negatives. docs/tracking-appearance.md.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core/matx.hpp>

#include "rgbd_people/track/options.h"

namespace rgbd_people::track {

/// "rgb", "hsv", "lab", "luv" (ColorSpace is in track/options.h).
const char* toString(ColorSpace space);
/// Inverse of toString; throws Error("color_classifier", ...) for another name.
ColorSpace colorSpaceFromString(const std::string& name);

/// A normalized 3D colour histogram (bins^3 cells summing to 1) with a summed-volume table, so that
/// the sum over any box of bins (eq. 3.2) costs 8 look-ups.
class ColorHistogram {
 public:
  ColorHistogram() = default;
  /// Histogram of BGR samples converted to `space` with OpenCV's 8-bit conversions (each channel's
  /// 0-255 range split into `bins` equal bins; OpenCV's 8-bit HSV hue spans 0-179 and is scaled to
  /// the full range). With max_samples > 0 and more samples, an evenly strided subset of that size
  /// is used. No samples give an empty histogram. Throws Error("color_classifier", ...) for bins
  /// outside [2, 64].
  static ColorHistogram fromBgr(const std::vector<cv::Vec3b>& bgr, ColorSpace space, int bins, int max_samples = 0);

  int bins() const { return bins_; }
  bool empty() const { return samples_ == 0; }
  std::size_t samples() const { return samples_; }  ///< samples counted
  /// Normalized value of one cell (0 outside the range).
  double at(int i, int j, int k) const;
  /// Sum of the cells in the inclusive box lo..hi per channel (clamped to the range; 0 when empty).
  double boxSum(const std::array<int, 3>& lo, const std::array<int, 3>& hi) const;
  /// The normalized (bins+1)^3 summed-volume table, index (i * (bins+1) + j) * (bins+1) + k = sum of
  /// the cells below (i, j, k); empty when empty(). For evaluating many boxes without boxSum's clamping.
  const std::vector<float>& summedVolumeTable() const { return table_; }

 private:
  int bins_ = 0;
  std::size_t samples_ = 0;
  std::vector<float> cells_;  // bins^3, normalized
  std::vector<float> table_;  // (bins+1)^3 summed-volume table
};

/// Bhattacharyya distance sqrt(1 - sum sqrt(p q)) of two histograms of the same bins, in [0, 1]
/// (1 when either is empty). The appearance ablation of thesis 3.9.3. Throws Error for different bins.
double bhattacharyyaDistance(const ColorHistogram& a, const ColorHistogram& b);

/// The online Adaboost colour classifier of one track.
class OnlineColorClassifier {
 public:
  /// Draws the pool of options.weak_classifiers random parallelepipeds from `seed` (same seed, same
  /// pool). Throws Error("color_classifier: <key>: ...") for invalid options.
  OnlineColorClassifier(const ColorClassifierOptions& options, std::uint64_t seed);
  ~OnlineColorClassifier();
  OnlineColorClassifier(OnlineColorClassifier&&) noexcept;
  OnlineColorClassifier& operator=(OnlineColorClassifier&&) noexcept;

  /// One online boosting update: `positive` is the histogram of the track's associated detection,
  /// `negatives` those of the other detections of the same frame. Empty histograms are ignored.
  void update(const ColorHistogram& positive, const std::vector<const ColorHistogram*>& negatives);
  /// Confidence in [-1, 1] that `sample` is this track's person: the strong classifier's output
  /// sum(alpha_n h_n(x)) / sum(alpha_n). 0 before the first update or for an empty histogram.
  double confidence(const ColorHistogram& sample) const;
  /// Number of update() calls that trained the classifier.
  std::size_t updates() const { return updates_; }

  /// A selected feature (for drawing the most weighted features, thesis Fig. 3.10).
  struct Feature {
    std::array<int, 3> lo{0, 0, 0}, hi{0, 0, 0};  ///< inclusive bin box
    double alpha = 0.0;                            ///< its weight in the strong classifier
  };
  /// The n selected features of largest alpha, largest first.
  std::vector<Feature> topFeatures(std::size_t n) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::size_t updates_ = 0;
};

}  // namespace rgbd_people::track
