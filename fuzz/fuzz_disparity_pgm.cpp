// Fuzzes the disparity PGM parser and the disparity-to-depth conversion from memory, in both byte
// orders, with and without the 90-degree rotation.
#include <cstddef>
#include <cstdint>

#include "rgbd_people/core/error.h"
#include "rgbd_people/io/disparity_pgm.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rgbd_people;
  SourceOptions options;
  options.rotate90 = (size & 1) != 0;
  try {
    const Frame f = decodeDisparityPgm(data, size, "fuzz", options, PgmByteOrder::LittleEndian);
    f.validate();
  } catch (const Error&) {
  }
  try {
    (void)parsePgm(data, size, "fuzz", PgmByteOrder::BigEndian);
  } catch (const Error&) {
  }
  return 0;
}
