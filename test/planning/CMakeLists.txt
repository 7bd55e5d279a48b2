# Planning: GP paths, SFGMP, the RKHS baseline, cost fields, worlds, path metrics.
file(GLOB SFGMP_PLANNING_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
list(REMOVE_ITEM SFGMP_PLANNING_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_plan.cpp)
sfgmp_add_gtest(test_planning SOURCES ${SFGMP_PLANNING_TESTS} LIBS sfgmp_core)

# The `plan` and `simulate` subcommands, end to end (needs the CLI).
if(TARGET sfgmp_cli)
  find_package(nlohmann_json 3 REQUIRED)
  sfgmp_add_gtest(test_planning_cli SOURCES test_cli_plan.cpp
    LIBS sfgmp_core sfgmp_io nlohmann_json::nlohmann_json)
  target_compile_definitions(test_planning_cli PRIVATE SFGMP_CLI="$<TARGET_FILE:sfgmp_cli>")
  add_dependencies(test_planning_cli sfgmp_cli)
endif()
