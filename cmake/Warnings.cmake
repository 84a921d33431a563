function(rgbdp_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
endfunction()

# Precompiled headers for the targets whose translation units all parse the same heavy third-party
# headers (the CLI: CLI11, spdlog, nlohmann/json; the tests: GoogleTest, Eigen, OpenCV): built once per
# target. RGBDP_PCH=OFF turns them off (e.g. to check that every file includes what it uses).
option(RGBDP_PCH "Precompiled headers for the CLI and the test executables" ON)
function(rgbdp_precompile target)
  if(RGBDP_PCH)
    target_precompile_headers(${target} PRIVATE ${ARGN})
  endif()
endfunction()

# Unity (jumbo) builds for the CLI and the test executables: their files share the same template
# instantiations (CLI11, nlohmann/json, spdlog, GoogleTest, Eigen), which a unity batch generates once
# instead of once per file; this halves the CLI's compile time. Batches of RGBDP_UNITY_BATCH files
# keep both cores busy. RGBDP_UNITY=OFF compiles every file on its own (e.g. to check that each file
# includes what it uses, or for an incremental edit-compile loop).
option(RGBDP_UNITY "Unity builds for the CLI and the test executables" ON)
set(RGBDP_UNITY_BATCH 6 CACHE STRING "Files per unity translation unit")
function(rgbdp_unity target)
  if(RGBDP_UNITY)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${RGBDP_UNITY_BATCH})
  endif()
endfunction()
