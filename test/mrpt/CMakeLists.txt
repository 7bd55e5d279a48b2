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

# sfgmp convert -> MRPT's observations2map (plugin preloaded) -> sfgmp eval / plan; skipped (77)
# when mrpt-apps is not installed.
if(TARGET sfgmp_cli)
  add_test(NAME Observations2MapPath
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/observations2map_path.sh $<TARGET_FILE:sfgmp_cli>
      $<TARGET_FILE:sfgmp_mrpt> ${SFGMP_TEST_DATA_DIR}/carmen/room.log
      ${CMAKE_CURRENT_BINARY_DIR}/observations2map_path)
  set_tests_properties(Observations2MapPath PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()

# MRPT's particle filter on a CHilbertMap (mrpt-slam, Debian libmrpt-slam-dev).
find_package(MRPT 2.5 QUIET COMPONENTS slam)
if(TARGET mrpt::slam)
  sfgmp_add_gtest(test_mrpt_localization SOURCES test_localization.cpp
    LIBS sfgmp_mrpt sfgmp_core mrpt::slam)
endif()
