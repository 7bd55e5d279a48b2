# sfgmp::mrpt — the MRPT plugin: CHilbertMap (a Hilbert map as an mrpt::maps::CMetricMap),
# rawlog import/export, MRPT's occupancy grid as the map benchmark's baseline, and the SFGMP
# planner behind an mrpt::nav::PlannerSimple2D-like interface.
#
# Built as a SHARED library: its static initialisers register CHilbertMap with MRPT (for .ini
# creation and deserialisation), so `mrpt::system::loadPluginModule("libsfgmp_mrpt.so")` makes the
# map available to any MRPT application without relinking it.
# The MRPT targets come from the top-level find_package(MRPT 2.5 COMPONENTS maps nav obs).
find_package(ZLIB REQUIRED)  # rawlogs are gzip-compressed (read in budget-checked chunks)
file(GLOB SFGMP_MRPT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# The shipped navigation configuration (config/navigation.ini), compiled in as a string so that
# `sfgmp navigate` needs no installed data file.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/config/navigation.ini)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/config/navigation.ini SFGMP_NAVIGATION_INI)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/src/navigation_config.cpp.in
  ${CMAKE_CURRENT_BINARY_DIR}/navigation_config.cpp @ONLY)
add_library(sfgmp_mrpt SHARED ${SFGMP_MRPT_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/navigation_config.cpp)
add_library(sfgmp::mrpt ALIAS sfgmp_mrpt)
set_target_properties(sfgmp_mrpt PROPERTIES EXPORT_NAME mrpt OUTPUT_NAME sfgmp_mrpt
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(sfgmp_mrpt PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(sfgmp_mrpt
  PUBLIC sfgmp_core mrpt::maps mrpt::obs mrpt::nav
  PRIVATE sfgmp_io Threads::Threads ZLIB::ZLIB $<BUILD_INTERFACE:sfgmp_warnings>)

install(TARGETS sfgmp_mrpt EXPORT sfgmpTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES config/navigation.ini DESTINATION ${CMAKE_INSTALL_DATADIR}/sfgmp)
