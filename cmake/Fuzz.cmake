# libFuzzer targets need clang; the main build may use g++. So the fuzz targets live in a clang
# sub-build of this same source tree (RGBDP_FUZZ_ONLY: core, io, sim + fuzz/), and each target gets a
# short bounded run as a CTest test (fuzz.<name>), seeded with the real files from ../shared/data
# and the small seeds in fuzz/seeds/, after replaying its saved regressions in fuzz/regressions/.
find_program(RGBDP_CLANGXX NAMES clang++ clang++-14)
if(NOT RGBDP_CLANGXX)
  message(WARNING "clang++ not found: fuzz targets are not built (scripts/setup.sh installs clang)")
  return()
endif()
include(ExternalProject)
set(RGBDP_FUZZ_BUILD_DIR ${CMAKE_BINARY_DIR}/fuzz-build)
ExternalProject_Add(rgbdp_fuzz_build
  SOURCE_DIR ${PROJECT_SOURCE_DIR}
  BINARY_DIR ${RGBDP_FUZZ_BUILD_DIR}
  # -O1 with line tables only: ASan's usual optimisation level, readable stack traces, and a third
  # less compile time than RelWithDebInfo's -O2 -g.
  CMAKE_ARGS -DCMAKE_CXX_COMPILER=${RGBDP_CLANGXX} -DCMAKE_BUILD_TYPE=Fuzz "-DCMAKE_CXX_FLAGS_FUZZ=-O1 -gline-tables-only"
             -DRGBDP_FUZZ_ONLY=ON
             -DRGBDP_BUILD_TESTS=OFF -DRGBDP_BUILD_BENCH=OFF -DRGBDP_BUILD_FUZZ=OFF
  INSTALL_COMMAND ""
  BUILD_ALWAYS ON
  USES_TERMINAL_BUILD ON)

set(RGBDP_FUZZ_SECONDS 12 CACHE STRING "Seconds of fuzzing per target in the test suite")
file(GLOB fuzz_srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/fuzz/fuzz_*.cpp)
foreach(src ${fuzz_srcs})
  get_filename_component(target ${src} NAME_WE)
  string(REGEX REPLACE "^fuzz_" "" name ${target})
  add_test(NAME fuzz.${name}
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/run_fuzz.sh ${RGBDP_FUZZ_BUILD_DIR}/fuzz/${target} ${name}
                   ${RGBDP_FUZZ_SECONDS} ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/fuzz-work/${name})
  set_tests_properties(fuzz.${name} PROPERTIES TIMEOUT 300 LABELS fuzz)
endforeach()
