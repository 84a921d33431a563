# Every dependency comes from a Debian 12 package (scripts/setup.sh installs them).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio objdetect features2d flann)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
if(NOT RGBDP_FUZZ_ONLY)
  find_package(CLI11 REQUIRED)
  find_package(spdlog REQUIRED)
  if(RGBDP_BUILD_TESTS)
    find_package(GTest REQUIRED)
  endif()
  if(RGBDP_BUILD_BENCH)
    find_package(benchmark REQUIRED)
  endif()
endif()
# yaml-cpp 0.7 in Debian exports the target "yaml-cpp"; make sure it carries its include dirs.
if(NOT TARGET yaml-cpp)
  message(FATAL_ERROR "yaml-cpp found but it exports no yaml-cpp target")
endif()

# PCL's people headers include the visualizer's (VTK) headers, whose static initialisers need
# vtkCommonCore. It is found directly rather than through VTK's imported targets (their VTK::mpi
# needs an MPI package at generate time). Adds the include folder and the library to `target`.
function(rgbdp_link_vtk_common_core target)
  find_path(RGBDP_VTK_INCLUDE_DIR vtkSmartPointer.h PATH_SUFFIXES vtk-9.1 vtk-9.2 vtk-9.3 vtk)
  find_library(RGBDP_VTK_COMMON_CORE NAMES vtkCommonCore-9.1 vtkCommonCore-9.2 vtkCommonCore-9.3 vtkCommonCore)
  if(RGBDP_VTK_INCLUDE_DIR AND RGBDP_VTK_COMMON_CORE)
    target_include_directories(${target} SYSTEM PRIVATE ${RGBDP_VTK_INCLUDE_DIR})
    target_link_libraries(${target} PRIVATE ${RGBDP_VTK_COMMON_CORE})
  endif()
endfunction()
