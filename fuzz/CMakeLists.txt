# Built only in the clang sub-build (cmake/Fuzz.cmake): one libFuzzer executable per fuzz_*.cpp.
file(GLOB fuzz_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(src ${fuzz_srcs})
  get_filename_component(target ${src} NAME_WE)
  add_executable(${target} ${src})
  target_link_libraries(${target} PRIVATE rgbd_people_io rgbd_people_sim rgbd_people_detect nlohmann_json::nlohmann_json yaml-cpp)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
