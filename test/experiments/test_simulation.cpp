/// \file test_simulation.cpp
/// \brief The simulation study, reduced: it runs and its report is consistent.

#include "sfgmp/experiments/simulation.hpp"

#include <gtest/gtest.h>

namespace sfgmp::experiments {
namespace {

TEST(SimulationStudy, ReducedStudyIsConsistent) {
  SimulationOptions o;
  o.seeds = 2;
  o.rkhsSupport = {5, 50};
  o.rkhs.maxIterations = 100;
  o.sfgmp.maxIterations = 150;
  const SimulationReport r = runSimulationStudy(o);
  EXPECT_GT(r.data.size(), 500);
  EXPECT_GT(r.mapAgreement, 0.9);
  ASSERT_EQ(r.rkhsMap.size(), 2u);
  ASSERT_EQ(r.sfgmp.size(), 2u);
  EXPECT_EQ(r.rkhsMap[1].support, 50);
  EXPECT_FALSE(r.rkhsCostSnapshots.empty());
  int successes = 0;
  for (const auto& run : r.sfgmp) successes += run.success() ? 1 : 0;
  EXPECT_EQ(successes, r.sfgmpSuccesses);
  EXPECT_EQ(r.sfgmpMeanPath.rows(), o.meanPathSamples);
  EXPECT_LT((r.sfgmpMeanPath.row(0).transpose() - r.world.start).norm(), 1e-6);
  EXPECT_FALSE(r.sfgmpMeanMaxOccupancy.empty());
  // Same options, same report.
  const SimulationReport again = runSimulationStudy(o);
  EXPECT_EQ(again.sfgmp[1].result.path, r.sfgmp[1].result.path);
  SimulationOptions bad;
  bad.seeds = 0;
  EXPECT_THROW(runSimulationStudy(bad), InvalidArgument);
}

TEST(SimulationStudy, RkhsSuccessDependsOnTheSupportSize) {
  // The paper's Fig. 3 claim: with too few support points (N = 5) the RKHS path cannot bend
  // round the obstacles and crosses them; with N = 50 it succeeds on the same world and map.
  // (The reference run of bench_planning gives N = 5: max p 1.00, N = 50: 0.07.)
  SimulationOptions o;
  o.seeds = 1;
  o.sfgmp.maxIterations = 50;
  o.rkhsSupport = {5, 50};
  const SimulationReport r = runSimulationStudy(o);
  ASSERT_EQ(r.rkhsMap.size(), 2u);
  EXPECT_FALSE(r.rkhsMap[0].success()) << "N = 5";
  EXPECT_GE(r.rkhsMap[0].onMap.maxOccupancy, 0.5);
  EXPECT_TRUE(r.rkhsMap[1].success()) << "N = 50";
  EXPECT_LT(r.rkhsMap[1].onMap.maxOccupancy, 0.5);
  EXPECT_EQ(r.rkhsMapSuccesses, 1);
}

}  // namespace
}  // namespace sfgmp::experiments
