/// \file test_initialisation.cpp
/// \brief Where SFGMP starts from: auto takes the straight line when it is free and the global
/// stage's corridors otherwise; several corridors are refined deterministically; no path is a
/// status; warm-start replanning continues the previous path or reroutes round new obstacles.

#include "fixtures/worlds.hpp"
#include "sfgmp/sfgmp_planner.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace sfgmp {
namespace {

using test::GeometryField;

TEST(Initialisation, AutoTakesTheStraightLineWhenItIsFree) {
  const HilbertMap<2>& map = test::fixtureMap();
  const Vec<2> s(0.7, 3.5), g(5.3, 3.5);  // above the disc: the line is free
  ASSERT_TRUE(evaluatePath<2>(map, test::segment<2>(s, g), s, g).success);
  SfgmpOptions<2> o;
  o.seed = 4;
  const SfgmpResult<2> autoRun = SfgmpPlanner<2>(map, o).solve(s, g);
  EXPECT_EQ(autoRun.init.requested, Initialisation::Auto);
  EXPECT_EQ(autoRun.init.used, Initialisation::Straight);
  EXPECT_EQ(autoRun.init.buildSeconds, 0.0);  // the global stage was not needed
  o.init = Initialisation::Straight;
  const SfgmpResult<2> straight = SfgmpPlanner<2>(map, o).solve(s, g);
  EXPECT_EQ(autoRun.path, straight.path);  // the very same run
  EXPECT_NEAR(autoRun.init.startLength, (g - s).norm(), 1e-12);
  ASSERT_EQ(autoRun.init.starts.size(), 1u);
}

TEST(Initialisation, AutoGoesRoundAnObstacleOnTheLineThroughItsCentre) {
  const World<2> w = test::centreBlockedWorld();
  const HilbertMap<2>& map = test::centreBlockedMap();
  for (std::uint64_t seed : {0u, 1u, 2u}) {
    SfgmpOptions<2> o;
    o.seed = seed;
    const SfgmpResult<2> r = SfgmpPlanner<2>(map, o).solve(w.start, w.goal);
    ASSERT_EQ(r.status, PlannerStatus::ExactSolution) << "seed " << seed;
    EXPECT_EQ(r.init.used, Initialisation::Global);
    EXPECT_GE(r.init.chosen, 0);
    EXPECT_LT(r.init.startMaxOccupancy, 0.5);  // the corridor itself is free
    const PathMetrics m =
        evaluatePath<2>(map, r.path, w.start, w.goal, {}, w.signedDistanceFunction());
    EXPECT_GT(m.minClearance, 0.0);
  }
  // From the straight line, through the centre, SFGMP alone stays stuck (why auto exists).
  SfgmpOptions<2> o;
  o.init = Initialisation::Straight;
  EXPECT_FALSE(SfgmpPlanner<2>(map, o).solve(w.start, w.goal).metrics.success);
}

TEST(Initialisation, ThePriorOfACorridorWithSharpTurnsStaysInTheCorridor) {
  // The maze's one corridor is 28 m long with four hairpin turns round 0.3 m walls. Fitted at
  // the default length scale (0.1 of the duration: 2.8 m) its prior cuts the corners through
  // the walls; the prior SFGMP starts from (maxIterations 0 returns it) must be as free as the
  // corridor, and the refined path collision-free.
  const World<2> w = test::mazeWorld();
  const GeometryField<2> field(w, 0.05, 0.1);
  SfgmpOptions<2> o;
  o.init = Initialisation::Global;
  const GlobalPlan<2> plan = GlobalPlanner<2>(o.globalStage).plan(field, w.start, w.goal, 4.0);
  ASSERT_FALSE(plan.corridors.empty());
  const PointSet<2>& corridor = plan.corridors.front().path;
  ASSERT_TRUE(evaluatePath<2>(field, corridor, w.start, w.goal).success);
  const GPPath<2> plain = GPPath<2>::fromPolyline(corridor, o.path);
  EXPECT_FALSE(evaluatePath<2>(field, plain.polyline(2001), w.start, w.goal).success)
      << "the default fit no longer cuts the maze's corners: the test lost its point";
  SfgmpOptions<2> zero = o;
  zero.maxIterations = 0;
  const SfgmpResult<2> prior = SfgmpPlanner<2>(field, zero).solve(w.start, w.goal);
  EXPECT_TRUE(prior.metrics.success) << "prior max occupancy " << prior.metrics.maxOccupancy;
  const SfgmpResult<2> r = SfgmpPlanner<2>(field, o).solve(w.start, w.goal);
  EXPECT_EQ(r.status, PlannerStatus::ExactSolution) << r.metrics.maxOccupancy;
  const PathMetrics m =
      evaluatePath<2>(field, r.path, w.start, w.goal, {}, w.signedDistanceFunction());
  EXPECT_GT(m.minClearance, 0.0);
  // The same rule for a polyline given by the caller.
  const SfgmpResult<2> given = SfgmpPlanner<2>(field, zero).solve(w.start, w.goal, corridor);
  EXPECT_TRUE(given.metrics.success) << given.metrics.maxOccupancy;
}

TEST(Initialisation, CorridorsAreRefinedDeterministicallyAndTheBestKept) {
  const World<2> w = test::twoCorridorWorld();
  const GeometryField<2> field(w, 0.05, 0.1);
  SfgmpOptions<2> o;
  o.init = Initialisation::Global;
  o.globalStage.corridors = 2;
  o.globalStage.corridorSlack = 0.5;
  o.seed = 7;
  o.threads = 1;
  const SfgmpResult<2> one = SfgmpPlanner<2>(field, o).solve(w.start, w.goal);
  o.threads = 2;
  const SfgmpResult<2> two = SfgmpPlanner<2>(field, o).solve(w.start, w.goal);
  ASSERT_EQ(one.init.starts.size(), 2u);
  EXPECT_EQ(one.path, two.path);
  EXPECT_EQ(one.init.chosen, two.init.chosen);
  // The returned one succeeds and has the lower objective of the successful ones.
  const RefinedStart& chosen = one.init.starts[static_cast<std::size_t>(one.init.chosen)];
  EXPECT_TRUE(chosen.success);
  for (const RefinedStart& s : one.init.starts)
    if (s.success) {
      EXPECT_LE(chosen.objective, s.objective);
    }
  EXPECT_EQ(one.metrics.length, chosen.length);
  // The shorter corridor (below the box) wins.
  EXPECT_NEAR(one.metrics.length, 2 * std::sqrt(10.0) + 2, 0.5);
}

TEST(Initialisation, NoPathIsAStatusWithAReason) {
  const World<2> w = test::sealedWorld();
  const GeometryField<2> field(w, 0.05, 0.1);
  const SfgmpResult<2> r = SfgmpPlanner<2>(field).solve(w.start, w.goal);
  EXPECT_EQ(r.status, PlannerStatus::NoSolution);
  EXPECT_EQ(r.path.rows(), 0);
  EXPECT_FALSE(r.init.message.empty());
  EXPECT_EQ(r.iterations, 0);
}

TEST(Initialisation, CoarseNeedsACoarsePlanner) {
  const World<2> w = test::centreBlockedWorld();
  SfgmpOptions<2> o;
  o.init = Initialisation::Coarse;
  SfgmpPlanner<2> planner(test::centreBlockedMap(), o);
  EXPECT_THROW(planner.solve(w.start, w.goal), InvalidArgument);
  // Any coarse planner will do: here a polyline above the disc.
  planner.setCoarsePlanner([](const Vec<2>& s, const Vec<2>& g) {
    PlannerResult<2> r;
    r.status = PlannerStatus::ExactSolution;
    r.path.resize(3, 2);
    r.path << s.transpose(), 3.0, 3.3, g.transpose();
    return r;
  });
  const SfgmpResult<2> r = planner.solve(w.start, w.goal);
  EXPECT_EQ(r.init.used, Initialisation::Coarse);
  EXPECT_TRUE(r.metrics.success);
  EXPECT_THROW(initialisationFromString("warm"), InvalidArgument);
  EXPECT_EQ(initialisationFromString("auto"), Initialisation::Auto);
}

TEST(Initialisation, ReplanContinuesThePreviousPathOnAnUnchangedMap) {
  const World<2> w = test::centreBlockedWorld();
  const HilbertMap<2>& map = test::centreBlockedMap();
  SfgmpPlanner<2> planner(map);
  const SfgmpResult<2> first = planner.solve(w.start, w.goal);
  ASSERT_TRUE(first.metrics.success);
  // The robot moved a third of the way along the path.
  const Vec<2> here = first.path.row(first.path.rows() / 3).transpose();
  const SfgmpResult<2> again = planner.replan(first, here, w.goal);
  ASSERT_EQ(again.status, PlannerStatus::ExactSolution);
  EXPECT_EQ(again.init.used, Initialisation::Warm);
  EXPECT_LT((again.path.row(0).transpose() - here).norm(), 1e-6);
  // It stays on the same side of the disc as the previous path.
  const auto side = [&](const PointSet<2>& p) {
    double sum = 0;
    for (Eigen::Index i = 0; i < p.rows(); ++i) sum += p(i, 1) - 2.0;
    return sum > 0;
  };
  EXPECT_EQ(side(again.path), side(first.path));
  EXPECT_LT(again.init.startMaxOccupancy, 0.5);
}

TEST(Initialisation, ReplanReroutesWhenNewScansBlockThePath) {
  const World<2> w = test::centreBlockedWorld();
  HilbertMap<2> map = test::centreBlockedMap();
  SfgmpPlanner<2> planner(map);
  const SfgmpResult<2> first = planner.solve(w.start, w.goal);
  ASSERT_TRUE(first.metrics.success);
  const bool above = first.path.col(1).mean() > 2.0;
  // A new wall from the disc to the border on that side: the old corridor is closed.
  World<2> blocked = w;
  blocked.boxes.push_back({Vec<2>(3.0, above ? 3.25 : 0.75), Vec<2>(0.15, 1.25)});
  WorldSamplingOptions ws;
  ws.seed = 11;
  const LabelledPoints<2> scans = sampleTrainingData(blocked, ws);
  for (int e = 0; e < 3; ++e) map.partialFit(scans);
  const Vec<2> here = first.path.row(first.path.rows() / 6).transpose();
  ASSERT_FALSE(evaluatePath<2>(map, first.path, w.start, w.goal).success);
  const SfgmpResult<2> again = planner.replan(first, here, w.goal);
  ASSERT_EQ(again.status, PlannerStatus::ExactSolution) << again.init.message;
  EXPECT_EQ(again.init.used, Initialisation::Global);
  EXPECT_NE(again.path.col(1).mean() > 2.0, above);  // the other side now
  const PathMetrics m =
      evaluatePath<2>(map, again.path, here, w.goal, {}, blocked.signedDistanceFunction());
  EXPECT_GT(m.minClearance, 0.0);
  // A result without a path cannot be continued.
  EXPECT_THROW(planner.replan(SfgmpResult<2>{}, here, w.goal), InvalidArgument);
}

TEST(Initialisation, ThreeDimensionalAutoGoesRoundTheBall) {
  const World<3> w = test::fixtureWorld3();
  World<3> centred = w;
  centred.discs[0].centre = Vec<3>(3.0, 2.0, 2.0);  // on the line
  const GeometryField<3> field(centred, 0.05, 0.2);
  const SfgmpResult<3> r = SfgmpPlanner<3>(field).solve(w.start, w.goal);
  ASSERT_EQ(r.status, PlannerStatus::ExactSolution);
  EXPECT_EQ(r.init.used, Initialisation::Global);
}

}  // namespace
}  // namespace sfgmp
