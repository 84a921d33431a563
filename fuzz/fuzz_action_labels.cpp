// Fuzzes the UTKinect action label parser (actionLabel.txt: "sNN_eMM" then "action: start end").
#include <cstddef>
#include <cstdint>
#include <string>

#include "rgbd_people/core/error.h"
#include "rgbd_people/io/skeleton_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto labels = rgbd_people::parseUtkinectLabels(text, "fuzz/actionLabel.txt");
    for (const auto& [name, segments] : labels)
      for (const auto& s : segments)
        if (s.start < 0 || s.end < s.start || s.label.empty()) __builtin_trap();
  } catch (const rgbd_people::Error&) {
  }
  return 0;
}
