# sfgmp._core — the pybind11 module behind the `sfgmp` Python package (python/sfgmp/).
#
# Two ways to build it:
#  - `pip install .` from the repository root: scikit-build-core (pyproject.toml) configures this
#    tree with SKBUILD set; the module and the package's .py files go into the wheel, nothing else.
#  - the normal CMake build (`cmake -S . -B build`): the package is assembled in
#    build/python/sfgmp/ (module + .py files), so `PYTHONPATH=build/python python -c "import sfgmp"`
#    works without installing; `cmake --install` puts it under SFGMP_PYTHON_INSTALL_DIR.
#
# The libraries (sfgmp_core, sfgmp_io, sfgmp_experiments and the OMPL / OctoMap plugins when they
# were built) are static and position-independent, so they are linked into the module: the
# installed package needs no RPATH to find them. System libraries (OpenMP, OMPL, OctoMap) are
# found by the loader.
#
# Python is looked up with CMake's FindPython (PYBIND11_FINDPYTHON): pybind11's legacy lookup
# picks the wrong interpreter on these machines. Pass -DPython_EXECUTABLE=... to choose one.

set(PYBIND11_FINDPYTHON ON)
if(SKBUILD)
  set(_sfgmp_python_missing FATAL_ERROR)
else()
  set(_sfgmp_python_missing STATUS)
endif()

find_package(Python 3.8 COMPONENTS Interpreter Development.Module QUIET)
if(NOT Python_FOUND)
  message(${_sfgmp_python_missing}
    "sfgmp: Python (interpreter + development headers) not found, the Python module is not built")
  return()
endif()

# pybind11: prefer the one installed for this interpreter (pip / the build environment), else
# the system's (Debian pybind11-dev).
execute_process(COMMAND "${Python_EXECUTABLE}" -m pybind11 --cmakedir
  OUTPUT_VARIABLE _sfgmp_pybind11_dir OUTPUT_STRIP_TRAILING_WHITESPACE
  RESULT_VARIABLE _sfgmp_pybind11_rc ERROR_QUIET)
if(NOT _sfgmp_pybind11_rc EQUAL 0)
  set(_sfgmp_pybind11_dir "")
endif()
find_package(pybind11 2.10 CONFIG QUIET HINTS ${_sfgmp_pybind11_dir})
if(NOT pybind11_FOUND)
  message(${_sfgmp_python_missing}
    "sfgmp: pybind11 not found (pip install pybind11, or apt install pybind11-dev), the Python module is not built")
  return()
endif()
message(STATUS "sfgmp: Python module for ${Python_EXECUTABLE} (${Python_VERSION}), pybind11 ${pybind11_VERSION}")

file(GLOB SFGMP_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(sfgmp_python MODULE WITH_SOABI ${SFGMP_PYTHON_SOURCES})
set_target_properties(sfgmp_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/sfgmp)
target_include_directories(sfgmp_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(sfgmp_python PRIVATE sfgmp_core sfgmp_io sfgmp_experiments sfgmp_warnings)
target_compile_definitions(sfgmp_python PRIVATE SFGMP_VERSION="${PROJECT_VERSION}")
# The plugins that exist are linked and announced to the module (sfgmp.HAVE_OMPL,
# sfgmp.HAVE_OCTOMAP). The MRPT plugin is not bound: it serves MRPT applications (CHilbertMap,
# rawlog import) and is a shared library, which the wheel would have to carry.
foreach(plugin octomap ompl)
  if(TARGET sfgmp_${plugin})
    string(TOUPPER ${plugin} PLUGIN)
    target_link_libraries(sfgmp_python PRIVATE sfgmp_${plugin})
    target_compile_definitions(sfgmp_python PRIVATE SFGMP_HAVE_${PLUGIN}=1)
  endif()
endforeach()

# The pure-Python part of the package, copied beside the module in the build tree.
file(GLOB SFGMP_PYTHON_FILES CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/sfgmp
  ${CMAKE_CURRENT_SOURCE_DIR}/sfgmp/*.py ${CMAKE_CURRENT_SOURCE_DIR}/sfgmp/*.pyi
  ${CMAKE_CURRENT_SOURCE_DIR}/sfgmp/py.typed)
set(_sfgmp_python_copies "")
foreach(file ${SFGMP_PYTHON_FILES})
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/sfgmp/${file}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/sfgmp/${file}
            ${CMAKE_CURRENT_BINARY_DIR}/sfgmp/${file}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sfgmp/${file}
    COMMENT "sfgmp: copying python/sfgmp/${file}")
  list(APPEND _sfgmp_python_copies ${CMAKE_CURRENT_BINARY_DIR}/sfgmp/${file})
endforeach()
add_custom_target(sfgmp_python_files ALL DEPENDS ${_sfgmp_python_copies})
add_dependencies(sfgmp_python sfgmp_python_files)

if(SKBUILD)
  # scikit-build-core adds python/sfgmp/*.py to the wheel itself (wheel.packages); only the
  # module is installed, in the "python" component (pyproject.toml: install.components).
  install(TARGETS sfgmp_python LIBRARY DESTINATION sfgmp COMPONENT python)
else()
  set(SFGMP_PYTHON_INSTALL_DIR
    "${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages"
    CACHE STRING "Where `cmake --install` puts the sfgmp Python package (relative to the prefix)")
  install(TARGETS sfgmp_python LIBRARY DESTINATION ${SFGMP_PYTHON_INSTALL_DIR}/sfgmp
          COMPONENT python)
  foreach(file ${SFGMP_PYTHON_FILES})
    install(FILES sfgmp/${file} DESTINATION ${SFGMP_PYTHON_INSTALL_DIR}/sfgmp COMPONENT python)
  endforeach()
endif()

