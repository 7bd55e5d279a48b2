# Fuzz targets: one per reader of untrusted input. Each fuzz_<name>.cpp defines
# LLVMFuzzerTestOneInput; it is compiled once (fuzz_<name>_input, an object library) and linked
# twice:
#  - fuzz_<name>_replay (every build with tests): with replay_main.cpp; ctest replays its seed
#    corpus (corpus/<name>/) and every input that once crashed it (regressions/<name>/), so a
#    fixed crash stays fixed under any compiler;
#  - fuzz_<name> (SFGMP_BUILD_FUZZ, clang): with libFuzzer, run by scripts/fuzz.sh.
# A target for a plugin is only added when the plugin is built. Every target links sfgmp_io
# (fuzz_checksum.cpp uses its checksum).

if(SFGMP_BUILD_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SFGMP_BUILD_FUZZ needs clang (libFuzzer); configure with CXX=clang++")
endif()
# The libFuzzer targets share their objects with the replays, and fuzz the libraries' code: the
# whole build carries libFuzzer's coverage instrumentation (what scripts/build.sh's
# SFGMP_SANITIZER=address configures).
if(SFGMP_BUILD_FUZZ AND NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize=fuzzer-no-link")
  message(FATAL_ERROR "SFGMP_BUILD_FUZZ needs CMAKE_CXX_FLAGS with -fsanitize=fuzzer-no-link "
                      "(and a sanitizer): configure with SFGMP_SANITIZER=address bash scripts/build.sh")
endif()

add_library(sfgmp_fuzz_checksum STATIC fuzz_checksum.cpp)
target_link_libraries(sfgmp_fuzz_checksum PUBLIC sfgmp_io PRIVATE sfgmp_warnings)
target_include_directories(sfgmp_fuzz_checksum PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
if(SFGMP_BUILD_TESTS)
  add_library(sfgmp_fuzz_replay_main OBJECT replay_main.cpp)
  target_link_libraries(sfgmp_fuzz_replay_main PRIVATE sfgmp_warnings)
endif()

# sfgmp_add_fuzz_target(NAME LIBS target...)
function(sfgmp_add_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_library(fuzz_${name}_input OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name}_input PUBLIC ${ARG_LIBS} sfgmp_io sfgmp_fuzz_checksum
                        PRIVATE sfgmp_warnings)
  if(SFGMP_BUILD_TESTS)
    add_executable(fuzz_${name}_replay)
    target_link_libraries(fuzz_${name}_replay PRIVATE fuzz_${name}_input sfgmp_fuzz_replay_main)
    set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
      list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    endif()
    add_test(NAME fuzz_replay_${name} COMMAND fuzz_${name}_replay ${inputs})
  endif()
  if(SFGMP_BUILD_FUZZ)
    add_executable(fuzz_${name})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(fuzz_${name} PRIVATE fuzz_${name}_input)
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
