// HOG + linear SVM people classification of a candidate's theoretical box (thesis 3.4): OpenCV's
// built-in Dalal-Triggs detector, or a linear SVM file in PCL's format scored with PCL's own HOG
// variant (pcl::people::HOG / PersonClassifier), re-implemented here without PCL.
#pragma once

#include <memory>
#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>
#include <string>
#include <vector>

#include "rgbd_people/detect/options.h"

namespace rgbd_people::detect {

/// A linear SVM in PCL's YAML format (trainedLinearSVMForPeopleDetectionWithHOG.yaml).
struct LinearSvm {
  int window_height = 128, window_width = 64;  ///< classification window, pixels
  std::vector<float> weights;                  ///< one per HOG feature
  double bias = 0.0;                           ///< PCL's "SVM_offset"
};
/// Parses PCL's SVM YAML from memory (fuzz entry point); `source` names it in errors.
LinearSvm parseLinearSvm(const std::string& text, const std::string& source);
/// Loads an SVM file; Error(path, ...) when missing or invalid.
LinearSvm loadLinearSvm(const std::string& path);

/// Scores candidate boxes. Not thread-safe (reuses buffers); one per thread.
class PersonClassifier {
 public:
  virtual ~PersonClassifier() = default;
  /// The SVM score of the theoretical box `box` (colour pixels: top = head top, bottom = ground,
  /// width = height / 2) in the BGR image; the window is cut, padded and resized exactly as
  /// pcl::people::PersonClassifier::evaluate does (height = box.height, centre = box centre).
  /// Larger = more person-like. Throws Error for an image that is not CV_8UC3.
  virtual double score(const cv::Mat& bgr, const cv::Rect2d& box) = 0;
  /// The default threshold of this classifier (DetectorOptions::min_confidence_*).
  virtual double threshold() const = 0;
  virtual std::string name() const = 0;
};

/// OpenCV's Dalal-Triggs people detector (HOGDescriptor::getDefaultPeopleDetector(), 64x128).
std::unique_ptr<PersonClassifier> makeOpenCvClassifier(const DetectorOptions& options = {});
/// PCL's HOG variant with a linear SVM in PCL's format.
std::unique_ptr<PersonClassifier> makePclClassifier(const LinearSvm& svm, const DetectorOptions& options = {});
/// The windows and features behind the scores, for checks and inspection (additive to the lead's interface):
/// the 64x128 BGR window the OpenCV classifier scores for `box` (PCL's box geometry and black padding,
/// cv::resize: area when shrinking, bilinear when enlarging).
cv::Mat openCvWindow(const cv::Mat& bgr, const cv::Rect2d& box);
/// The window PCL's PersonClassifier::evaluate cuts for `box` in PCL's float layout (planes r, g, b,
/// each column-major, values / 255; PCL's own resize). Empty when the box rounds to zero height.
std::vector<float> pclWindow(const cv::Mat& bgr, const cv::Rect2d& box, int window_width = 64, int window_height = 128);
/// PCL's HOG (pcl::people::HOG::compute) of a window in that layout: 36 * (w/8 - 2) * (h/8 - 2) floats.
std::vector<float> pclHog(const std::vector<float>& window, int window_width = 64, int window_height = 128);

/// The classifier DetectorOptions::classifier names ("opencv" or "pcl"; nullptr for "none").
/// Throws Error naming svm_file when "pcl" has no readable file.
std::unique_ptr<PersonClassifier> makeClassifier(const DetectorOptions& options);

}  // namespace rgbd_people::detect
