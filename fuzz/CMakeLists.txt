# Fuzz targets: one per reader of untrusted input. Each fuzz_<name>.cpp defines
# LLVMFuzzerTestOneInput and is linked twice:
#  - fuzz_<name>_replay (every build with tests): with replay_main.cpp; ctest replays its seed
#    corpus (corpus/<name>/) and every input that once crashed it (regressions/<name>/), so a
#    fixed crash stays fixed under any compiler;
#  - fuzz_<name> (SFGMP_BUILD_FUZZ, clang): with libFuzzer, run by scripts/fuzz.sh.
# A target for a plugin is only added when the plugin is built. Every target links sfgmp_io
# (fuzz_checksum.cpp uses its checksum).

if(SFGMP_BUILD_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SFGMP_BUILD_FUZZ needs clang (libFuzzer); configure with CXX=clang++")
endif()

# sfgmp_add_fuzz_target(NAME LIBS target...)
function(sfgmp_add_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  set(source ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.cpp)
  if(SFGMP_BUILD_TESTS)
    add_executable(fuzz_${name}_replay ${source} replay_main.cpp fuzz_checksum.cpp)
    target_link_libraries(fuzz_${name}_replay PRIVATE ${ARG_LIBS} sfgmp_io sfgmp_warnings)
    target_include_directories(fuzz_${name}_replay PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
      list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    endif()
    add_test(NAME fuzz_replay_${name} COMMAND fuzz_${name}_replay ${inputs})
  endif()
  if(SFGMP_BUILD_FUZZ)
    add_executable(fuzz_${name} ${source} fuzz_checksum.cpp)
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(fuzz_${name} PRIVATE ${ARG_LIBS} sfgmp_io sfgmp_warnings)
    target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    set_property(GLOBAL APPEND PROPERTY SFGMP_FUZZ_TARGETS fuzz_${name})
  endif()
endfunction()

sfgmp_add_fuzz_target(carmen LIBS sfgmp_io sfgmp_core)
sfgmp_add_fuzz_target(dataset_native LIBS sfgmp_io sfgmp_core)
sfgmp_add_fuzz_target(dataset_csv LIBS sfgmp_io sfgmp_core)
sfgmp_add_fuzz_target(map LIBS sfgmp_io sfgmp_core)
sfgmp_add_fuzz_target(polyline LIBS sfgmp_io sfgmp_core)
sfgmp_add_fuzz_target(pairs LIBS sfgmp_io sfgmp_core)
if(TARGET sfgmp_octomap)
  sfgmp_add_fuzz_target(octomap_tree LIBS sfgmp_octomap sfgmp_core)
  sfgmp_add_fuzz_target(scan_graph LIBS sfgmp_octomap sfgmp_core)
endif()
if(TARGET sfgmp_mrpt)
  sfgmp_add_fuzz_target(rawlog LIBS sfgmp_mrpt sfgmp_core)
  sfgmp_add_fuzz_target(simplemap LIBS sfgmp_mrpt sfgmp_core)
  sfgmp_add_fuzz_target(ini_hilbert_map LIBS sfgmp_mrpt sfgmp_core)
  sfgmp_add_fuzz_target(ini_planner LIBS sfgmp_mrpt sfgmp_core)
  sfgmp_add_fuzz_target(archive_hilbert_map LIBS sfgmp_mrpt sfgmp_core)
endif()

# `cmake --build B --target sfgmp_fuzzers` builds every libFuzzer target.
if(SFGMP_BUILD_FUZZ)
  get_property(_sfgmp_fuzzers GLOBAL PROPERTY SFGMP_FUZZ_TARGETS)
  add_custom_target(sfgmp_fuzzers DEPENDS ${_sfgmp_fuzzers})
endif()
