# The global stage's designs on the Intel map (issue 8): lattice resolutions, k corridors, a
# multi-query PRM roadmap, each beside RRT*'s length and refined by SFGMP.
if(NOT TARGET sfgmp_ompl)
  return()
endif()
find_package(nlohmann_json 3 REQUIRED)
add_executable(bench_global bench_global.cpp)
target_link_libraries(bench_global PRIVATE sfgmp_ompl sfgmp_io sfgmp_core
  nlohmann_json::nlohmann_json sfgmp_warnings)
target_compile_definitions(bench_global PRIVATE SFGMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
