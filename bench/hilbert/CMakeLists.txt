# Hilbert maps on the Intel-Lab log against MRPT's occupancy grid and scikit-learn (issue 2).
add_executable(bench_hilbert bench_hilbert.cpp)
target_link_libraries(bench_hilbert PRIVATE sfgmp_bench_common sfgmp_core sfgmp_io sfgmp_warnings)
if(TARGET sfgmp_mrpt)
  target_link_libraries(bench_hilbert PRIVATE sfgmp_mrpt)
  target_compile_definitions(bench_hilbert PRIVATE SFGMP_HAVE_MRPT=1)
endif()
