cmake_minimum_required(VERSION 3.22)
project(rgbd_people VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type: Release, Debug, RelWithDebInfo or Asan" FORCE)
endif()

# Asan: AddressSanitizer + UndefinedBehaviorSanitizer, for running the test suite under sanitizers.
# EIGEN_MALLOC_ALREADY_ALIGNED=1: Eigen turns its malloc-based aligned allocation off when it sees
# __SANITIZE_ADDRESS__ and then frees with its own offset scheme, while Debian's libpcl (built without
# sanitizers) allocates with plain malloc; memory that crosses the library boundary (point clouds,
# Eigen members of PCL objects) would be freed the other way. glibc's and ASan's malloc both return
# 16-byte-aligned blocks, which Eigen asserts on every allocation in this (assertion-enabled) build.
set(CMAKE_CXX_FLAGS_ASAN "-O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=undefined -DEIGEN_MALLOC_ALREADY_ALIGNED=1"
    CACHE STRING "" FORCE)
set(CMAKE_EXE_LINKER_FLAGS_ASAN "-fsanitize=address,undefined" CACHE STRING "" FORCE)
set(CMAKE_SHARED_LINKER_FLAGS_ASAN "-fsanitize=address,undefined" CACHE STRING "" FORCE)

option(RGBDP_BUILD_TESTS "Build the GoogleTest suite" ON)
option(RGBDP_BUILD_BENCH "Build the benchmarks" ON)
option(RGBDP_BUILD_ROS "Build the ROS 1 nodes, nodelets and bag support when ROS 1 is installed (docs/ros.md)" ON)
option(RGBDP_BUILD_FUZZ "Build the libFuzzer targets with clang in a sub-build and run them briefly as tests" ON)
# Set by the fuzz sub-build itself: only the parsing rooms (core, io, sim) and the fuzz targets.
option(RGBDP_FUZZ_ONLY "Internal: build only core, io, sim, detect and the fuzz targets (clang, libFuzzer)" OFF)


if(RGBDP_FUZZ_ONLY)
  # Instrument the readers for libFuzzer and catch memory errors and UB while fuzzing.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
include(cmake/Dependencies.cmake)
include(cmake/Warnings.cmake)

# ---- library rooms ---------------------------------------------------------------------------
# One static library per room (docs/architecture.md); sources are globbed so a new file in a room
# needs no CMake edit.
function(rgbdp_room name)
  cmake_parse_arguments(R "" "" "DEPS" ${ARGN})
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${name}/*.cpp)
  if(NOT srcs)  # a room with headers only so far
    add_library(rgbd_people_${name} INTERFACE)
    target_include_directories(rgbd_people_${name} INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(rgbd_people_${name} INTERFACE ${R_DEPS})
    return()
  endif()
  add_library(rgbd_people_${name} STATIC ${srcs})
  target_include_directories(rgbd_people_${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                                        $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                                                 PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(rgbd_people_${name} PUBLIC ${R_DEPS})
  rgbdp_warnings(rgbd_people_${name})
  set_target_properties(rgbd_people_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# The room graph (docs/architecture.md, checked by the test architecture.include_graph): core below
# everything; io, viz and the algorithm rooms on core only; sim on core and io; config (the whole
# configuration) over every room's options; pipeline (what joins io, the world and the algorithms
# into capabilities) over all of them; suites (benchmarks) on top, outside the rgbd_people target.
rgbdp_room(core DEPS Eigen3::Eigen opencv_core)
rgbdp_room(io DEPS rgbd_people_core opencv_imgcodecs opencv_imgproc)
target_link_libraries(rgbd_people_io PRIVATE yaml-cpp nlohmann_json::nlohmann_json)
rgbdp_room(sim DEPS rgbd_people_core rgbd_people_io opencv_core opencv_imgproc yaml-cpp)
rgbdp_room(detect DEPS rgbd_people_core opencv_core opencv_imgproc opencv_objdetect yaml-cpp)

if(RGBDP_FUZZ_ONLY)
  add_subdirectory(fuzz)
  return()
endif()

rgbdp_room(viz DEPS rgbd_people_core opencv_imgproc opencv_imgcodecs opencv_videoio)
rgbdp_room(eval DEPS rgbd_people_core opencv_imgproc opencv_imgcodecs)
rgbdp_room(track DEPS rgbd_people_core opencv_core opencv_imgproc)
# The project's own skeletal tracker (issue 10, docs/skeleton.md); the shipped forest lives in models/.
rgbdp_room(pose DEPS rgbd_people_core opencv_core opencv_imgproc Threads::Threads)
target_compile_definitions(rgbd_people_pose PRIVATE RGBDP_MODEL_DIR="${PROJECT_SOURCE_DIR}/models"
                           RGBDP_INSTALL_MODEL_DIR="${CMAKE_INSTALL_FULL_DATADIR}/rgbd_people/models")
# Action recognition (thesis ch. 5, docs/actions.md).
rgbdp_room(action DEPS rgbd_people_core opencv_core opencv_imgproc opencv_imgcodecs opencv_ml Threads::Threads)

# ---- optional room: the PCL baseline (docs/baseline-pcl.md) ------------------------------------
# PCL's own GroundBasedPeopleDetectionApp behind a PCL-free header (include/rgbd_people/baseline),
# for the benchmark against our detector. Without PCL the room does not exist; code using it tests
# TARGET rgbd_people_baseline (CMake) or RGBDP_HAVE_PCL_BASELINE (C++).
find_package(PCL 1.13 QUIET COMPONENTS common io people filters segmentation sample_consensus search kdtree octree features)
if(PCL_FOUND)
  rgbdp_room(baseline DEPS rgbd_people_core opencv_core)
  target_include_directories(rgbd_people_baseline SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(rgbd_people_baseline PRIVATE ${PCL_DEFINITIONS} PUBLIC RGBDP_HAVE_PCL_BASELINE=1)
  # PCL's component library files only, never ${PCL_LIBRARIES} (its VTK::mpi needs MPI at generate
  # time), nor the PCL_<COMP>_LIBRARIES imported targets of people and features, which carry VTK's
  # imported targets (the same VTK::mpi) along; the shared libraries bring their own dependencies.
  target_link_libraries(rgbd_people_baseline PRIVATE
    ${PCL_PEOPLE_LIBRARY} ${PCL_SEGMENTATION_LIBRARY} ${PCL_FEATURES_LIBRARY} ${PCL_FILTERS_LIBRARY}
    ${PCL_SAMPLE_CONSENSUS_LIBRARY} ${PCL_SEARCH_LIBRARY} ${PCL_KDTREE_LIBRARY} ${PCL_OCTREE_LIBRARY}
    ${PCL_COMMON_LIBRARY})
  rgbdp_link_vtk_common_core(rgbd_people_baseline)  # pcl/people/person_cluster.h includes VTK's headers
else()
  message(STATUS "PCL not found: no PCL baseline (room baseline)")
endif()

# ---- re-identification (thesis ch. 4; docs/reid.md) ---------------------------------------------
# The 3D descriptors (PFH, PFHRGB, FPFH, SHOT, SHOTRGB) come from PCL: with PCL their sources
# (src/reid3d, PCL in .cpp files only) join the room, privately; without it those methods are absent.
rgbdp_room(reid DEPS rgbd_people_core opencv_core opencv_imgproc opencv_features2d opencv_flann opencv_objdetect)
if(PCL_FOUND)
  file(GLOB reid3d_srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/reid3d/*.cpp)
  if(reid3d_srcs)
    target_sources(rgbd_people_reid PRIVATE ${reid3d_srcs})
    target_include_directories(rgbd_people_reid SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
    target_compile_definitions(rgbd_people_reid PRIVATE ${PCL_DEFINITIONS} RGBDP_HAVE_PCL_REID=1)
    # component library files only (see the baseline room above)
    target_link_libraries(rgbd_people_reid PRIVATE ${PCL_FEATURES_LIBRARY} ${PCL_FILTERS_LIBRARY}
      ${PCL_SEARCH_LIBRARY} ${PCL_KDTREE_LIBRARY} ${PCL_OCTREE_LIBRARY} ${PCL_COMMON_LIBRARY})
  endif()
endif()

# ---- the top of the library: the whole configuration and the pipelines ---------------------------
rgbdp_room(config DEPS rgbd_people_core rgbd_people_io rgbd_people_viz rgbd_people_sim rgbd_people_detect
           rgbd_people_track rgbd_people_reid rgbd_people_pose rgbd_people_action)
target_link_libraries(rgbd_people_config PRIVATE yaml-cpp)
rgbdp_room(pipeline DEPS rgbd_people_config rgbd_people_core rgbd_people_io rgbd_people_sim rgbd_people_detect
           rgbd_people_track rgbd_people_reid rgbd_people_pose rgbd_people_action rgbd_people_eval rgbd_people_viz)

# What a user links: every room of the library (the suites and the PCL baseline are not in it).
add_library(rgbd_people INTERFACE)
target_link_libraries(rgbd_people INTERFACE rgbd_people_core rgbd_people_io rgbd_people_viz rgbd_people_sim
  rgbd_people_detect rgbd_people_eval rgbd_people_track rgbd_people_reid rgbd_people_pose rgbd_people_action
  rgbd_people_config rgbd_people_pipeline)

add_library(rgbd_people::rgbd_people ALIAS rgbd_people)
# A sanitizer build's libraries need the sanitizer runtimes in every program that links them (the
# installed package included: its users then link with -fsanitize too).
if(CMAKE_BUILD_TYPE STREQUAL "Asan")
  target_link_options(rgbd_people INTERFACE -fsanitize=address,undefined)
endif()

# Evaluation suites on the synthetic world (benchmark harnesses: replay, reports, plots), linked by
# the CLI, the benchmarks and the tests; not part of the rgbd_people target.
rgbdp_room(suites DEPS rgbd_people opencv_imgproc opencv_imgcodecs Threads::Threads)

# ---- command-line tool -----------------------------------------------------------------------
file(GLOB app_srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/*.cpp)
add_executable(rgbd-people ${app_srcs})
target_link_libraries(rgbd-people PRIVATE rgbd_people rgbd_people_suites CLI11::CLI11 spdlog::spdlog nlohmann_json::nlohmann_json yaml-cpp)
target_compile_definitions(rgbd-people PRIVATE RGBDP_VERSION="${PROJECT_VERSION}")
rgbdp_warnings(rgbd-people)
rgbdp_unity(rgbd-people)
rgbdp_precompile(rgbd-people <CLI/CLI.hpp> <spdlog/spdlog.h> <nlohmann/json.hpp> <opencv2/core.hpp> <Eigen/Core>
                 <Eigen/Geometry> <map> <memory> <string> <vector>)
if(TARGET rgbd_people_baseline)  # PCL's people detector for `rgbd-people bench detect --baseline pcl`
  target_link_libraries(rgbd-people PRIVATE rgbd_people_baseline)
endif()

# ---- ROS 1 adapters (ros/, docs/ros.md): only where Debian's ROS 1 is installed ------------------
set(RGBDP_ROS_FOUND FALSE)
if(RGBDP_BUILD_ROS)
  add_subdirectory(ros)
endif()
if(TARGET rgbd_people_bag)  # `rgbd-people track x.bag`, `simulate --format bag`
  target_link_libraries(rgbd-people PRIVATE rgbd_people_bag)
endif()

# ---- installation: headers, libraries, the CLI, the shipped models, CMake package and pkg-config ----
include(cmake/Install.cmake)

if(RGBDP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RGBDP_BUILD_BENCH AND EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
if(RGBDP_BUILD_FUZZ AND RGBDP_BUILD_TESTS)
  include(cmake/Fuzz.cmake)
endif()
