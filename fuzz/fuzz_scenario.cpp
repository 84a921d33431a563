// Fuzzes the synthetic world's scenario YAML parser (docs/simulator.md, "Scenario files").
#include <cstddef>
#include <cstdint>
#include <string>

#include "rgbd_people/core/error.h"
#include "rgbd_people/sim/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)rgbd_people::sim::parseScenario(std::string(reinterpret_cast<const char*>(data), size), "fuzz");
  } catch (const rgbd_people::Error&) {
  }
  return 0;
}
