# The installed package as a user meets it (tests/CMakeLists.txt, test install.*): install the build
# tree into a fresh prefix, build examples/track_recording out of tree against it with
# find_package(rgbd_people), run it on a recording made by the installed CLI, and compile the same
# program with pkg-config's flags. Variables: BUILD_DIR, SOURCE_DIR, WORK_DIR, CXX.
cmake_minimum_required(VERSION 3.22)
foreach(v BUILD_DIR SOURCE_DIR WORK_DIR CXX)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "check_install.cmake: ${v} is not set")
  endif()
endforeach()
set(prefix ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(last_out "${out}" PARENT_SCOPE)
  set(last_err "${err}" PARENT_SCOPE)
endfunction()

run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(f include/rgbd_people/rgbd_people.h include/rgbd_people/pipeline/tracking_pipeline.h
          lib/cmake/rgbd_people/rgbd_peopleConfig.cmake lib/pkgconfig/rgbd_people.pc
          lib/librgbd_people_core.a share/rgbd_people/models/skeleton_forest.rgbf bin/rgbd-people)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "not installed: ${prefix}/${f}")
  endif()
endforeach()
if(EXISTS ${prefix}/include/rgbd_people/suites)
  message(FATAL_ERROR "the benchmark suites were installed (${prefix}/include/rgbd_people/suites)")
endif()

# A recording to run on, made by the installed tool.
run("rgbd-people simulate" ${prefix}/bin/rgbd-people -q simulate --scenario ktp-side-by-side-still --frames 60 -o
    ${WORK_DIR}/recording)

# CMake: find_package(rgbd_people) from the prefix alone.
run("configure the example" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/track_recording -B ${WORK_DIR}/example
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_CXX_COMPILER=${CXX})
run("build the example" ${CMAKE_COMMAND} --build ${WORK_DIR}/example)
run("run the example" ${WORK_DIR}/example/track_recording ${WORK_DIR}/recording)
string(REGEX MATCHALL "track [0-9]+ x" lines "${last_out}")
list(LENGTH lines n)
if(n LESS 10)
  message(FATAL_ERROR "the example printed ${n} track positions:\n${last_out}\n${last_err}")
endif()
message(STATUS "example (CMake package): ${n} track positions; ${last_err}")

# pkg-config: the same program from the .pc file's flags.
find_program(PKG_CONFIG pkg-config REQUIRED)
set(ENV{PKG_CONFIG_PATH} ${prefix}/lib/pkgconfig)
run("pkg-config" ${PKG_CONFIG} --cflags --libs rgbd_people)
string(STRIP "${last_out}" flags)
separate_arguments(flags UNIX_COMMAND "${flags}")
run("compile with pkg-config" ${CXX} -std=c++17 -O1 ${SOURCE_DIR}/examples/track_recording/main.cpp ${flags}
    -o ${WORK_DIR}/track_recording_pc)
run("run the pkg-config build" ${WORK_DIR}/track_recording_pc ${WORK_DIR}/recording)
string(REGEX MATCHALL "track [0-9]+ x" pc_lines "${last_out}")
list(LENGTH pc_lines m)
if(NOT m EQUAL n)
  message(FATAL_ERROR "the pkg-config build printed ${m} track positions, the CMake one ${n}")
endif()
message(STATUS "example (pkg-config): ${m} track positions")
