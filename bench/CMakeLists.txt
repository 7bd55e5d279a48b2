# Benchmarks: each prints every figure beside its baseline, measured in the same run.
# They are built with the project and run individually (bench/README.md); never by ctest.
add_subdirectory(common)
file(GLOB SFGMP_BENCH_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${SFGMP_BENCH_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt AND NOT dir MATCHES "/common$")
    add_subdirectory(${dir})
  endif()
endforeach()

# Every benchmark answers --help without running (checked by ctest; the benchmarks themselves
# are never run by it).
foreach(bench bench_compare sfgmp_pick_pairs bench_hilbert bench_mrpt_grid bench_planning
              bench_navigation bench_localization bench_scale bench_global bench_replan
              bench_surface)
  if(TARGET ${bench} AND SFGMP_BUILD_TESTS)
    add_test(NAME bench.${bench}.help COMMAND ${bench} --help)
    set_tests_properties(bench.${bench}.help PROPERTIES
      PASS_REGULAR_EXPRESSION "Usage: ${bench} \\[OPTIONS\\]" TIMEOUT 20)
  endif()
endforeach()
