# The `sfgmp` command-line tool: one subcommand per cmd_*.cpp file, each a thin shell over the
# libraries. Subcommands register themselves (see command.hpp), so adding one is adding a file.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
file(GLOB SFGMP_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(sfgmp_cli ${SFGMP_APP_SOURCES})
set_target_properties(sfgmp_cli PROPERTIES OUTPUT_NAME sfgmp)
target_link_libraries(sfgmp_cli PRIVATE sfgmp_core sfgmp_io sfgmp_experiments CLI11::CLI11
  nlohmann_json::nlohmann_json sfgmp_warnings)
target_compile_definitions(sfgmp_cli PRIVATE SFGMP_VERSION="${PROJECT_VERSION}")
foreach(plugin mrpt octomap ompl)
  if(TARGET sfgmp_${plugin})
    string(TOUPPER ${plugin} PLUGIN)
    target_link_libraries(sfgmp_cli PRIVATE sfgmp_${plugin})
    target_compile_definitions(sfgmp_cli PRIVATE SFGMP_HAVE_${PLUGIN}=1)
  endif()
endforeach()
install(TARGETS sfgmp_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
