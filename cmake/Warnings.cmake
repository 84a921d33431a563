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
