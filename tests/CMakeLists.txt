include(GoogleTest)

# Tests that read ../shared/data find it here; they skip with a message when it is absent.
get_filename_component(RGBDP_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)

add_library(rgbdp_test_support STATIC support/test_support.cpp)
target_include_directories(rgbdp_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rgbdp_test_support PUBLIC rgbd_people rgbd_people_suites GTest::gtest)
target_compile_definitions(rgbdp_test_support PUBLIC
  RGBDP_SHARED_DATA="${RGBDP_SHARED_DATA}"
  RGBDP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  RGBDP_CLI="$<TARGET_FILE:rgbd-people>")

# One test executable per room: tests/<room>/*_test.cpp -> test_<room>.
function(rgbdp_room_tests room)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${room}/*_test.cpp)
  if(NOT srcs)
    return()
  endif()
  add_executable(test_${room} ${srcs})
  target_link_libraries(test_${room} PRIVATE rgbdp_test_support GTest::gtest_main ${ARGN})
  rgbdp_warnings(test_${room})
  rgbdp_unity(test_${room})
  # One precompiled header for every test executable (test_core's): with unity batches a target has
  # only a few translation units, too few to pay for a header of its own.
  if(RGBDP_PCH AND TARGET test_core AND NOT room STREQUAL "core")
    target_precompile_headers(test_${room} REUSE_FROM test_core)
  else()
    rgbdp_precompile(test_${room} <gtest/gtest.h> <opencv2/core.hpp> <Eigen/Core> <Eigen/Geometry> <map> <memory>
                     <string> <vector>)
  endif()
  gtest_discover_tests(test_${room} TEST_PREFIX "${room}." DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "RGBDP_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp")
endfunction()

rgbdp_room_tests(core)
rgbdp_room_tests(architecture)
rgbdp_room_tests(io nlohmann_json::nlohmann_json yaml-cpp)
rgbdp_room_tests(viz)
rgbdp_room_tests(sim)
rgbdp_room_tests(detect)
rgbdp_room_tests(eval)
rgbdp_room_tests(track)
rgbdp_room_tests(reid)
rgbdp_room_tests(suites)
rgbdp_room_tests(pose)
rgbdp_room_tests(action)
rgbdp_room_tests(cli nlohmann_json::nlohmann_json)
if(TARGET test_cli)
  add_dependencies(test_cli rgbd-people)
endif()

# ROS 1 (docs/ros.md): bag support and the nodes, tested with a real rosmaster the tests start
# themselves. Without ROS one test says so and is skipped.
if(TARGET rgbd_people_bag)
  set(ros_test_libs rgbd_people_bag)
  if(TARGET rgbd_people_ros)
    list(APPEND ros_test_libs rgbd_people_ros)
  endif()
  rgbdp_room_tests(ros ${ros_test_libs} rgbd_people_ros_deps)
  if(TARGET test_ros)
    target_include_directories(test_ros PRIVATE ${PROJECT_SOURCE_DIR}/ros/include)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/ros/ros_scene.cpp)  # the node tests' generated scenes
      target_sources(test_ros PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/ros/ros_scene.cpp)
    endif()
    target_link_libraries(test_ros PRIVATE rgbd_people_ros_harness)
    if(TARGET rgbd_people_nodelets)  # the nodelet tests make the nodelets in-process
      target_link_libraries(test_ros PRIVATE rgbd_people_nodelets)
    endif()
    target_compile_definitions(test_ros PRIVATE RGBDP_ROS_BIN_DIR="${PROJECT_BINARY_DIR}/ros"
                               RGBDP_ROS_SHARE_DIR="${PROJECT_BINARY_DIR}/ros/share")
    if(CMAKE_BUILD_TYPE STREQUAL "Asan")  # Debian's nodelet manager loading the sanitized plugins
      execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE asan_runtime
                      OUTPUT_STRIP_TRAILING_WHITESPACE)
      execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libubsan.so OUTPUT_VARIABLE ubsan_runtime
                      OUTPUT_STRIP_TRAILING_WHITESPACE)
      target_compile_definitions(test_ros PRIVATE RGBDP_SANITIZER_PRELOAD="${asan_runtime}:${ubsan_runtime}")
    endif()
    add_dependencies(test_ros rgbd-people)  # the CLI tests on bags
    foreach(node rgbd_people_detector rgbd_people_tracker rgbd_people_nodelets)
      if(TARGET ${node})
        add_dependencies(test_ros ${node})
      endif()
    endforeach()
  endif()
else()
  add_test(NAME ros.not_installed
           COMMAND ${CMAKE_COMMAND} -E echo "ROS 1 is not installed: the ROS tests are skipped (scripts/setup.sh installs it; docs/ros.md)")
  set_tests_properties(ros.not_installed PROPERTIES SKIP_REGULAR_EXPRESSION "ROS 1 is not installed")
endif()

# Cross-checks against PCL's own implementation (the baseline). PCL stays out of the library.
find_package(PCL 1.13 QUIET COMPONENTS common io people)
if(PCL_FOUND)
  # Only PCL's own common + io + people libraries: ${PCL_LIBRARIES} drags in VTK's imported targets,
  # whose VTK::mpi needs an MPI package at generate time and costs link time for nothing here.
  # people (pcl::people::HOG, PersonClassifier) and OpenCV's objdetect serve the realism test.
  rgbdp_room_tests(pcl ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARY} ${PCL_PEOPLE_LIBRARY} opencv_objdetect)
  if(TARGET test_pcl)
    target_include_directories(test_pcl SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
    if(TARGET rgbd_people_baseline)
      target_link_libraries(test_pcl PRIVATE rgbd_people_baseline)
    endif()
    target_compile_definitions(test_pcl PRIVATE ${PCL_DEFINITIONS})
    rgbdp_link_vtk_common_core(test_pcl)  # pcl/people/person_classifier.h includes VTK's headers
  endif()
else()
  message(WARNING "PCL not found: the PCL cross-check tests are not built")
endif()

# The installed package (cmake/Install.cmake): install into a scratch prefix, build examples/ out of
# tree against it (find_package and pkg-config) and run it. README, "Using the library".
add_test(NAME install.ExampleBuildsAndRunsAgainstTheInstalledPackage
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/tmp/install -DCXX=${CMAKE_CXX_COMPILER}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install/check_install.cmake)
set_tests_properties(install.ExampleBuildsAndRunsAgainstTheInstalledPackage PROPERTIES TIMEOUT 600)
