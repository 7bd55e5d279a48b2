/// \file test_rkhs.cpp
/// \brief The RKHS baseline (Marinho et al. 2016) on the fixture world.

#include "fixtures/worlds.hpp"
#include "sfgmp/rkhs_planner.hpp"

#include <gtest/gtest.h>

namespace sfgmp {
namespace {

using test::fixtureWorld;

TEST(Rkhs, SolvesTheCostFieldWorldWithExactEndpoints) {
  const World<2> w = fixtureWorld();
  const DistanceCostField<2> field(w, {0.5, 0.0});
  RkhsOptions<2> o;
  o.metrics.successThreshold = 0.25;  // never inside an obstacle
  RkhsPlanner<2> planner(field, o);
  const RkhsResult<2> r = planner.solve(w.start, w.goal);
  EXPECT_EQ(r.status, PlannerStatus::ExactSolution);
  EXPECT_EQ(r.path.row(0).transpose(), w.start);
  EXPECT_EQ(r.path.row(r.path.rows() - 1).transpose(), w.goal);
  const PathMetrics m =
      evaluatePath<2>(field, r.path, w.start, w.goal, o.metrics, w.signedDistanceFunction());
  EXPECT_GT(m.minClearance, 0.0);
  ASSERT_FALSE(r.trace.empty());
  EXPECT_LT(r.trace.back().objective, r.trace.front().objective);
  EXPECT_EQ(r.supportTimes.size(), 50);
  EXPECT_EQ(r.coefficients.rows(), 50);
  // Deterministic.
  const RkhsResult<2> again = planner.solve(w.start, w.goal);
  EXPECT_EQ(again.path, r.path);
}

TEST(Rkhs, RunsForEverySupportSizeOfThePaper) {
  const World<2> w = fixtureWorld();
  for (int n : {5, 50, 100, 200}) {
    RkhsOptions<2> o;
    o.supportPoints = n;
    o.maxIterations = 100;
    RkhsPlanner<2> planner(test::fixtureMap(), o);
    const RkhsResult<2> r = planner.solve(w.start, w.goal);
    EXPECT_TRUE(hasPath(r.status)) << "N " << n;
    EXPECT_LT(r.metrics.startError, 1e-12);
    EXPECT_LT(r.metrics.goalError, 1e-12);
    // Support times uniform in (0, 1).
    EXPECT_NEAR(r.supportTimes[0], 1.0 / (n + 1), 1e-15);
  }
}

TEST(Rkhs, RegulariserPullsTowardsTheLine) {
  // With no obstacle force the path stays the straight line (a = 0 is the optimum).
  const test::ConstantField<2> field({Vec<2>(-1, -1), Vec<2>(5, 5)});
  RkhsPlanner<2> planner(field, {});
  const RkhsResult<2> r = planner.solve(Vec<2>(0, 0), Vec<2>(4, 4));
  EXPECT_LT(r.coefficients.norm(), 1e-12);
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(r.metrics.length, std::sqrt(32.0), 1e-9);
}

TEST(Rkhs, RejectsBadInput) {
  RkhsOptions<2> o;
  o.supportPoints = 0;
  EXPECT_THROW(RkhsPlanner<2>(test::fixtureMap(), o), InvalidArgument);
  RkhsPlanner<2> planner(test::fixtureMap());
  EXPECT_THROW(planner.solve(Vec<2>(NAN, 0), Vec<2>(1, 1)), InvalidArgument);
}

}  // namespace
}  // namespace sfgmp

