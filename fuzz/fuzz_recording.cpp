// Fuzzes the recording format's text parsers: the header, the frame index, the ground truth and
// the action list, each on the same input (a single input may be any of them).
#include <cstddef>
#include <cstdint>
#include <string>

#include "rgbd_people/core/error.h"
#include "rgbd_people/io/recording.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try { (void)rgbd_people::parseRecordingInfo(text, "fuzz"); } catch (const rgbd_people::Error&) {}
  try { (void)rgbd_people::parseFrameIndex(text, "fuzz"); } catch (const rgbd_people::Error&) {}
  try { (void)rgbd_people::parseGroundTruth(text, "fuzz"); } catch (const rgbd_people::Error&) {}
  try { (void)rgbd_people::parseActions(text, "fuzz"); } catch (const rgbd_people::Error&) {}
  try { (void)rgbd_people::skeletonFromJson(text, "fuzz"); } catch (const rgbd_people::Error&) {}
  return 0;
}
