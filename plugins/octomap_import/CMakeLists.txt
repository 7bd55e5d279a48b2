# sfgmp::octomap — OctoMap trees (.bt / .ot) and raw ScanGraphs to labelled 3D points.
# Depends on core, io (its file and byte readers) and liboctomap (imported targets octomap,
# octomath from find_package(octomap)).
file(GLOB SFGMP_OCTOMAP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(sfgmp_octomap ${SFGMP_OCTOMAP_SOURCES})
add_library(sfgmp::octomap ALIAS sfgmp_octomap)
set_target_properties(sfgmp_octomap PROPERTIES EXPORT_NAME octomap OUTPUT_NAME sfgmp_octomap)
target_include_directories(sfgmp_octomap PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# OctoMap stays out of the public headers; its include directories are private.
target_include_directories(sfgmp_octomap SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(sfgmp_octomap PUBLIC sfgmp_core PRIVATE sfgmp_io octomap octomath
  $<BUILD_INTERFACE:sfgmp_warnings>)

install(TARGETS sfgmp_octomap EXPORT sfgmpTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
