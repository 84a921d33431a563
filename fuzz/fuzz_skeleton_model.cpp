// Fuzzes the reader of body-part forest files (docs/skeleton-model-format.md); a parsed forest also
// classifies a small crop, so traversal runs on fuzzed trees and leaves.
#include <cstddef>
#include <cstdint>
#include <string>

#include "rgbd_people/core/error.h"
#include "rgbd_people/pose/forest.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const rgbd_people::pose::BodyPartForest f =
        rgbd_people::pose::BodyPartForest::parse(std::string(reinterpret_cast<const char*>(data), size), "fuzz");
    rgbd_people::pose::PersonCrop crop;
    crop.depth = cv::Mat(12, 8, CV_32FC1, cv::Scalar(10.0f));
    crop.mask = cv::Mat(12, 8, CV_8UC1, cv::Scalar(0));
    for (int y = 2; y < 10; ++y)
      for (int x = 2; x < 6; ++x) {
        crop.depth.at<float>(y, x) = 1.0f + 0.1f * static_cast<float>(y);
        crop.mask.at<std::uint8_t>(y, x) = 255;
      }
    rgbd_people::pose::PixelProbabilities out;
    f.classify(crop, 1, 0, 10.0f, out);
    (void)f.serialize();
  } catch (const rgbd_people::Error&) {
  }
  return 0;
}
