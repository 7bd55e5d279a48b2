# Sparse Hilbert maps at scale (issue 11): Intel-Lab and the OctoMaps, parallel fit beside one
# thread, memory per observed space, queries beside MRPT grid and OctoMap look-ups.
add_executable(bench_scale bench_scale.cpp)
target_link_libraries(bench_scale PRIVATE sfgmp_bench_common sfgmp_core sfgmp_io sfgmp_warnings)
if(TARGET sfgmp_mrpt)
  target_link_libraries(bench_scale PRIVATE sfgmp_mrpt)
  target_compile_definitions(bench_scale PRIVATE SFGMP_HAVE_MRPT=1)
endif()
if(TARGET sfgmp_octomap)
  target_link_libraries(bench_scale PRIVATE sfgmp_octomap octomap octomath)
  target_include_directories(bench_scale SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
  target_compile_definitions(bench_scale PRIVATE SFGMP_HAVE_OCTOMAP=1)
endif()
