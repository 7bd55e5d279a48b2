# The studies of sfgmp::experiments: the §IV-A simulation study; with the OMPL plugin, the
# Table I comparison (and `sfgmp compare` end to end).
sfgmp_add_gtest(test_experiments SOURCES test_planners.cpp test_simulation.cpp
  LIBS sfgmp_experiments)

if(NOT TARGET sfgmp_ompl)
  return()
endif()
# 3D planning on a Hilbert map of a room (a ball robot, SFGMP and RRT*).
sfgmp_add_gtest(test_experiments_plan_3d SOURCES test_plan_3d.cpp LIBS sfgmp_experiments)
find_package(nlohmann_json 3 REQUIRED)
sfgmp_add_gtest(test_experiments_comparison SOURCES test_comparison.cpp
  LIBS sfgmp_experiments sfgmp_io sfgmp_core nlohmann_json::nlohmann_json)
# stb_image.h decodes the map raster.
target_include_directories(test_experiments_comparison SYSTEM PRIVATE ${STB_INCLUDE_DIR})
# The `sfgmp compare` end-to-end test runs the CLI built in this tree.
if(TARGET sfgmp_cli)
  target_compile_definitions(test_experiments_comparison PRIVATE
    SFGMP_CLI="$<TARGET_FILE:sfgmp_cli>")
  add_dependencies(test_experiments_comparison sfgmp_cli)
endif()
