// Fuzzes the intrinsics YAML parser. Whatever it accepts must be valid and must survive a
// write/parse round trip unchanged (a failure there is a bug, reported by abort()).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "rgbd_people/core/error.h"
#include "rgbd_people/io/intrinsics_yaml.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  rgbd_people::Intrinsics k;
  try {
    k = rgbd_people::parseIntrinsicsYaml(text, "fuzz");
  } catch (const rgbd_people::Error&) {
    return 0;
  }
  if (!k.valid()) std::abort();
  if (rgbd_people::parseIntrinsicsYaml(rgbd_people::intrinsicsYamlText(k), "fuzz") != k) std::abort();
  return 0;
}
