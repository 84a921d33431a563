// Fuzzes the parser of linear SVM files in PCL's YAML format (docs/detection-classifier.md); a parsed
// SVM that fits PCL's HOG also builds a classifier and scores one small image, so the window
// extraction and the HOG run on fuzzed window sizes.
#include <cstddef>
#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

#include "rgbd_people/core/error.h"
#include "rgbd_people/detect/person_classifier.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const rgbd_people::detect::LinearSvm svm =
        rgbd_people::detect::parseLinearSvm(std::string(reinterpret_cast<const char*>(data), size), "fuzz");
    if (svm.window_width * svm.window_height <= 64 * 128) {
      const auto c = rgbd_people::detect::makePclClassifier(svm);
      const cv::Mat image(48, 40, CV_8UC3, cv::Scalar(30, 140, 220));
      (void)c->score(image, cv::Rect2d(5, 4, 15, 30));
    }
  } catch (const rgbd_people::Error&) {
  }
  return 0;
}
