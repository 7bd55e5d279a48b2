# Warm-start replanning after new scans block the path, beside planning from scratch (issue 9
# item 6).
add_executable(bench_replan bench_replan.cpp)
target_link_libraries(bench_replan PRIVATE sfgmp_bench_common sfgmp_io sfgmp_core sfgmp_warnings)
target_compile_definitions(bench_replan PRIVATE SFGMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
