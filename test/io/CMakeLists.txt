# sfgmp::io: CARMEN reader, CSV (pairs, polylines), dataset and map files, atomic writes,
# rendering.
sfgmp_add_gtest(test_io
  SOURCES test_carmen.cpp test_csv.cpp test_dataset_file.cpp test_map_file.cpp test_render.cpp
    test_memory_limits.cpp test_output_group.cpp
  LIBS sfgmp_io sfgmp_core)
# stb_image.h decodes the PNGs the renderer writes.
target_include_directories(test_io SYSTEM PRIVATE ${STB_INCLUDE_DIR})
