// SURF descriptor (Bay, Tuytelaars, Van Gool, ECCV 2006 / CVIU 2008) at the skeleton joints, the
// project's own implementation (OpenCV's xfeatures2d, which holds SURF, is not in Debian's build).
// Upright SURF (U-SURF): no orientation assignment, people stand upright in front of the camera.
// docs/reid-descriptors-3d.md describes it.
#include <array>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "factories.h"
#include "person_pixels.h"
#include "rgbd_people/core/error.h"

namespace rgbd_people::reid::detail {

namespace {

constexpr int kSamples = 20;   // 20 x 20 sample points over the 20s x 20s window
constexpr int kSub = 4;        // 4 x 4 subregions of 5 x 5 samples
constexpr int kDims = kSub * kSub * 4;

/// Integral image of a grey ROI, sampled bilinearly: exact box sums of the piecewise-constant image
/// over real-valued rectangles (pixel-centre coordinates of the full image).
class BoxSums {
 public:
  BoxSums(const cv::Mat& grey, cv::Rect roi) : roi_(roi) { cv::integral(grey(roi), sum_, CV_64F); }
  /// Sum of the image over [x0, x1] x [y0, y1] (pixel (u, v) covers [u - 0.5, u + 0.5]).
  double box(double x0, double y0, double x1, double y1) const {
    return at(x1, y1) - at(x0, y1) - at(x1, y0) + at(x0, y0);
  }
  /// True when the rectangle lies inside the ROI.
  bool inside(double x0, double y0, double x1, double y1) const {
    return x0 >= roi_.x - 0.5 && y0 >= roi_.y - 0.5 && x1 <= roi_.x + roi_.width - 0.5 &&
           y1 <= roi_.y + roi_.height - 0.5;
  }

 private:
  double at(double x, double y) const {
    const double X = x + 0.5 - roi_.x, Y = y + 0.5 - roi_.y;
    const int W = sum_.cols - 1, H = sum_.rows - 1;
    int x0 = int(std::floor(X)), y0 = int(std::floor(Y));
    x0 = std::min(std::max(x0, 0), W - 1);
    y0 = std::min(std::max(y0, 0), H - 1);
    const double fx = std::min(std::max(X - x0, 0.0), 1.0), fy = std::min(std::max(Y - y0, 0.0), 1.0);
    const double* r0 = sum_.ptr<double>(y0);
    const double* r1 = sum_.ptr<double>(y0 + 1);
    return (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x0 + 1]) + fy * ((1 - fx) * r1[x0] + fx * r1[x0 + 1]);
  }
  cv::Rect roi_;
  cv::Mat sum_;
};

/// Gaussian weights (sigma = 3.3 s) of the 20 x 20 sample grid; in units of s they do not depend on s.
const std::array<float, kSamples * kSamples>& gaussWeights() {
  static const std::array<float, kSamples * kSamples> w = [] {
    std::array<float, kSamples * kSamples> t{};
    const double sigma = 3.3;
    for (int j = 0; j < kSamples; ++j)
      for (int i = 0; i < kSamples; ++i) {
        const double dx = i - 9.5, dy = j - 9.5;
        t[std::size_t(j * kSamples + i)] = float(std::exp(-(dx * dx + dy * dy) / (2 * sigma * sigma)));
      }
    return t;
  }();
  return w;
}

/// Upright SURF at (kx, ky), scale s: Haar responses of side 2s at 20 x 20 points spaced s,
/// Gaussian-weighted, summed per 4 x 4 subregion as (sum dx, sum dy, sum |dx|, sum |dy|), unit length.
/// Samples whose wavelet leaves the image are skipped. A uniform patch stays all zero.
void surfDescriptor(const BoxSums& I, double kx, double ky, double s, float* out) {
  std::fill(out, out + kDims, 0.0f);
  const auto& gw = gaussWeights();
  const double h = s, norm = 1.0 / (2.0 * h * h);  // half-box area: responses are mean differences
  for (int j = 0; j < kSamples; ++j) {
    const double sy = ky + (j - 9.5) * s;
    for (int i = 0; i < kSamples; ++i) {
      const double sx = kx + (i - 9.5) * s;
      if (!I.inside(sx - h, sy - h, sx + h, sy + h)) continue;
      const double dx = (I.box(sx, sy - h, sx + h, sy + h) - I.box(sx - h, sy - h, sx, sy + h)) * norm;
      const double dy = (I.box(sx - h, sy, sx + h, sy + h) - I.box(sx - h, sy - h, sx + h, sy)) * norm;
      const float g = gw[std::size_t(j * kSamples + i)];
      float* d = out + ((j / 5) * kSub + (i / 5)) * 4;
      d[0] += float(g * dx);
      d[1] += float(g * dy);
      d[2] += float(g * std::abs(dx));
      d[3] += float(g * std::abs(dy));
    }
  }
  double n2 = 0;
  for (int k = 0; k < kDims; ++k) n2 += double(out[k]) * out[k];
  // Below 1e-3 grey levels in norm the patch is uniform (what is left is rounding of the integral image).
  if (n2 > 1e-6) {
    const float inv = float(1.0 / std::sqrt(n2));
    for (int k = 0; k < kDims; ++k) out[k] *= inv;
  } else {
    std::fill(out, out + kDims, 0.0f);
  }
}

class SurfExtractor final : public Extractor {
 public:
  explicit SurfExtractor(const ReidOptions& options) : options_(options) {}
  const std::string& name() const override { return name_; }
  Metric metric() const override { return Metric::L2; }
  bool perJoint() const override { return true; }
  int dims() const override { return kDims; }

  Signature compute(const PersonView& view) const override {
    person_px::checkColourView(view, name_);
    Signature sig = person_px::emptySignature(view, name_, Metric::L2, true);
    const std::size_t n = view.skeleton.size();
    sig.rows = cv::Mat::zeros(int(n), kDims, CV_32F);
    sig.valid.assign(n, 0);
    const std::vector<JointKeypoint> kps = jointKeypoints(view, options_);
    const cv::Mat& colour = view.frame.color;

    // Joints to describe and the ROI their windows (half side 10 s + wavelet s = 11 s) cover.
    std::vector<int> todo;
    cv::Rect roi;
    for (int i : signatureJoints(view.skeleton.jointSet(), options_.no_hands_feet)) {
      const JointKeypoint& kp = kps[std::size_t(i)];
      const double s = kp.radius_px / 10.0;
      if (!kp.valid || !(s >= 0.25) || !person_px::onMask(view, kp.pixel)) continue;
      const double half = 11.0 * s + 2.0;
      const cv::Rect box(int(std::floor(kp.pixel.x - half)), int(std::floor(kp.pixel.y - half)),
                         int(std::ceil(2 * half)) + 1, int(std::ceil(2 * half)) + 1);
      roi = todo.empty() ? box : (roi | box);
      todo.push_back(i);
    }
    roi &= cv::Rect(0, 0, colour.cols, colour.rows);
    if (todo.empty() || roi.area() == 0) return sig;
    cv::Mat grey;
    cv::cvtColor(colour(roi), grey, cv::COLOR_BGR2GRAY);
    const BoxSums sums(grey, cv::Rect(0, 0, roi.width, roi.height));
    for (int i : todo) {
      const JointKeypoint& kp = kps[std::size_t(i)];
      surfDescriptor(sums, kp.pixel.x - roi.x, kp.pixel.y - roi.y, kp.radius_px / 10.0, sig.rows.ptr<float>(i));
      sig.valid[std::size_t(i)] = 1;
    }
    return sig;
  }

 private:
  ReidOptions options_;
  std::string name_ = "surf";
};

}  // namespace

std::unique_ptr<Extractor> makeSurfExtractor(const ReidOptions& options) {
  if (options.method != "surf") return nullptr;
  return std::make_unique<SurfExtractor>(options);
}

}  // namespace rgbd_people::reid::detail
