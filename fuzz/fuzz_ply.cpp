// Fuzzes the PLY reader: parsePly. Invariants checked: a returned cloud has one colour and one label
// per point (or none), and a small parsed cloud survives an encode / parse round trip in every
// encoding bit for bit, comments included.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "cloud_round_trip.h"
#include "rgbd_people/core/error.h"
#include "rgbd_people/io/ply.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rgbd_people;
  PlyCloud cloud;
  try {
    cloud = parsePly(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.ply");
  } catch (const Error&) {
    return 0;
  }
  const std::size_t n = cloud.cloud.xyz.size();
  if (!cloud.cloud.bgr.empty() && cloud.cloud.bgr.size() != n) __builtin_trap();
  if (!cloud.cloud.label.empty() && cloud.cloud.label.size() != n) __builtin_trap();
  if (n > 4096) return 0;
  for (PlyEncoding e : {PlyEncoding::Ascii, PlyEncoding::BinaryLittleEndian, PlyEncoding::BinaryBigEndian}) {
    const PlyCloud again = parsePly(encodePly(cloud, e), "fuzz-roundtrip.ply");  // must not throw
    if (again.encoding != e || again.comments != cloud.comments || !fuzz::sameCloud(cloud.cloud, again.cloud))
      __builtin_trap();
  }
  return 0;
}
