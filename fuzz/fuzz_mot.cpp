// Fuzzes the MOTChallenge CSV reader. A successful parse must survive a write / read round trip.
#include <cstddef>
#include <cstdint>
#include <string>

#include "rgbd_people/core/error.h"
#include "rgbd_people/io/mot.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto rows = rgbd_people::parseMot(text, "fuzz/gt.txt");
    std::string out;
    for (const auto& r : rows) out += rgbd_people::toMotLine(r) + "\n";  // must not throw
    const auto again = rgbd_people::parseMot(out, "fuzz/roundtrip.txt");
    if (again.size() != rows.size()) __builtin_trap();
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const auto& a = rows[i];
      const auto& b = again[i];
      if (a.frame != b.frame || a.id != b.id || a.box != b.box || a.confidence != b.confidence ||
          a.ground_truth != b.ground_truth || a.object_class != b.object_class || a.visibility != b.visibility ||
          a.xyz != b.xyz)
        __builtin_trap();
    }
  } catch (const rgbd_people::Error&) {
  }
  return 0;
}
