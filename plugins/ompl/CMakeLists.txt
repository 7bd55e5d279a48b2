# sfgmp::ompl — the sampling-based baselines (RRT*, PRM*, RRT-Connect from OMPL 1.5) on any
# occupancy field and SFGMP's coarse initial path; nothing else (the Table I comparison that
# uses them is in experiments/). Links core and OMPL only.
# OMPL ships no imported target: its include directories and libraries come from the
# top-level find_package(ompl) as OMPL_INCLUDE_DIRS / OMPL_LIBRARIES (absolute paths, so the
# exported target carries them; sfgmpConfig.cmake find_dependency()s ompl).
file(GLOB SFGMP_OMPL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(sfgmp_ompl ${SFGMP_OMPL_SOURCES})
add_library(sfgmp::ompl ALIAS sfgmp_ompl)
set_target_properties(sfgmp_ompl PROPERTIES EXPORT_NAME ompl OUTPUT_NAME sfgmp_ompl)
target_include_directories(sfgmp_ompl PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# space.hpp exposes OMPL types (to plug any OMPL planner onto a map), so OMPL's include
# directories are public; SYSTEM keeps their warnings out of ours.
target_include_directories(sfgmp_ompl SYSTEM PUBLIC ${OMPL_INCLUDE_DIRS})
target_link_libraries(sfgmp_ompl
  PUBLIC sfgmp_core ${OMPL_LIBRARIES} PRIVATE $<BUILD_INTERFACE:sfgmp_warnings>)

install(TARGETS sfgmp_ompl EXPORT sfgmpTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
