// HOG + linear SVM scoring of candidate boxes (thesis 3.4): OpenCV's Dalal-Triggs people detector and
// a linear SVM in PCL's format on PCL's HOG variant (docs/detection-classifier.md).
#include "rgbd_people/detect/person_classifier.h"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>
#include <sstream>

#include "detect/pcl_hog.h"
#include "rgbd_people/core/error.h"

namespace rgbd_people::detect {
namespace {

constexpr int kMinWindow = 24, kMaxWindow = 1024;
// Boxes beyond this (pixels, in size or position) are not candidates of any image.
constexpr double kMaxBoxCoordinate = 1e6;

std::string oneLine(std::string text) {
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  return text;
}

double number(const YAML::Node& node, const std::string& source, const std::string& what) {
  if (!node.IsScalar()) throw Error(source, what + " must be a number");
  std::string_view t = node.Scalar();
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  std::string lower(t);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower == ".nan" || lower == ".inf" || lower == "-.inf")  // YAML's spellings
    throw Error(source, what + " is not finite (" + printableExcerpt(node.Scalar()) + ")");
  double v = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || end != t.data() + t.size() || t.empty())
    throw Error(source, what + " '" + printableExcerpt(node.Scalar()) + "' is not a number");
  if (!std::isfinite(v)) throw Error(source, what + " is not finite (" + printableExcerpt(node.Scalar()) + ")");
  return v;
}

int windowSide(const YAML::Node& root, const char* key, const std::string& source) {
  const YAML::Node n = root[key];
  if (!n) throw Error(source, std::string("missing key '") + key + "'");
  const double v = number(n, source, key);
  if (v != std::floor(v) || v < kMinWindow || v > kMaxWindow || static_cast<int>(v) % 8 != 0)
    throw Error(source, std::string(key) + " " + printableExcerpt(n.Scalar()) +
                            " must be a multiple of 8 between 24 and 1024 (PCL's HOG uses 8-pixel cells)");
  return static_cast<int>(v);
}

void requireImage(const cv::Mat& bgr, const std::string& who) {
  if (bgr.empty()) throw Error(who, "empty image");
  if (bgr.type() != CV_8UC3) throw Error(who, "image must be CV_8UC3 (BGR), got type " + std::to_string(bgr.type()));
}

void requireBox(const cv::Rect2d& box, const std::string& who) {
  for (double v : {box.x, box.y, box.width, box.height})
    if (!std::isfinite(v) || std::abs(v) > kMaxBoxCoordinate)
      throw Error(who, "box coordinate " + std::to_string(v) + " is not finite or beyond 1e6 pixels");
}

// Centre and height of the box, in the float types PersonClassifier::evaluate takes.
struct PclBox {
  float height, xc, yc;
};
PclBox pclBox(const cv::Rect2d& box) {
  return {static_cast<float>(box.height), static_cast<float>(box.x + 0.5 * box.width),
          static_cast<float>(box.y + 0.5 * box.height)};
}

// The OpenCV window: PCL's box geometry (rounding included), black outside the image, cv::resize.
void cutOpenCvWindow(const cv::Mat& bgr, const cv::Rect2d& box, cv::Mat& padded, cv::Mat& window) {
  const double xc = box.x + 0.5 * box.width, yc = box.y + 0.5 * box.height;
  const int height = static_cast<int>(std::floor(box.height / 0.75 + 0.5));
  const int width = static_cast<int>(std::floor(box.height * 64.0 / (0.75 * 128.0) + 0.5));
  if (height <= 0 || width <= 0) {
    window.create(128, 64, CV_8UC3);
    window.setTo(cv::Scalar::all(0));
    return;
  }
  const int xmin = static_cast<int>(std::floor(xc - width / 2 + 0.5));  // integer halves as in PCL
  const int ymin = static_cast<int>(std::floor(yc - height / 2 + 0.5));
  const cv::Rect whole(xmin, ymin, width, height);
  const cv::Rect inside = whole & cv::Rect(0, 0, bgr.cols, bgr.rows);
  const int interpolation = height > 128 ? cv::INTER_AREA : cv::INTER_LINEAR;
  if (inside == whole) {  // no padding: resize the image region itself (resize reads only inside it)
    cv::resize(bgr(whole), window, cv::Size(64, 128), 0, 0, interpolation);
    return;
  }
  padded.create(height, width, CV_8UC3);
  padded.setTo(cv::Scalar::all(0));
  if (inside.area() > 0) bgr(inside).copyTo(padded(inside - cv::Point(xmin, ymin)));
  cv::resize(padded, window, cv::Size(64, 128), 0, 0, interpolation);
}

class OpenCvClassifier final : public PersonClassifier {
 public:
  explicit OpenCvClassifier(const DetectorOptions& o) : threshold_(o.min_confidence_opencv) {
    const std::vector<float> w = cv::HOGDescriptor::getDefaultPeopleDetector();
    weights_.assign(w.begin(), w.end() - 1);
    bias_ = w.back();
  }
  double score(const cv::Mat& bgr, const cv::Rect2d& box) override {
    requireImage(bgr, name());
    requireBox(box, name());
    cutOpenCvWindow(bgr, box, padded_, window_);
    hog_.compute(window_, features_);
    if (features_.size() != weights_.size())
      throw Error(name(), "HOG gave " + std::to_string(features_.size()) + " features, the detector has " +
                              std::to_string(weights_.size()) + " weights");
    double s = bias_;
    for (std::size_t i = 0; i < features_.size(); ++i) s += double(weights_[i]) * features_[i];
    return s;
  }
  double threshold() const override { return threshold_; }
  std::string name() const override { return "opencv"; }

 private:
  cv::HOGDescriptor hog_;  // the default: 64x128 window, 16x16 blocks, 8x8 cells, 9 bins, L2-Hys
  std::vector<float> weights_, features_;
  float bias_ = 0;
  double threshold_;
  cv::Mat padded_, window_;
};

class PclClassifier final : public PersonClassifier {
 public:
  PclClassifier(const LinearSvm& svm, const DetectorOptions& o)
      : svm_(svm), bias_(static_cast<float>(svm.bias)), threshold_(o.min_confidence_pcl),
        hog_(svm.window_width, svm.window_height) {
    if (static_cast<int>(svm_.weights.size()) != hog_.size())
      throw Error(name(), "the SVM has " + std::to_string(svm_.weights.size()) + " weights, PCL's HOG on " +
                              std::to_string(svm.window_width) + "x" + std::to_string(svm.window_height) +
                              " gives " + std::to_string(hog_.size()) + " features");
    features_.resize(hog_.size());
  }
  double score(const cv::Mat& bgr, const cv::Rect2d& box) override {
    requireImage(bgr, name());
    requireBox(box, name());
    const PclBox b = pclBox(box);
    if (!pcl_hog::extractWindow(bgr, b.height, b.xc, b.yc, svm_.window_width, svm_.window_height, window_))
      return std::numeric_limits<double>::quiet_NaN();  // PCL: a box of zero rounded height has no score
    hog_.compute(window_.data(), features_.data());
    double s = 0.0;  // PCL: float products summed in double, minus the float offset
    for (std::size_t i = 0; i < features_.size(); ++i) s += svm_.weights[i] * features_[i];
    return s - bias_;
  }
  double threshold() const override { return threshold_; }
  std::string name() const override { return "pcl"; }

 private:
  LinearSvm svm_;
  float bias_;
  double threshold_;
  pcl_hog::Hog hog_;
  std::vector<float> window_, features_;
};

}  // namespace

LinearSvm parseLinearSvm(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw Error(source, "not valid YAML: " + oneLine(e.what()));
  }
  LinearSvm svm;
  try {
    if (!root.IsMap()) throw Error(source, "an SVM file must be a map (window_height, window_width, b, weights)");
    for (const auto& kv : root) {
      if (!kv.first.IsScalar()) throw Error(source, "keys must be plain words");
      const std::string key = kv.first.Scalar();
      if (key != "window_height" && key != "window_width" && key != "b" && key != "weights")
        throw Error(source, "unknown key '" + printableExcerpt(key) + "' (expected window_height, window_width, b, weights)");
    }
    svm.window_height = windowSide(root, "window_height", source);
    svm.window_width = windowSide(root, "window_width", source);
    const YAML::Node b = root["b"];
    if (!b) throw Error(source, "missing key 'b' (the SVM offset)");
    svm.bias = number(b, source, "b");
    const YAML::Node w = root["weights"];
    if (!w) throw Error(source, "missing key 'weights'");
    if (!w.IsSequence()) throw Error(source, "weights must be a list of numbers");
    const std::size_t expected = static_cast<std::size_t>(pcl_hog::featureCount(svm.window_width, svm.window_height));
    if (w.size() != expected)
      throw Error(source, "weights has " + std::to_string(w.size()) + " values, PCL's HOG on a " +
                              std::to_string(svm.window_width) + "x" + std::to_string(svm.window_height) +
                              " window has " + std::to_string(expected) + " features");
    svm.weights.reserve(expected);
    for (std::size_t i = 0; i < w.size(); ++i) {
      const double v = number(w[i], source, "weights[" + std::to_string(i) + "]");
      if (std::abs(v) > std::numeric_limits<float>::max())
        throw Error(source, "weights[" + std::to_string(i) + "] is beyond float range");
      svm.weights.push_back(static_cast<float>(v));
    }
  } catch (const YAML::Exception& e) {
    throw Error(source, "malformed SVM file: " + oneLine(e.what()));
  }
  return svm;
}

LinearSvm loadLinearSvm(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path, "cannot open SVM file");
  std::stringstream s;
  s << in.rdbuf();
  if (in.bad()) throw Error(path, "read error");
  return parseLinearSvm(s.str(), path);
}

cv::Mat openCvWindow(const cv::Mat& bgr, const cv::Rect2d& box) {
  requireImage(bgr, "openCvWindow");
  requireBox(box, "openCvWindow");
  cv::Mat padded, window;
  cutOpenCvWindow(bgr, box, padded, window);
  return window;
}

std::vector<float> pclWindow(const cv::Mat& bgr, const cv::Rect2d& box, int window_width, int window_height) {
  requireImage(bgr, "pclWindow");
  requireBox(box, "pclWindow");
  if (window_width < kMinWindow || window_height < kMinWindow || window_width > kMaxWindow ||
      window_height > kMaxWindow || window_width % 8 || window_height % 8)
    throw Error("pclWindow", "window must be a multiple of 8 between 24 and 1024 pixels a side");
  const PclBox b = pclBox(box);
  std::vector<float> out;
  if (!pcl_hog::extractWindow(bgr, b.height, b.xc, b.yc, window_width, window_height, out)) out.clear();
  return out;
}

std::vector<float> pclHog(const std::vector<float>& window, int window_width, int window_height) {
  if (window_width < kMinWindow || window_height < kMinWindow || window_width > kMaxWindow ||
      window_height > kMaxWindow || window_width % 8 || window_height % 8)
    throw Error("pclHog", "window must be a multiple of 8 between 24 and 1024 pixels a side");
  if (window.size() != 3u * window_width * window_height)
    throw Error("pclHog", "window holds " + std::to_string(window.size()) + " floats, expected 3 x " +
                              std::to_string(window_width) + " x " + std::to_string(window_height));
  pcl_hog::Hog hog(window_width, window_height);
  std::vector<float> d(hog.size());
  hog.compute(window.data(), d.data());
  return d;
}

std::unique_ptr<PersonClassifier> makeOpenCvClassifier(const DetectorOptions& options) {
  return std::make_unique<OpenCvClassifier>(options);
}

std::unique_ptr<PersonClassifier> makePclClassifier(const LinearSvm& svm, const DetectorOptions& options) {
  return std::make_unique<PclClassifier>(svm, options);
}

std::unique_ptr<PersonClassifier> makeClassifier(const DetectorOptions& options) {
  if (options.classifier == ImageClassifier::OpenCV) return makeOpenCvClassifier(options);
  if (options.classifier == ImageClassifier::None) return nullptr;
  if (options.classifier == ImageClassifier::Pcl) {
    if (options.svm_file.empty())
      throw Error("detector: svm_file", "classifier 'pcl' needs svm_file (PCL's trainedLinearSVMForPeopleDetectionWithHOG.yaml)");
    return makePclClassifier(loadLinearSvm(options.svm_file), options);
  }
  throw Error("detector: classifier", "must be one of " + enumChoices<ImageClassifier>());
}

}  // namespace rgbd_people::detect
