# Benchmarks: run the baseline in the same process on the same input and print the ratio.
# Not tests: run them by hand (docs/results.md lists the commands and the numbers).
find_package(PCL 1.13 QUIET COMPONENTS common io)
get_filename_component(RGBDP_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)
if(PCL_FOUND)
  add_executable(bench_pcd bench_pcd.cpp)
  target_link_libraries(bench_pcd PRIVATE rgbd_people benchmark::benchmark ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARY})
  target_include_directories(bench_pcd SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(bench_pcd PRIVATE ${PCL_DEFINITIONS} RGBDP_SHARED_DATA="${RGBDP_SHARED_DATA}")
  rgbdp_warnings(bench_pcd)
endif()

# Synthetic-world renderer and sensor model (issue 3: one VGA frame with five people in <= 20 ms).
add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE rgbd_people benchmark::benchmark)
rgbdp_warnings(bench_render)

# Online colour appearance classifier (issue 5: update <= 60 us, confidence <= 3 us, histogram <= 30 us).
add_executable(bench_color bench_color.cpp)
target_link_libraries(bench_color PRIVATE rgbd_people_track benchmark::benchmark)
rgbdp_warnings(bench_color)

# The tracker's own cost per frame (issue 5: <= 1 ms with 10 people, online appearance).
add_executable(bench_track bench_track.cpp)
target_link_libraries(bench_track PRIVATE rgbd_people_track benchmark::benchmark)
rgbdp_warnings(bench_track)

# Re-identification matching (issue 8): signature distances and gallery ranking, brute vs pruned vs FLANN.
add_executable(bench_reid_matching bench_reid_matching.cpp)
target_link_libraries(bench_reid_matching PRIVATE rgbd_people_reid opencv_flann benchmark::benchmark)
rgbdp_warnings(bench_reid_matching)

# 3D motion flow + SUMFLOW (issue 7, point 8): a ~1000-point person at voxel 0.02 m, >= 30 fps on one core
# (thesis Table 5.1: 0.246 s per frame).
add_executable(bench_flow bench_flow.cpp)
target_link_libraries(bench_flow PRIVATE rgbd_people_action rgbd_people_sim benchmark::benchmark)
rgbdp_warnings(bench_flow)

# Body-part forest (issue 10): classification of a ~100x200 person crop, < 1 ms at stride 2 with 3 trees of depth 20.
add_executable(bench_forest bench_forest.cpp)
target_link_libraries(bench_forest PRIVATE rgbd_people_pose benchmark::benchmark)
target_include_directories(bench_forest PRIVATE ${PROJECT_SOURCE_DIR}/src)
rgbdp_warnings(bench_forest)

# Long-term re-identification (issue 9, item 9; thesis Table 4.5): one test cloud against 50 body models
# (thesis 254 ms, goal >= 10x faster) and the per-frame pipeline (goal >= 10 fps), beside PCL's ICP.
find_package(PCL 1.13 QUIET COMPONENTS common kdtree search registration)
add_executable(bench_reid_longterm bench_reid_longterm.cpp)
target_link_libraries(bench_reid_longterm PRIVATE rgbd_people_reid rgbd_people_sim benchmark::benchmark)
target_include_directories(bench_reid_longterm PRIVATE ${PROJECT_SOURCE_DIR}/tests/reid)
if(PCL_FOUND)
  target_include_directories(bench_reid_longterm SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(bench_reid_longterm PRIVATE ${PCL_DEFINITIONS} RGBDP_BENCH_PCL=1)
  target_link_libraries(bench_reid_longterm PRIVATE ${PCL_REGISTRATION_LIBRARY} ${PCL_SEARCH_LIBRARY}
    ${PCL_KDTREE_LIBRARY} ${PCL_COMMON_LIBRARY})
endif()
rgbdp_warnings(bench_reid_longterm)

# Detection's building blocks (ground plane, one classifier window): what unit tests used to time.
add_executable(bench_detect bench_detect.cpp)
target_link_libraries(bench_detect PRIVATE rgbd_people benchmark::benchmark)
target_compile_definitions(bench_detect PRIVATE RGBDP_SHARED_DATA="${RGBDP_SHARED_DATA}")
rgbdp_warnings(bench_detect)
