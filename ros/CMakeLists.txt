# ROS 1 adapters (docs/ros.md): messages, the detector and tracker nodes and nodelets, the bag reader
# and writer. Built only when Debian's ROS 1 packages are installed (scripts/setup.sh installs them);
# the library never depends on anything here. Plain CMake, no catkin workspace (../shared/ROS-NOTES.md).

# Debian's ROS CMake configs run Python generators: use Debian's interpreter, not a pyenv one.
set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python with Debian's ROS modules")
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python with Debian's ROS modules")

set(rgbdp_ros_packages roscpp rosbag tf2_ros tf2 message_filters sensor_msgs nav_msgs geometry_msgs std_msgs
    tf2_msgs visualization_msgs nodelet)
set(RGBDP_ROS_FOUND TRUE)
foreach(pkg ${rgbdp_ros_packages})
  find_package(${pkg} QUIET)
  if(NOT ${pkg}_FOUND)
    set(RGBDP_ROS_FOUND FALSE)
    set(RGBDP_ROS_MISSING "${RGBDP_ROS_MISSING} ${pkg}")
  endif()
endforeach()
find_program(RGBDP_GENCPP gen_cpp.py PATHS /usr/lib/gencpp NO_DEFAULT_PATH)
if(NOT RGBDP_GENCPP)
  set(RGBDP_ROS_FOUND FALSE)
  set(RGBDP_ROS_MISSING "${RGBDP_ROS_MISSING} gencpp")
endif()
set(RGBDP_ROS_FOUND ${RGBDP_ROS_FOUND} PARENT_SCOPE)
if(NOT RGBDP_ROS_FOUND)
  message(STATUS "ROS 1 not found (missing:${RGBDP_ROS_MISSING}): no ROS nodes, no bag support")
  return()
endif()
message(STATUS "ROS 1 found: building the ROS nodes and bag support (docs/ros.md)")

# ---- messages: gencpp called directly, one call per .msg ------------------------------------------
# rgbd_people_msgs, and the standard people messages that ROS tools consume (people_msgs,
# spencer_tracking_msgs, vision_msgs: not packaged by Debian, so generated here from definitions
# field for field identical to the upstream packages'; tests/ros checks every md5sum).
set(gen_root ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(rgbdp_msg_packages rgbd_people_msgs standard_msgs/people_msgs standard_msgs/spencer_tracking_msgs standard_msgs/vision_msgs)
set(msg_includes -I std_msgs:/usr/share/std_msgs/msg -I geometry_msgs:/usr/share/geometry_msgs/msg
                 -I sensor_msgs:/usr/share/sensor_msgs/msg)
foreach(rel ${rgbdp_msg_packages})
  get_filename_component(pkg ${rel} NAME)
  list(APPEND msg_includes -I ${pkg}:${CMAKE_CURRENT_SOURCE_DIR}/${rel}/msg)
endforeach()
set(msg_headers)
foreach(rel ${rgbdp_msg_packages})
  get_filename_component(pkg ${rel} NAME)
  set(msg_dir ${CMAKE_CURRENT_SOURCE_DIR}/${rel}/msg)
  file(GLOB msg_files CONFIGURE_DEPENDS ${msg_dir}/*.msg)
  foreach(msg ${msg_files})
    get_filename_component(name ${msg} NAME_WE)
    set(header ${gen_root}/${pkg}/${name}.h)
    add_custom_command(OUTPUT ${header}
      COMMAND /usr/bin/python3 ${RGBDP_GENCPP} ${msg} -p ${pkg} -o ${gen_root}/${pkg} -e /usr/share/gencpp ${msg_includes}
      DEPENDS ${msg_files} COMMENT "gencpp ${pkg}/${name}.msg" VERBATIM)
    list(APPEND msg_headers ${header})
  endforeach()
endforeach()
add_custom_target(rgbd_people_msgs_gen DEPENDS ${msg_headers})

# The ROS packages' include folders and libraries as one INTERFACE target (their configs export no
# imported targets).
set(ros_includes)
set(ros_libs)
foreach(pkg ${rgbdp_ros_packages})
  list(APPEND ros_includes ${${pkg}_INCLUDE_DIRS})
  list(APPEND ros_libs ${${pkg}_LIBRARIES})
endforeach()
list(REMOVE_DUPLICATES ros_includes)
add_library(rgbd_people_ros_deps INTERFACE)
target_include_directories(rgbd_people_ros_deps SYSTEM INTERFACE ${gen_root} ${ros_includes})
target_link_libraries(rgbd_people_ros_deps INTERFACE ${ros_libs})
add_dependencies(rgbd_people_ros_deps rgbd_people_msgs_gen)

# ---- bag reader and writer (include/rgbd_people/io/bag.h: no ROS in the header) -------------------
file(GLOB bag_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/bag/*.cpp)
if(bag_srcs)
  add_library(rgbd_people_bag STATIC ${bag_srcs})
  target_link_libraries(rgbd_people_bag PUBLIC rgbd_people_io rgbd_people_core PRIVATE rgbd_people_ros_deps opencv_imgproc opencv_imgcodecs)
  target_compile_definitions(rgbd_people_bag PUBLIC RGBDP_HAVE_ROSBAG=1)
  target_include_directories(rgbd_people_bag PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
  set_target_properties(rgbd_people_bag PROPERTIES POSITION_INDEPENDENT_CODE ON)
  rgbdp_warnings(rgbd_people_bag)
endif()

# ---- the adapters: conversions, parameters, detector and tracker cores ----------------------------
file(GLOB ros_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(ros_srcs AND TARGET rgbd_people_bag)
  add_library(rgbd_people_ros STATIC ${ros_srcs})
  target_include_directories(rgbd_people_ros PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(rgbd_people_ros PUBLIC rgbd_people rgbd_people_bag rgbd_people_ros_deps)
  set_target_properties(rgbd_people_ros PROPERTIES POSITION_INDEPENDENT_CODE ON)
  rgbdp_warnings(rgbd_people_ros)

  # Nodes: rgbd_people_detector, rgbd_people_tracker, ... (ros/nodes/<name>.cpp).
  file(GLOB node_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/nodes/*.cpp)
  foreach(src ${node_srcs})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE rgbd_people_ros)
    rgbdp_warnings(${name})
  endforeach()

  # Nodelets: one plugin library, declared in nodelet_plugins.xml (ros/package.xml exports it).
  file(GLOB nodelet_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/nodelets/*.cpp)
  if(nodelet_srcs)
    add_library(rgbd_people_nodelets SHARED ${nodelet_srcs})
    target_link_libraries(rgbd_people_nodelets PRIVATE rgbd_people_ros)
    rgbdp_warnings(rgbd_people_nodelets)
  endif()
  # A ROS package folder in the build tree (package.xml, plugin description, launch, rviz) so that
  # ROS_PACKAGE_PATH=<build>/ros/share finds package rgbd_people and its nodelets.
  set(pkg_share ${CMAKE_CURRENT_BINARY_DIR}/share/rgbd_people)
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/package.xml ${pkg_share}/package.xml COPYONLY)
  file(MAKE_DIRECTORY ${pkg_share}/lib)
  foreach(dir launch rviz)
    if(NOT IS_SYMLINK ${pkg_share}/${dir})
      file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${dir} ${pkg_share}/${dir} SYMBOLIC)
    endif()
  endforeach()
  # roslaunch / rosrun find a package's executables inside its folder.
  foreach(src ${node_srcs})
    get_filename_component(name ${src} NAME_WE)
    if(NOT IS_SYMLINK ${pkg_share}/lib/${name})
      file(CREATE_LINK ${CMAKE_CURRENT_BINARY_DIR}/${name} ${pkg_share}/lib/${name} SYMBOLIC)
    endif()
  endforeach()
  if(TARGET rgbd_people_nodelets AND NOT IS_SYMLINK ${pkg_share}/lib/librgbd_people_nodelets.so)
    file(CREATE_LINK ${CMAKE_CURRENT_BINARY_DIR}/librgbd_people_nodelets.so ${pkg_share}/lib/librgbd_people_nodelets.so SYMBOLIC)
  endif()
  # The message packages as ROS packages too (rosbag / rostopic echo of their types).
  foreach(rel ${rgbdp_msg_packages})
    get_filename_component(pkg ${rel} NAME)
    if(NOT IS_SYMLINK ${CMAKE_CURRENT_BINARY_DIR}/share/${pkg})
      file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${rel} ${CMAKE_CURRENT_BINARY_DIR}/share/${pkg} SYMBOLIC)
    endif()
  endforeach()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/nodelet_plugins.xml.in AND TARGET rgbd_people_nodelets)
    file(GENERATE OUTPUT ${pkg_share}/nodelet_plugins.xml
         INPUT ${CMAKE_CURRENT_SOURCE_DIR}/nodelet_plugins.xml.in)
  endif()
endif()

# ---- test and benchmark harness: rosmaster, node processes, network namespaces --------------------
add_library(rgbd_people_ros_harness STATIC ${CMAKE_CURRENT_SOURCE_DIR}/harness/ros_harness.cpp)
target_include_directories(rgbd_people_ros_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/harness)
rgbdp_warnings(rgbd_people_ros_harness)

# ---- bench_ros: frame rates of the nodes and nodelets against the library (docs/ros.md, "Speed") --
if(RGBDP_BUILD_BENCH AND TARGET rgbd_people_nodelets)
  add_executable(bench_ros ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_ros.cpp)
  target_link_libraries(bench_ros PRIVATE rgbd_people_ros rgbd_people_nodelets rgbd_people_ros_harness rgbd_people_suites)
  target_compile_definitions(bench_ros PRIVATE RGBDP_ROS_BIN_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  rgbdp_warnings(bench_ros)
  add_dependencies(bench_ros rgbd_people_detector rgbd_people_tracker)
endif()
