# Where the maps put the surfaces: held-out Intel-Lab beams cast through the Hilbert map and
# through MRPT's grid built from the same training scans, against the measured ranges.
if(TARGET sfgmp_mrpt)
  add_executable(bench_surface bench_surface.cpp)
  target_link_libraries(bench_surface PRIVATE sfgmp_bench_common sfgmp_core sfgmp_io sfgmp_mrpt
                                              sfgmp_warnings)
endif()
