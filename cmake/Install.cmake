# Installation (docs/architecture.md, "Using the library"): `cmake --install build --prefix P` puts
#   P/include/rgbd_people/...            every public header, the umbrella rgbd_people/rgbd_people.h
#   P/lib/librgbd_people_<room>.a        the library rooms (static, position independent)
#   P/lib/cmake/rgbd_people/             rgbd_peopleConfig.cmake: find_package(rgbd_people) gives the
#                                        imported target rgbd_people::rgbd_people with its dependencies
#   P/lib/pkgconfig/rgbd_people.pc       the same for pkg-config
#   P/share/rgbd_people/models/          the shipped skeleton forest (pose::defaultModelPath)
#   P/bin/rgbd-people                    the command-line tool
# The suites (benchmark harnesses) and the PCL baseline are not installed: they are not library.
include(CMakePackageConfigHelpers)

set(RGBDP_LIBRARY_ROOMS core io viz sim detect eval track reid pose action config pipeline)
set(rgbdp_install_targets rgbd_people)
foreach(room ${RGBDP_LIBRARY_ROOMS})
  list(APPEND rgbdp_install_targets rgbd_people_${room})
endforeach()
install(TARGETS ${rgbdp_install_targets} EXPORT rgbd_peopleTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/rgbd_people DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        PATTERN "suites" EXCLUDE PATTERN "baseline" EXCLUDE)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/rgbd_people/models)
install(TARGETS rgbd-people RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

set(rgbdp_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/rgbd_people)
install(EXPORT rgbd_peopleTargets NAMESPACE rgbd_people:: DESTINATION ${rgbdp_cmake_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/rgbd_peopleConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/rgbd_peopleConfig.cmake INSTALL_DESTINATION ${rgbdp_cmake_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/rgbd_peopleConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/rgbd_peopleConfig.cmake ${PROJECT_BINARY_DIR}/rgbd_peopleConfigVersion.cmake
        DESTINATION ${rgbdp_cmake_dir})

# pkg-config: the rooms from the top of the graph down (static libraries link in that order), the
# PCL component libraries of the reid room's 3D descriptors when they are in, then the packages.
set(RGBDP_PC_LIBS "")
foreach(room pipeline config action pose reid track eval detect viz sim io core)
  if(TARGET rgbd_people_${room})
    string(APPEND RGBDP_PC_LIBS " -lrgbd_people_${room}")
  endif()
endforeach()
set(RGBDP_PC_PRIVATE "")
if(PCL_FOUND)
  foreach(lib ${PCL_FEATURES_LIBRARY} ${PCL_FILTERS_LIBRARY} ${PCL_SEARCH_LIBRARY} ${PCL_KDTREE_LIBRARY}
              ${PCL_OCTREE_LIBRARY} ${PCL_COMMON_LIBRARY})
    string(APPEND RGBDP_PC_PRIVATE " ${lib}")
  endforeach()
endif()
if(CMAKE_BUILD_TYPE STREQUAL "Asan")  # as the rgbd_people target's INTERFACE_LINK_OPTIONS
  string(APPEND RGBDP_PC_PRIVATE " -fsanitize=address,undefined")
endif()
file(RELATIVE_PATH RGBDP_PC_TO_PREFIX "/prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/prefix")
configure_file(${PROJECT_SOURCE_DIR}/cmake/rgbd_people.pc.in ${PROJECT_BINARY_DIR}/rgbd_people.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/rgbd_people.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
