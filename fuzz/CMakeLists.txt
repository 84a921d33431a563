# Built only in the clang sub-build (cmake/Fuzz.cmake): one libFuzzer executable per fuzz_*.cpp.
file(GLOB fuzz_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(src ${fuzz_srcs})
  get_filename_component(target ${src} NAME_WE)
  add_executable(${target} ${src})
  target_link_libraries(${target} PRIVATE rgbd_people_io rgbd_people_sim rgbd_people_detect nlohmann_json::nlohmann_json yaml-cpp)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
# The gallery reader lives in the reid room, which the fuzz sub-build does not build (its rooms are
# listed in the top CMakeLists.txt): the reid target compiles the three sources it needs itself.
if(TARGET fuzz_reid_gallery)
  target_sources(fuzz_reid_gallery PRIVATE ${PROJECT_SOURCE_DIR}/src/reid/matching.cpp
                 ${PROJECT_SOURCE_DIR}/src/reid/signature.cpp ${PROJECT_SOURCE_DIR}/src/reid/options.cpp)
  target_link_libraries(fuzz_reid_gallery PRIVATE opencv_imgproc)
endif()
# The body-part forest reader lives in the pose room, not built here either: compile its one source.
if(TARGET fuzz_skeleton_model)
  target_sources(fuzz_skeleton_model PRIVATE ${PROJECT_SOURCE_DIR}/src/pose/forest.cpp)
  target_include_directories(fuzz_skeleton_model PRIVATE ${PROJECT_SOURCE_DIR}/src)
endif()
