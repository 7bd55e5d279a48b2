# sfgmp::experiments — the paper's two studies as library functions, so the CLI, Python and the
# benchmarks run and report them alike: the §IV-A simulation study (runner, JSON, markdown,
# figures) and, with the OMPL plugin, the Table I comparison against RRT*/PRM* (runner,
# statistics, PASS/FAIL criteria, JSON, markdown with the paper's numbers, figures); and every
# planner selected by name (planners.hpp), for the CLI, Python and the comparison.
find_package(nlohmann_json 3 REQUIRED)
add_library(sfgmp_experiments src/planners.cpp src/simulation.cpp src/simulation_report.cpp)
add_library(sfgmp::experiments ALIAS sfgmp_experiments)
set_target_properties(sfgmp_experiments PROPERTIES EXPORT_NAME experiments
  OUTPUT_NAME sfgmp_experiments)
target_include_directories(sfgmp_experiments PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(sfgmp_experiments PUBLIC sfgmp_core sfgmp_io
  PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> $<BUILD_INTERFACE:sfgmp_warnings>)
set(_sfgmp_experiments_skip "")
if(TARGET sfgmp_ompl)
  target_sources(sfgmp_experiments PRIVATE src/comparison.cpp)
  target_link_libraries(sfgmp_experiments PUBLIC sfgmp_ompl)
  # planners.hpp offers the OMPL planners (and their options) only then.
  target_compile_definitions(sfgmp_experiments PUBLIC SFGMP_EXPERIMENTS_WITH_OMPL=1)
else()
  set(_sfgmp_experiments_skip PATTERN comparison.hpp EXCLUDE)
endif()

install(TARGETS sfgmp_experiments EXPORT sfgmpTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} ${_sfgmp_experiments_skip})
