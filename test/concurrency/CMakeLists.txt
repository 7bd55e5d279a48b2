# What may run at once (README "Concurrency"): const calls on one map from many threads (batch
# queries on all cores, planners sharing a map). scripts/test.sh's tsan stage runs this suite
# under ThreadSanitizer; the unit and asan stages run it as any other.
sfgmp_add_gtest(test_concurrency SOURCES test_concurrency.cpp LIBS sfgmp_core Threads::Threads)
# With the OMPL plugin: the baselines on one map from several threads too.
if(TARGET sfgmp_ompl)
  target_link_libraries(test_concurrency PRIVATE sfgmp_ompl)
  target_compile_definitions(test_concurrency PRIVATE SFGMP_TEST_WITH_OMPL=1)
endif()

# The interpreter linked into an executable of this build (python_launcher.cpp): only built on
# request (scripts/test.sh's tsan stage asks for it).
find_package(Python 3.8 COMPONENTS Interpreter Development.Embed QUIET)
if(Python_Development.Embed_FOUND)
  add_executable(python_launcher EXCLUDE_FROM_ALL python_launcher.cpp)
  target_link_libraries(python_launcher PRIVATE Python::Python)
endif()
