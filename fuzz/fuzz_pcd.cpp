// Fuzzes the PCD reader: parsePcd, then pcdToFrame for organized clouds. Invariants checked:
// a returned frame validates, and a small parsed cloud survives an encode / parse round trip in
// every encoding bit for bit (labels included).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "cloud_round_trip.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/io/pcd.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rgbd_people;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  PcdCloud cloud;
  try {
    cloud = parsePcd(bytes, "fuzz.pcd");
  } catch (const Error&) {
    return 0;
  }
  if (cloud.size() != static_cast<std::size_t>(cloud.width) * static_cast<std::size_t>(cloud.height)) __builtin_trap();
  if (cloud.hasColor() && cloud.cloud.bgr.size() != cloud.size()) __builtin_trap();
  if (cloud.organized()) {
    Frame frame;
    try {
      frame = pcdToFrame(cloud);
    } catch (const Error&) {
      return 0;
    }
    try {
      frame.validate();
    } catch (const Error&) {
      __builtin_trap();  // the reader must only return consistent frames
    }
  }
  if (cloud.size() <= 4096) {
    for (PcdEncoding e : {PcdEncoding::Ascii, PcdEncoding::Binary, PcdEncoding::BinaryCompressed}) {
      const PcdCloud again = parsePcd(encodePcd(cloud, e), "fuzz-roundtrip.pcd");  // must not throw
      if (!fuzz::sameCloud(cloud.cloud, again.cloud)) __builtin_trap();
    }
  }
  return 0;
}
