sfgmp_add_gtest(test_core_features SOURCES test_features.cpp LIBS sfgmp_core)
sfgmp_add_gtest(test_core_option_table SOURCES test_option_table.cpp LIBS sfgmp_core)
sfgmp_add_gtest(test_core_hilbert_map SOURCES test_hilbert_map.cpp test_surface_band.cpp LIBS sfgmp_core)
sfgmp_add_gtest(test_core_dataset SOURCES test_dataset.cpp test_classification_metrics.cpp
  test_memory_budget.cpp
  LIBS sfgmp_core)
sfgmp_add_gtest(test_core_scan_likelihood SOURCES test_scan_likelihood.cpp test_occupied_boundary.cpp
  LIBS sfgmp_core)
