# Localisation on the Intel-Lab log: the scan likelihood (true pose against perturbed ones) and
# MRPT's particle filter (CMonteCarloLocalization2D, mrpt-slam) on CHilbertMap and on MRPT's
# COccupancyGridMap2D built from the same training scans.
if(NOT TARGET sfgmp_mrpt)
  return()
endif()
find_package(MRPT 2.5 QUIET COMPONENTS slam)
if(NOT TARGET mrpt::slam)
  message(STATUS "bench/localization: mrpt-slam not found (Debian libmrpt-slam-dev); not built")
  return()
endif()
add_executable(bench_localization bench_localization.cpp)
target_link_libraries(bench_localization PRIVATE sfgmp_bench_common sfgmp_mrpt sfgmp_io sfgmp_core
  mrpt::slam sfgmp_warnings)
