# The MRPT plugin: CHilbertMap, rawlog import/export, the occupancy-grid baseline, the planner.
sfgmp_add_gtest(test_mrpt
  SOURCES test_chilbertmap.cpp test_rawlog.cpp test_grid_baseline.cpp test_planner.cpp
    test_navigation.cpp
  LIBS sfgmp_mrpt sfgmp_io sfgmp_core)

# The plugin loaded at run time, as an MRPT application would: not linked against sfgmp_mrpt.
sfgmp_add_gtest(test_mrpt_plugin_load
  SOURCES test_plugin_load.cpp
  LIBS mrpt::maps mrpt::obs)
target_compile_definitions(test_mrpt_plugin_load PRIVATE
  SFGMP_MRPT_PLUGIN="$<TARGET_FILE:sfgmp_mrpt>")
add_dependencies(test_mrpt_plugin_load sfgmp_mrpt)
