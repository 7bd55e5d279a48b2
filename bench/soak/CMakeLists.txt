# Soak: resident memory over many planning calls on one map (issue 10).
add_executable(bench_soak bench_soak.cpp)
target_link_libraries(bench_soak PRIVATE sfgmp_bench_common sfgmp_core sfgmp_warnings)
if(TARGET sfgmp_ompl)
  target_link_libraries(bench_soak PRIVATE sfgmp_ompl)
  target_compile_definitions(bench_soak PRIVATE SFGMP_BENCH_WITH_OMPL=1)
endif()
