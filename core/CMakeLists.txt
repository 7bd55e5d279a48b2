# sfgmp::core — the math: feature maps, Hilbert maps, GP paths, planners, metrics, worlds.
# Depends on Eigen only (OpenMP, when present, parallelises batch queries).
file(GLOB SFGMP_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(sfgmp_core ${SFGMP_CORE_SOURCES})
add_library(sfgmp::core ALIAS sfgmp_core)
set_target_properties(sfgmp_core PROPERTIES EXPORT_NAME core OUTPUT_NAME sfgmp_core)
target_include_directories(sfgmp_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(sfgmp_core PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:sfgmp_warnings>)
if(OpenMP_CXX_FOUND)
  target_link_libraries(sfgmp_core PUBLIC OpenMP::OpenMP_CXX)
endif()
target_compile_features(sfgmp_core PUBLIC cxx_std_17)

install(TARGETS sfgmp_core EXPORT sfgmpTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# The GP path's term sums (src/gp_kernel_sums*.cpp): their exp loop vectorises only without
# trapping-math (no FP exceptions are ever read), and an AVX2 + FMA build of them is picked at
# run time on CPUs that have both: that one file is compiled with those instructions, and it
# shares no inline code with the rest of the library.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(src/gp_kernel_sums.cpp PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
    set_source_files_properties(src/gp_kernel_sums_avx2.cpp PROPERTIES
      COMPILE_OPTIONS "-mavx2;-mfma;-fno-trapping-math")
    set_source_files_properties(src/gp_kernel_sums.cpp src/gp_kernel_sums_avx2.cpp PROPERTIES
      COMPILE_DEFINITIONS SFGMP_GP_SUMS_AVX2=1)
  endif()
endif()
