# A program built against the installed rgbd_people package (README, "Using the library"):
#   cmake -S examples/track_recording -B build-example -DCMAKE_PREFIX_PATH=<install prefix>
#   cmake --build build-example && build-example/track_recording <recording or any input>
cmake_minimum_required(VERSION 3.22)
project(track_recording LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(rgbd_people 0.1 REQUIRED)

add_executable(track_recording main.cpp)
target_link_libraries(track_recording PRIVATE rgbd_people::rgbd_people)
