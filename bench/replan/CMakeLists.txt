# Warm-start replanning after new scans block the path, beside planning from scratch (issue 9
# item 6).
find_package(nlohmann_json 3 REQUIRED)
add_executable(bench_replan bench_replan.cpp)
target_link_libraries(bench_replan PRIVATE sfgmp_core sfgmp_io nlohmann_json::nlohmann_json
  sfgmp_warnings)
target_compile_definitions(bench_replan PRIVATE SFGMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
