/// \file test_planners.cpp
/// \brief Every planner, selected by name: the one table of names and its errors, plan() by name
/// giving exactly what the planner gives when called directly, and one parametrised test that
/// runs every planner on the same fixture worlds (2D and 3D) and asserts what any planner must
/// deliver (as OMPL's planner tests do): exact ends, a path clear of the true geometry, an
/// objective that decreases, the same path for the same seed.

#include "fixtures/worlds.hpp"

#include "sfgmp/experiments/planners.hpp"
#include "sfgmp/path_metrics.hpp"

#include <gtest/gtest.h>

namespace sfgmp::experiments {
namespace {

TEST(PlannerNames, RoundTripAndErrorsNameTheValue) {
  EXPECT_EQ(plannerNames(),
            (std::vector<std::string>{"sfgmp", "rkhs", "rrtstar", "prmstar", "rrtconnect"}));
  for (const auto& name : availablePlanners()) EXPECT_EQ(toString(plannerFromName(name)), name);
  EXPECT_EQ(displayName(PlannerId::RrtStar), "RRT*");
  try {
    plannerFromName("astar");
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(),
                 "unknown planner 'astar' (expected sfgmp, rkhs, rrtstar, prmstar or rrtconnect)");
  }
#ifndef SFGMP_EXPERIMENTS_WITH_OMPL
  EXPECT_THROW(plannerFromName("rrtstar"), InvalidArgument);
  EXPECT_EQ(availablePlanners(), (std::vector<std::string>{"sfgmp", "rkhs"}));
#else
  EXPECT_EQ(availablePlanners(), plannerNames());
#endif
}

TEST(PlanByName, GivesWhatThePlannerGivesDirectly) {
  const auto field = test::wallWorld2();
  const Vec<2> s(2, 2), g(8, 2);
  PlannerOptions<2> o;
  o.sfgmp.seed = 7;
  o.sfgmp.maxIterations = 60;
  o.rkhs.maxIterations = 40;
  const PlanOutcome<2> sf = plan<2>(PlannerId::Sfgmp, field, s, g, o);
  ASSERT_TRUE(sf.sfgmp.has_value());
  EXPECT_FALSE(sf.rkhs.has_value());
  EXPECT_EQ(sf.sfgmp->init.requested, Initialisation::Auto);
  SfgmpPlanner<2> direct(field, o.sfgmp);
  EXPECT_EQ(sf.result.path, direct.solve(s, g).path);
  EXPECT_EQ(sf.result.path, sf.sfgmp->path);

  const PlanOutcome<2> rk = plan<2>(PlannerId::Rkhs, field, s, g, o);
  ASSERT_TRUE(rk.rkhs.has_value());
  RkhsPlanner<2> rkhs(field, o.rkhs);
  EXPECT_EQ(rk.result.path, rkhs.solve(s, g).path);

  // An explicit initial path is SFGMP's prior mean.
  o.initialPath.resize(3, 2);
  o.initialPath << 2, 2, 5, 9, 8, 2;
  SfgmpPlanner<2> fromPath(field, o.sfgmp);
  EXPECT_EQ(plan<2>(PlannerId::Sfgmp, field, s, g, o).result.path,
            fromPath.solve(s, g, o.initialPath).path);
  EXPECT_THROW(plan<2>(PlannerId::Sfgmp, field, Vec<2>(-5, 2), g, o), InvalidArgument);
}

#ifdef SFGMP_EXPERIMENTS_WITH_OMPL
TEST(PlanByName, CoarseInitialisationAndOmplPlanners) {
  const auto field = test::wallWorld2();
  const Vec<2> s(2, 2), g(8, 2);
  PlannerOptions<2> o;
  o.sfgmp.seed = 3;
  o.sfgmp.init = Initialisation::Coarse;
  const PlanOutcome<2> sf = plan<2>(PlannerId::Sfgmp, field, s, g, o);
  ASSERT_TRUE(sf.sfgmp.has_value());
  EXPECT_EQ(sf.sfgmp->init.used, Initialisation::Coarse);  // the coarse path was complete
  // The time includes the coarse path's.
  EXPECT_GT(sf.sfgmp->init.seconds, 0.0);
  EXPECT_GE(sf.result.planSeconds, sf.sfgmp->init.seconds);
  EXPECT_TRUE(sf.result.metrics.success);
  o.ompl.timeBudget = 0.2;
  for (PlannerId p : {PlannerId::RrtStar, PlannerId::PrmStar, PlannerId::RrtConnect}) {
    const PlanOutcome<2> r = plan<2>(p, field, s, g, o);
    EXPECT_TRUE(r.result.metrics.success) << toString(p);
    EXPECT_FALSE(r.sfgmp || r.rkhs) << toString(p);
  }
}
#endif

// --- every planner, one test -------------------------------------------------------------------

class EveryPlanner : public ::testing::TestWithParam<std::string> {
 protected:
  template <int D>
  static PlannerOptions<D> options() {
    PlannerOptions<D> o;
    o.sfgmp.seed = 11;
#ifdef SFGMP_EXPERIMENTS_WITH_OMPL
    o.ompl.seed = 11;
    o.ompl.timeBudget = 0.5;
#endif
    return o;
  }

  // What any planner must deliver on a world of known geometry.
  template <int D>
  static void checkPlan(const test::GeometryField<D>& field, const PlanOutcome<D>& out,
                        const PlannerOptions<D>& o) {
    const World<D>& w = field.world();
    const std::string name = toString(out.planner);
    ASSERT_EQ(out.result.status, PlannerStatus::ExactSolution) << name;
    const PointSet<D>& path = out.result.path;
    ASSERT_GE(path.rows(), 2) << name;
    // Boundary conditions: the path starts at the start and ends at the goal.
    EXPECT_LT((path.row(0).transpose() - w.start).norm(), 1e-6) << name;
    EXPECT_LT((path.row(path.rows() - 1).transpose() - w.goal).norm(), 1e-6) << name;
    // Collision-free: clear of the true obstacles everywhere along the path (dense check).
    const PathMetrics m =
        evaluatePath<D>(field, path, w.start, w.goal, {}, w.signedDistanceFunction());
    EXPECT_TRUE(m.success) << name;
    EXPECT_GT(m.minClearance, 0.0) << name;
    EXPECT_GE(m.length, (w.goal - w.start).norm() - 1e-9) << name;
    // The reported metrics are the dense metric's.
    EXPECT_DOUBLE_EQ(out.result.metrics.maxOccupancy, m.maxOccupancy) << name;
    // The iterative planners lower their objective; they keep one record per iteration.
    if (!isOmpl(out.planner)) {
      ASSERT_FALSE(out.result.trace.empty()) << name;
      EXPECT_EQ(out.result.iterations, static_cast<int>(out.result.trace.size())) << name;
      EXPECT_LT(out.result.trace.back().objective, out.result.trace.front().objective) << name;
    }
    // Same options, same seed: the same path (OMPL's RRT* and PRM* end on a wall-clock budget,
    // so they are reproducible only in distribution).
    if (out.planner != PlannerId::RrtStar && out.planner != PlannerId::PrmStar) {
      const PlanOutcome<D> again = plan<D>(out.planner, field, w.start, w.goal, o);
      EXPECT_EQ(again.result.path, path) << name;
    }
  }
};

TEST_P(EveryPlanner, PlansOnThePlanningWorld) {
  // A disc just off the straight line and a box beside it (test/fixtures/worlds.hpp).
  const test::GeometryField<2> field(test::fixtureWorld(), 0.1, 0.05);
  const PlannerOptions<2> o = options<2>();
  const World<2>& w = field.world();
  checkPlan<2>(field, plan<2>(plannerFromName(GetParam()), field, w.start, w.goal, o), o);
}

TEST_P(EveryPlanner, PlansIn3D) {
  const test::GeometryField<3> field(test::fixtureWorld3(), 0.1, 0.05);
  const PlannerOptions<3> o = options<3>();
  const World<3>& w = field.world();
  checkPlan<3>(field, plan<3>(plannerFromName(GetParam()), field, w.start, w.goal, o), o);
}

INSTANTIATE_TEST_SUITE_P(AllPlanners, EveryPlanner, ::testing::ValuesIn(availablePlanners()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return info.param;
                         });

}  // namespace
}  // namespace sfgmp::experiments
