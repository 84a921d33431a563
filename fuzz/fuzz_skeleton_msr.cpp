// Fuzzes the MSR Action3D skeleton3D parser (20 rows of "x y z c" per frame).
#include <cstddef>
#include <cstdint>
#include <string>

#include "rgbd_people/core/error.h"
#include "rgbd_people/io/skeleton_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto s = rgbd_people::parseMsrAction3dSkeleton(text, "fuzz/a01_s01_e01_skeleton3D.txt");
    // invariants of a successful parse
    if (s.frames.empty() || s.zero_frames > s.frames.size() || (s.all_zero != (s.zero_frames == s.frames.size())))
      __builtin_trap();
    for (const auto& f : s.frames)
      if (f.skeletons.size() != 1 || !f.skeletons[0].finite()) __builtin_trap();
  } catch (const rgbd_people::Error&) {
  }
  return 0;
}
