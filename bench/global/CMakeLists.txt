# The global stage's designs on the Intel map (issue 8): lattice resolutions, k corridors, a
# multi-query PRM roadmap, each beside RRT*'s length and refined by SFGMP.
if(NOT TARGET sfgmp_ompl)
  return()
endif()
add_executable(bench_global bench_global.cpp)
target_link_libraries(bench_global PRIVATE sfgmp_bench_common sfgmp_ompl sfgmp_io sfgmp_core
  sfgmp_warnings)
