# SFGMP against OMPL's RRT* and PRM* on the Intel-Lab map (issue 4, the paper's Table I), and the
# tools that picked datasets/intel_pairs.csv and datasets/geb079_pairs.csv.
add_executable(sfgmp_pick_pairs pick_pairs.cpp)
target_link_libraries(sfgmp_pick_pairs PRIVATE sfgmp_bench_common sfgmp_io sfgmp_core
  sfgmp_warnings)
# The same procedure for a ball robot in the free space of a 3D map (datasets/geb079_pairs.csv).
add_executable(sfgmp_pick_pairs_3d pick_pairs_3d.cpp)
target_link_libraries(sfgmp_pick_pairs_3d PRIVATE sfgmp_bench_common sfgmp_io sfgmp_core
  sfgmp_warnings)

if(NOT TARGET sfgmp_ompl)
  return()
endif()
add_executable(bench_compare bench_compare.cpp)
target_link_libraries(bench_compare PRIVATE sfgmp_bench_common sfgmp_experiments sfgmp_io
  sfgmp_core sfgmp_warnings)
target_compile_definitions(bench_compare PRIVATE SFGMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
