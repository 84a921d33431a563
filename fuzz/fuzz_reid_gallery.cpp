// Fuzzes the reader of re-identification gallery files (docs/reid-gallery-format.md); a parsed
// gallery also ranks its first frame as a probe, so the distances run on fuzzed signatures.
#include <cstddef>
#include <cstdint>
#include <string>

#include "rgbd_people/core/error.h"
#include "rgbd_people/reid/matching.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const rgbd_people::reid::Gallery g =
        rgbd_people::reid::Gallery::parse(std::string(reinterpret_cast<const char*>(data), size), "fuzz");
    if (!g.empty()) (void)g.rank(g.signatures().front());
  } catch (const rgbd_people::Error&) {
  }
  return 0;
}
