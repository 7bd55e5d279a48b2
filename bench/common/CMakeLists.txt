# What every benchmark program shares: CLI11 command line (--help), the dataset folder, JSON
# output, grid shortest paths for the start-goal pickers.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
add_library(sfgmp_bench_common STATIC bench_common.cpp)
target_include_directories(sfgmp_bench_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sfgmp_bench_common PUBLIC sfgmp_io sfgmp_core CLI11::CLI11
  nlohmann_json::nlohmann_json PRIVATE sfgmp_warnings)
