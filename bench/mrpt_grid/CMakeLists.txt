# Standalone check of the MRPT plugin on the Intel-Lab log: MRPT's occupancy grid (the map
# benchmark's baseline) at 5 and 10 cm with and without the beam-angle correction, and the
# CARMEN -> rawlog -> scans round trip on real data.
if(NOT TARGET sfgmp_mrpt)
  return()
endif()
add_executable(bench_mrpt_grid bench_mrpt_grid.cpp)
target_link_libraries(bench_mrpt_grid PRIVATE sfgmp_bench_common sfgmp_mrpt sfgmp_io sfgmp_core
  sfgmp_warnings)
