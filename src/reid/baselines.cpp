// The thesis 4.1.9 baselines: a global RGB histogram of the person, local RGB histograms per body
// link (both compared with the Bhattacharyya distance) and SIFT keypoints found by the SIFT detector
// inside the person, matched as in object recognition. docs/reid-descriptors-3d.md describes them.
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "factories.h"
#include "person_pixels.h"
#include "rgbd_people/core/error.h"

namespace rgbd_people::reid::detail {

namespace {

/// Bin of a BGR pixel in a bins^3 RGB histogram: index (r * bins + g) * bins + b.
inline int rgbBin(const cv::Vec3b& bgr, int bins) {
  const int r = bgr[2] * bins / 256, g = bgr[1] * bins / 256, b = bgr[0] * bins / 256;
  return (r * bins + g) * bins + b;
}

/// Normalizes a histogram row to sum 1; returns false (row left zero) when it is empty.
bool normalizeRow(float* row, int n) {
  double sum = 0;
  for (int k = 0; k < n; ++k) sum += row[k];
  if (!(sum > 0)) return false;
  for (int k = 0; k < n; ++k) row[k] = float(row[k] / sum);
  return true;
}

/// The two colour-histogram baselines: bins^3 columns, Bhattacharyya, not per joint.
class HistExtractor : public Extractor {
 public:
  HistExtractor(const ReidOptions& o, std::string name) : bins_(o.hist_bins), name_(std::move(name)) {}
  const std::string& name() const override { return name_; }
  Metric metric() const override { return Metric::Bhattacharyya; }
  bool perJoint() const override { return false; }
  int dims() const override { return bins_ * bins_ * bins_; }
  int bins() const { return bins_; }

 private:
  int bins_;
  std::string name_;
};

class GlobalHist final : public HistExtractor {
 public:
  explicit GlobalHist(const ReidOptions& o) : HistExtractor(o, "global-hist") {}
  /// Every colour pixel whose mask pixel (mask grid scaled to the colour image) is set.
  Signature compute(const PersonView& view) const override {
    person_px::checkColourView(view, name());
    Signature sig = person_px::emptySignature(view, name(), Metric::Bhattacharyya, false);
    sig.rows = cv::Mat::zeros(1, dims(), CV_32F);
    float* h = sig.rows.ptr<float>(0);
    const cv::Mat& c = view.frame.color;
    const cv::Mat& m = view.mask;
    // Colour columns/rows -> mask columns/rows, once.
    std::vector<int> mx(std::size_t(c.cols)), my(std::size_t(c.rows));
    for (int u = 0; u < c.cols; ++u) mx[std::size_t(u)] = person_px::mapPixel({float(u), 0.f}, c.cols, c.rows, m.cols, m.rows).x;
    for (int v = 0; v < c.rows; ++v) my[std::size_t(v)] = person_px::mapPixel({0.f, float(v)}, c.cols, c.rows, m.cols, m.rows).y;
    const cv::Rect box = cv::boundingRect(m);
    for (int v = 0; v < c.rows; ++v) {
      const int mv = my[std::size_t(v)];
      if (mv < box.y || mv >= box.y + box.height) continue;
      const auto* mrow = m.ptr<std::uint8_t>(mv);
      const auto* crow = c.ptr<cv::Vec3b>(v);
      for (int u = 0; u < c.cols; ++u)
        if (mrow[mx[std::size_t(u)]]) h[rgbBin(crow[u], bins())] += 1.0f;
    }
    sig.valid.assign(1, normalizeRow(h, dims()) ? 1 : 0);
    return sig;
  }
};

/// Squared distance from p to segment [a, b].
inline float segmentDist2(const Eigen::Vector3f& p, const Eigen::Vector3f& a, const Eigen::Vector3f& ab, float ab2) {
  float t = ab2 > 0 ? (p - a).dot(ab) / ab2 : 0.0f;
  t = std::min(1.0f, std::max(0.0f, t));
  return (p - a - t * ab).squaredNorm();
}

class LocalHist final : public HistExtractor {
 public:
  /// A pixel farther than this from every bone is left out (mask noise, background), m.
  static constexpr float kMaxBoneDistance = 0.35f;
  /// A bone needs this many pixels for a valid histogram.
  static constexpr int kMinPixels = 20;

  explicit LocalHist(const ReidOptions& o) : HistExtractor(o, "local-hist") {}

  /// Each masked depth pixel with a valid depth is back-projected and assigned to the nearest bone
  /// segment (Skeleton::bones) in 3D; its colour is the colour pixel over it.
  Signature compute(const PersonView& view) const override {
    person_px::checkColourView(view, name());
    person_px::checkDepthView(view, name());
    Signature sig = person_px::emptySignature(view, name(), Metric::Bhattacharyya, false);
    const Skeleton& sk = view.skeleton;
    const auto& bones = Skeleton::bones(sk.jointSet());
    const int nb = int(bones.size());
    sig.rows = cv::Mat::zeros(nb, dims(), CV_32F);
    sig.valid.assign(std::size_t(nb), 0);
    struct Seg { Eigen::Vector3f a, ab; float ab2; };
    std::vector<Seg> segs;
    std::vector<int> seg_bone;
    for (int b = 0; b < nb; ++b) {
      const Eigen::Vector3d& pa = sk[std::size_t(bones[std::size_t(b)].first)].position;
      const Eigen::Vector3d& pb = sk[std::size_t(bones[std::size_t(b)].second)].position;
      if (!pa.allFinite() || !pb.allFinite()) continue;
      const Eigen::Vector3f a = pa.cast<float>(), ab = (pb - pa).cast<float>();
      segs.push_back({a, ab, ab.squaredNorm()});
      seg_bone.push_back(b);
    }
    if (segs.empty()) return sig;
    std::vector<int> count(std::size_t(nb), 0);
    const cv::Mat& c = view.frame.color;
    const cv::Mat& m = view.mask;
    const float max_d2 = kMaxBoneDistance * kMaxBoneDistance;
    person_px::forEachPersonPoint(view, [&](int u, int v, const Eigen::Vector3f& p) {
      float best = max_d2;
      int bi = -1;
      for (std::size_t k = 0; k < segs.size(); ++k) {
        const float d2 = segmentDist2(p, segs[k].a, segs[k].ab, segs[k].ab2);
        if (d2 < best) best = d2, bi = seg_bone[k];
      }
      if (bi < 0) return;
      const cv::Point cp = person_px::mapPixel({float(u), float(v)}, m.cols, m.rows, c.cols, c.rows);
      sig.rows.ptr<float>(bi)[rgbBin(c.at<cv::Vec3b>(cp), bins())] += 1.0f;
      ++count[std::size_t(bi)];
    });
    for (int b = 0; b < nb; ++b) {
      float* row = sig.rows.ptr<float>(b);
      if (count[std::size_t(b)] >= kMinPixels && normalizeRow(row, dims())) {
        sig.valid[std::size_t(b)] = 1;
      } else {
        std::fill(row, row + dims(), 0.0f);
      }
    }
    return sig;
  }
};

class SiftKeypoints final : public Extractor {
 public:
  /// The strongest keypoints kept (OpenCV's SIFT nfeatures).
  static constexpr int kMaxKeypoints = 200;
  /// Margin of the crop around the person's mask, colour pixels (SIFT's support near the edge).
  static constexpr int kCropMargin = 16;

  explicit SiftKeypoints(const ReidOptions&) {}
  const std::string& name() const override { return name_; }
  Metric metric() const override { return Metric::KeypointRatio; }
  bool perJoint() const override { return false; }
  int dims() const override { return 128; }

  /// OpenCV SIFT (default parameters, nfeatures 200) detect + compute on the grey colour image
  /// cropped to the person's bounding box (+ margin), detection restricted to the mask.
  Signature compute(const PersonView& view) const override {
    person_px::checkColourView(view, name_);
    Signature sig = person_px::emptySignature(view, name_, Metric::KeypointRatio, false);
    sig.rows = cv::Mat(0, 128, CV_32F);
    const cv::Mat& c = view.frame.color;
    cv::Mat mask = view.mask;
    if (mask.size() != c.size()) cv::resize(view.mask, mask, c.size(), 0, 0, cv::INTER_NEAREST);
    cv::Rect box = cv::boundingRect(mask);
    if (box.area() == 0) return sig;
    box = cv::Rect(box.x - kCropMargin, box.y - kCropMargin, box.width + 2 * kCropMargin, box.height + 2 * kCropMargin) &
          cv::Rect(0, 0, c.cols, c.rows);
    cv::Mat grey;
    cv::cvtColor(c(box), grey, cv::COLOR_BGR2GRAY);
    cv::Ptr<cv::SIFT> sift = cv::SIFT::create(kMaxKeypoints);
    std::vector<cv::KeyPoint> kps;
    cv::Mat desc;
    sift->detectAndCompute(grey, mask(box), kps, desc);
    if (desc.empty()) return sig;
    if (desc.rows > kMaxKeypoints) desc = desc.rowRange(0, kMaxKeypoints);
    desc.convertTo(sig.rows, CV_32F);
    sig.valid.assign(std::size_t(sig.rows.rows), 1);
    return sig;
  }

 private:
  std::string name_ = "sift-keypoints";
};

}  // namespace

}  // namespace rgbd_people::reid::detail

namespace rgbd_people::reid {

Signature colorSamplesSignature(const std::vector<cv::Vec3b>& bgr, const ReidOptions& options) {
  const int bins = options.hist_bins;
  if (bins < 2 || bins > 64) throw Error("reid", "hist_bins: must be in [2, 64]");
  Signature sig;
  sig.method = "global-hist";
  sig.metric = Metric::Bhattacharyya;
  sig.per_joint = false;
  sig.rows = cv::Mat::zeros(1, bins * bins * bins, CV_32F);
  float* h = sig.rows.ptr<float>(0);
  for (const cv::Vec3b& c : bgr) h[detail::rgbBin(c, bins)] += 1.0f;
  sig.valid.assign(1, detail::normalizeRow(h, sig.rows.cols) ? 1 : 0);
  return sig;
}

}  // namespace rgbd_people::reid

namespace rgbd_people::reid::detail {

std::unique_ptr<Extractor> makeBaselineExtractor(const ReidOptions& options) {
  if (options.method == "global-hist") return std::make_unique<GlobalHist>(options);
  if (options.method == "local-hist") return std::make_unique<LocalHist>(options);
  if (options.method == "sift-keypoints") return std::make_unique<SiftKeypoints>(options);
  return nullptr;
}

}  // namespace rgbd_people::reid::detail
