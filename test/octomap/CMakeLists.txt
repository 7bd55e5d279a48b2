# sfgmp::octomap: tree and scan-graph import, checked against liboctomap's own readers.
if(TARGET sfgmp_octomap)
  sfgmp_add_gtest(test_octomap_import SOURCES test_octomap_import.cpp
    LIBS sfgmp_octomap sfgmp_io sfgmp_core octomap octomath)
  target_include_directories(test_octomap_import SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
endif()
if(TARGET sfgmp_octomap)
  sfgmp_add_gtest(test_octomap_export SOURCES test_octomap_export.cpp
    LIBS sfgmp_octomap sfgmp_io sfgmp_core octomap octomath)
  target_include_directories(test_octomap_export SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
endif()
