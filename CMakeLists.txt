cmake_minimum_required(VERSION 3.18)
project(sfgmp VERSION 0.1.0
  DESCRIPTION "Stochastic functional gradient motion planning on continuous occupancy (Hilbert) maps"
  LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# --- options: each plugin is on when its dependency is found --------------------------------
option(SFGMP_WITH_MRPT "Build the MRPT plugin (CHilbertMap, rawlog import)" ON)
option(SFGMP_WITH_OCTOMAP "Build the OctoMap importer" ON)
option(SFGMP_WITH_OMPL "Build the OMPL baselines (RRT*, PRM*, RRT-Connect)" ON)
option(SFGMP_WITH_PYTHON "Build the pybind11 module sfgmp._core" ON)
option(SFGMP_BUILD_APPS "Build the sfgmp command-line tool" ON)
option(SFGMP_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SFGMP_BUILD_BENCH "Build the benchmarks" ON)
option(SFGMP_BUILD_FUZZ "Build the libFuzzer targets of fuzz/ (clang; scripts/fuzz.sh)" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP)
find_package(Threads REQUIRED)  # the MRPT plugin's parallel grid look-ups (std::thread)

add_library(sfgmp_warnings INTERFACE)
target_compile_options(sfgmp_warnings INTERFACE -Wall -Wextra)

add_subdirectory(core)
add_subdirectory(io)

if(SFGMP_WITH_MRPT)
  find_package(MRPT 2.5 QUIET COMPONENTS maps nav obs)
  if(MRPT_FOUND)
    add_subdirectory(plugins/mrpt)
  else()
    message(STATUS "sfgmp: MRPT not found, the MRPT plugin is not built")
    set(SFGMP_WITH_MRPT OFF)
  endif()
endif()
if(SFGMP_WITH_OCTOMAP)
  find_package(octomap QUIET)
  if(octomap_FOUND)
    add_subdirectory(plugins/octomap_import)
  else()
    message(STATUS "sfgmp: OctoMap not found, the OctoMap importer is not built")
    set(SFGMP_WITH_OCTOMAP OFF)
  endif()
endif()
if(SFGMP_WITH_OMPL)
  find_package(ompl QUIET)
  if(OMPL_FOUND OR ompl_FOUND)
    add_subdirectory(plugins/ompl)
  else()
    message(STATUS "sfgmp: OMPL not found, the OMPL baselines are not built")
    set(SFGMP_WITH_OMPL OFF)
  endif()
endif()
# The studies stand on core, io and (for Table I) the OMPL plugin.
add_subdirectory(experiments)

if(SFGMP_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(SFGMP_WITH_PYTHON)
  add_subdirectory(python)
endif()
if(SFGMP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
if(SFGMP_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(SFGMP_BUILD_TESTS OR SFGMP_BUILD_FUZZ)
  add_subdirectory(fuzz)  # replayed by ctest; libFuzzer targets with SFGMP_BUILD_FUZZ
endif()

# --- install / export: find_package(sfgmp) from an outside project --------------------------
if(NOT SKBUILD)
  install(EXPORT sfgmpTargets NAMESPACE sfgmp:: FILE sfgmpTargets.cmake
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sfgmp)
  configure_package_config_file(cmake/sfgmpConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/sfgmpConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sfgmp)
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/sfgmpConfigVersion.cmake
    COMPATIBILITY SameMajorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/sfgmpConfig.cmake
                ${CMAKE_CURRENT_BINARY_DIR}/sfgmpConfigVersion.cmake
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sfgmp)
endif()
