# Soak: resident memory over many planning calls on one map (issue 10).
find_package(nlohmann_json 3 REQUIRED)
add_executable(bench_soak bench_soak.cpp)
target_link_libraries(bench_soak PRIVATE sfgmp_core nlohmann_json::nlohmann_json sfgmp_warnings)
if(TARGET sfgmp_ompl)
  target_link_libraries(bench_soak PRIVATE sfgmp_ompl)
  target_compile_definitions(bench_soak PRIVATE SFGMP_BENCH_WITH_OMPL=1)
endif()
