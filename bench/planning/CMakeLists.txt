# Planning figures of issue 3: the simulation study (SFGMP vs RKHS) and SFGMP on the Intel map.
add_executable(bench_planning bench_planning.cpp)
target_link_libraries(bench_planning PRIVATE sfgmp_bench_common sfgmp_experiments sfgmp_core
  sfgmp_io sfgmp_warnings)
# With the OMPL plugin: SFGMP from a coarse RRT-Connect path too (§III-C-2, `--init coarse`).
if(TARGET sfgmp_ompl)
  target_link_libraries(bench_planning PRIVATE sfgmp_ompl)
  target_compile_definitions(bench_planning PRIVATE SFGMP_BENCH_WITH_OMPL=1)
endif()
