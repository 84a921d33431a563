// Fuzzes the UTKinect-Action3D joints parser (frame number + 20 x y z per row, de-duplicated).
#include <cstddef>
#include <cstdint>
#include <string>

#include "rgbd_people/core/error.h"
#include "rgbd_people/io/skeleton_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto s = rgbd_people::parseUtkinectJoints(text, "fuzz/joints_s01_e01.txt");
    if (s.frames.empty() || s.zero_frames > s.frames.size()) __builtin_trap();
    for (std::size_t i = 0; i < s.frames.size(); ++i) {
      if (s.frames[i].skeletons.size() != 1 || !s.frames[i].skeletons[0].finite()) __builtin_trap();
      if (i > 0 && s.frames[i].frame <= s.frames[i - 1].frame) __builtin_trap();  // strictly increasing
    }
  } catch (const rgbd_people::Error&) {
  }
  return 0;
}
