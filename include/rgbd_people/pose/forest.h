// Randomized decision forest of per-pixel body-part classification on depth-difference features
// (Shotton et al., CVPR 2011; issue 10, docs/skeleton.md; file format docs/skeleton-model-format.md).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "rgbd_people/pose/options.h"
#include "rgbd_people/core/skeleton.h"
#include "rgbd_people/pose/person_crop.h"

namespace rgbd_people::pose {

/// Classes of the forest: the 20 Kinect20 joints (class i = KinectJoint i). A body pixel's label is the
/// joint of its body region nearest to its true 3D point (docs/skeleton.md, "Labels").
constexpr int kBodyClasses = 20;
/// Label of crop pixels that are not the person's (never trained on, never classified).
constexpr std::uint8_t kNoLabel = 255;

/// Shotton's eq. 1: f(I, x) = d(x + u / d(x)) - d(x + v / d(x)); offsets u, v in pixel x metre units
/// at the crop's focal length. Probes outside the crop or off the person read SkeletonOptions::
/// background_depth (the crop holds it already).
struct DepthFeature {
  float ux = 0, uy = 0, vx = 0, vy = 0;
};
/// The feature at crop pixel (x, y), which must be a person pixel (finite depth).
float evaluateFeature(const DepthFeature& f, const cv::Mat& crop_depth, int x, int y, float background_depth);

/// Per-pixel class distributions of one crop (sparse: only the classified person pixels).
struct PixelProbabilities {
  std::vector<cv::Point> pixels;  ///< crop coordinates
  cv::Mat probs;                  ///< pixels.size() x kBodyClasses, CV_32F, each row sums to 1
};

class BodyPartForest {
 public:
  BodyPartForest();  ///< empty: trees() == 0, classify() throws
  /// Throws Error("<path>: ...") for a missing, truncated or corrupt file (bad magic, version, CRC,
  /// child index out of range, non-finite threshold or probability).
  static BodyPartForest load(const std::string& path);
  /// The same from memory (the fuzz entry point); `source` names it in errors.
  static BodyPartForest parse(const std::string& bytes, const std::string& source);
  /// Writes atomically (AtomicFile): a failed write leaves an existing file intact.
  void save(const std::string& path) const;
  std::string serialize() const;

  int trees() const;
  std::size_t nodes() const;   ///< split + leaf nodes of all trees
  /// Mean depth of each class's joint behind the body surface, m (Shotton's z_c), learned in training.
  const std::vector<float>& pushBack() const;
  /// Free-form training record (seed, options, data size, time), JSON text.
  const std::string& metadata() const;
  /// The same forest with another metadata text (the trees are shared). Throws Error for an empty forest.
  /// trainForest records timing and the thread count only in the metadata, so
  /// a.withMetadata("").serialize() is what does not depend on the thread count.
  BodyPartForest withMetadata(std::string metadata) const;

  /// Classifies every stride-th person pixel of the crop with the first `trees` trees (0 = all),
  /// averaging their leaf distributions. Throws Error for an empty forest.
  void classify(const PersonCrop& crop, int stride, int trees, float background_depth,
                PixelProbabilities& out) const;

  struct Impl;
  explicit BodyPartForest(std::shared_ptr<const Impl> impl);
  const Impl& impl() const;

 private:
  std::shared_ptr<const Impl> impl_;
};

/// Training data: crops, their labels (CV_8UC1, crop size, kBodyClasses values or kNoLabel) and the
/// true Kinect20 joints in the crop's camera frame (for the push-back depths).
struct TrainingSet {
  std::vector<PersonCrop> crops;
  std::vector<cv::Mat> labels;
  std::vector<std::vector<Eigen::Vector3f>> joints;
  std::size_t size() const { return crops.size(); }
};

/// Trains a forest (breadth-first, `options.threads` threads, bagging pixels per tree from `seed`).
/// Deterministic: the same set, options and seed give the same bytes whatever the thread count.
/// `progress` receives one-line human-readable messages (may be empty). Throws Error for invalid
/// options or an empty set.
BodyPartForest trainForest(const TrainingSet& set, const SkeletonTrainOptions& options,
                           const SkeletonOptions& skeleton, std::uint64_t seed,
                           const std::function<void(const std::string&)>& progress = {});

/// The shipped model: $RGBDP_MODEL_DIR/skeleton_forest.rgbf when that variable is set, else the
/// installed share/rgbd_people/models, else the source tree's models/ (compile-time path).
std::string defaultModelPath();

}  // namespace rgbd_people::pose
