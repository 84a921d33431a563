// Fuzzes the image pair decoding from memory: the input as a depth image file (PNG/TIFF/JPEG), as a
// colour image beside a fixed valid depth image, and as a TUM associations file.
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "rgbd_people/core/error.h"
#include "rgbd_people/io/image_pairs.h"

namespace {

const std::string& validDepthPng() {
  static const std::string png = [] {
    cv::Mat depth(3, 4, CV_16UC1, cv::Scalar(1000));
    std::vector<uchar> bytes;
    cv::imencode(".png", depth, bytes);
    return std::string(bytes.begin(), bytes.end());
  }();
  return png;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  rgbd_people::SourceOptions options;
  try {
    const rgbd_people::Frame f = rgbd_people::decodeImagePair(bytes, "", "fuzz", options);
    f.validate();
  } catch (const rgbd_people::Error&) {
  }
  try {
    const rgbd_people::Frame f = rgbd_people::decodeImagePair(validDepthPng(), bytes, "fuzz", options);
    f.validate();
  } catch (const rgbd_people::Error&) {
  }
  try {
    (void)rgbd_people::parseAssociations(bytes, "fuzz");
  } catch (const rgbd_people::Error&) {
  }
  (void)rgbd_people::stampFromName(bytes.substr(0, 64));
  return 0;
}
