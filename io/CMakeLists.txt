# sfgmp::io — the project's own file formats (maps, datasets, CSV pairs and polylines), the
# CARMEN log reader, the byte and text readers the plugins reuse, the data folder, PNG rasters.
# Everything that touches a file lives here, not in core.
file(GLOB SFGMP_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(sfgmp_io ${SFGMP_IO_SOURCES})
add_library(sfgmp::io ALIAS sfgmp_io)
set_target_properties(sfgmp_io PROPERTIES EXPORT_NAME io OUTPUT_NAME sfgmp_io)
target_include_directories(sfgmp_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# stb (PNG writing) is header-only and private to the implementation.
find_path(STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)
target_include_directories(sfgmp_io PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(sfgmp_io PUBLIC sfgmp_core PRIVATE $<BUILD_INTERFACE:sfgmp_warnings>)
# dataDir()'s default folder sits beside the source tree; only paths.cpp needs to know where it
# is (other sources stay independent of the checkout, so the compiler cache serves them all).
set_source_files_properties(src/paths.cpp PROPERTIES
  COMPILE_DEFINITIONS SFGMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

install(TARGETS sfgmp_io EXPORT sfgmpTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
