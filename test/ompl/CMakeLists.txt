# The OMPL baselines (RRT*, PRM*, RRT-Connect, the coarse path).
if(NOT TARGET sfgmp_ompl)
  return()
endif()
sfgmp_add_gtest(test_ompl_baselines SOURCES test_baselines.cpp LIBS sfgmp_ompl sfgmp_core)
