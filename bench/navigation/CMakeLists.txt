# Navigation in MRPT on the Intel-Lab map (issue 9, item 4 and item 5's planner):
# CSfgmpPathPlanner beside mrpt::nav::PlannerSimple2D on the 24 pairs, and `navigate` (MRPT's
# reactive navigator on a simulated robot along SFGMP's waypoints) on the short and medium ones.
if(NOT TARGET sfgmp_mrpt)
  return()
endif()
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
add_executable(bench_navigation bench_navigation.cpp)
target_link_libraries(bench_navigation PRIVATE sfgmp_bench_common sfgmp_mrpt sfgmp_io sfgmp_core
  CLI11::CLI11 nlohmann_json::nlohmann_json sfgmp_warnings)
target_compile_definitions(bench_navigation PRIVATE SFGMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
