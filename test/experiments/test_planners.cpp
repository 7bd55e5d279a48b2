/// \file test_planners.cpp
/// \brief Planner selection by name: the one table of names and its errors, and plan() by name
/// giving exactly what the planner gives when called directly.

#include "fixture_world.hpp"

#include "sfgmp/experiments/planners.hpp"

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

}  // namespace
}  // namespace sfgmp::experiments
