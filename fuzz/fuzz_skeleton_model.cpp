// Fuzzes the reader of body-part forest files (docs/skeleton-model-format.md). Each input is parsed
// as is and, when it is long enough, once more with its CRC32 repaired (header payload size and
// trailing CRC rewritten), so the structural checks behind the CRC get fuzzed too. A parsed forest
// also classifies a small crop (traversal on fuzzed trees and leaves) and is serialized again.
#include <cstddef>
#include <cstdint>
#include <string>

#include "pose/forest_impl.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/pose/forest.h"

namespace {

void run(const std::string& bytes) {
  try {
    const rgbd_people::pose::BodyPartForest f = rgbd_people::pose::BodyPartForest::parse(bytes, "fuzz");
    rgbd_people::pose::PersonCrop crop;
    crop.depth = cv::Mat(12, 8, CV_32FC1, cv::Scalar(10.0f));
    crop.mask = cv::Mat(12, 8, CV_8UC1, cv::Scalar(0));
    for (int y = 2; y < 10; ++y)
      for (int x = 2; x < 6; ++x) {
        crop.depth.at<float>(y, x) = 0.05f + 0.3f * static_cast<float>(y);
        crop.mask.at<std::uint8_t>(y, x) = 255;
      }
    rgbd_people::pose::PixelProbabilities out;
    f.classify(crop, 1, 0, 10.0f, out);
    if (rgbd_people::pose::BodyPartForest::parse(f.serialize(), "again").serialize() != f.serialize()) __builtin_trap();
  } catch (const rgbd_people::Error&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  run(bytes);
  if (bytes.size() >= 24) {  // magic + version + payload size ... + CRC
    const std::uint64_t payload = bytes.size() - 24;
    for (int i = 0; i < 8; ++i) bytes[12 + static_cast<std::size_t>(i)] = static_cast<char>((payload >> (8 * i)) & 0xFF);
    const std::uint32_t crc = rgbd_people::pose::forestCrc32(bytes.data() + 20, static_cast<std::size_t>(payload));
    for (int i = 0; i < 4; ++i) bytes[bytes.size() - 4 + static_cast<std::size_t>(i)] = static_cast<char>((crc >> (8 * i)) & 0xFF);
    run(bytes);
  }
  return 0;
}
