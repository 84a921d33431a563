// Fuzzes the JSON Lines readers for detections and tracks. A successful parse must survive a
// write / read round trip: the same number of frames, and writing again gives the same text.
#include <cstddef>
#include <cstdint>
#include <string>

#include "rgbd_people/core/error.h"
#include "rgbd_people/io/jsonl.h"

namespace {

template <class Frames>
void roundTrip(const Frames& frames, Frames (*parse)(const std::string&, const std::string&)) {
  std::string text;
  for (const auto& f : frames) text += rgbd_people::toJsonLine(f) + "\n";
  const Frames again = parse(text, "fuzz/roundtrip.jsonl");  // must not throw
  if (again.size() != frames.size()) __builtin_trap();
  std::string text2;
  for (const auto& f : again) text2 += rgbd_people::toJsonLine(f) + "\n";
  if (text2 != text) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    roundTrip(rgbd_people::parseDetectionsJsonl(text, "fuzz/detections.jsonl"), &rgbd_people::parseDetectionsJsonl);
  } catch (const rgbd_people::Error&) {
  }
  try {
    roundTrip(rgbd_people::parseTracksJsonl(text, "fuzz/tracks.jsonl"), &rgbd_people::parseTracksJsonl);
  } catch (const rgbd_people::Error&) {
  }
  return 0;
}
