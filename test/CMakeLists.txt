# GoogleTest suites, one folder per area; each area's folder adds its own executables with
# sfgmp_add_gtest(). Fixture data written by the tests goes to the build tree.
find_package(GTest REQUIRED)
include(GoogleTest)

set(SFGMP_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

# sfgmp_add_gtest(NAME SOURCES a.cpp b.cpp LIBS target...)
function(sfgmp_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  # fixtures/paths.cpp is the one source that knows the checkout's paths: the others compile to
  # the same objects in every checkout, so a new clone's build finds them in the compiler cache.
  add_executable(${name} ${ARG_SOURCES} ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/fixtures/paths.cpp)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main sfgmp_warnings)
  # The fixture modules: #include "fixtures/worlds.hpp", "fixtures/paths.hpp".
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  set_source_files_properties(${CMAKE_CURRENT_FUNCTION_LIST_DIR}/fixtures/paths.cpp
    TARGET_DIRECTORY ${name} PROPERTIES COMPILE_DEFINITIONS
    "SFGMP_TEST_DATA_DIR=\"${SFGMP_TEST_DATA_DIR}\";SFGMP_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "SFGMP_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

foreach(area core io planning experiments concurrency mrpt octomap ompl apps install)
  # A plugin's suite is built only when the plugin is (its dependency was found).
  if(area MATCHES "^(mrpt|octomap|ompl)$" AND NOT TARGET sfgmp_${area})
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
