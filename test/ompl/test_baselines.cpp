/// \file test_baselines.cpp
/// \brief OMPL baselines on fixture worlds: the validity checker against the field, motion
/// resolution, paths valid under the dense metric, seeding, coarse paths, input errors.

#include "fixtures/worlds.hpp"

#include "sfgmp/ompl/baselines.hpp"
#include "sfgmp/ompl/space.hpp"
#include "sfgmp/path_metrics.hpp"
#include "sfgmp/random.hpp"

#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <gtest/gtest.h>

#include <cmath>

namespace sfgmp::ompl {
namespace {

using test::wallWorld2;
using test::wallWorld3;
namespace ob = ::ompl::base;

using Body2 = std::vector<Vec<2>>;

/// n points on a circle of the given radius (no centre).
Body2 discBody(double radius, int n) {
  Body2 body;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * k / n;
    body.emplace_back(radius * std::cos(a), radius * std::sin(a));
  }
  return body;
}

const Body2 kPoint = {Vec<2>::Zero()};

template <int D>
ob::ScopedState<> stateAt(const ob::SpaceInformationPtr& si, const Vec<D>& x) {
  ob::ScopedState<> s(si->getStateSpace());
  for (int i = 0; i < D; ++i) s[i] = x[i];
  return s;
}

TEST(OmplValidity, CheckerAgreesWithTheFieldsOccupancy) {
  const auto field = wallWorld2();
  const Body2& none = kPoint;
  const Body2 disc = discBody(0.3, 8);
  const auto siPoint = makeSpaceInformation<2>(field, none, 0.5);
  const auto siDisc = makeSpaceInformation<2>(field, disc, 0.5);
  const auto siStrict = makeSpaceInformation<2>(field, none, 0.2);
  OmplOptions<2> discOptions;
  discOptions.bodyPoints = disc;
  const OmplPlanner<2> planner(field, PlannerKind::RrtStar, discOptions);
  Rng rng(3);
  int valid = 0, invalid = 0;
  for (int i = 0; i < 4000; ++i) {
    // Sample mostly near the wall, where the decision is not trivial.
    const Vec<2> x(rng.uniform(3.5, 6.5), rng.uniform(0.0, 8.5));
    const double p = field.occupancy(x);
    double worst = -1;
    for (const Vec<2>& u : disc) worst = std::max(worst, field.occupancy(Vec<2>(x + u)));
    EXPECT_EQ(siPoint->isValid(stateAt<2>(siPoint, x).get()), p < 0.5) << x.transpose();
    EXPECT_EQ(siStrict->isValid(stateAt<2>(siStrict, x).get()), p < 0.2) << x.transpose();
    EXPECT_EQ(siDisc->isValid(stateAt<2>(siDisc, x).get()), worst < 0.5) << x.transpose();
    EXPECT_EQ(planner.isValid(x), worst < 0.5);
    EXPECT_DOUBLE_EQ(planner.bodyOccupancy(x), worst);
    (p < 0.5 ? valid : invalid)++;
  }
  EXPECT_GT(valid, 500);
  EXPECT_GT(invalid, 500);
  // Outside the bounds a state is invalid even where the field is free.
  EXPECT_FALSE(siPoint->isValid(stateAt<2>(siPoint, Vec<2>(-0.5, 2.0)).get()));
  EXPECT_FALSE(planner.isValid(Vec<2>(10.5, 2.0)));
  EXPECT_FALSE(planner.isValid(Vec<2>(NAN, 2.0)));
}

TEST(OmplValidity, MotionsAreCheckedAtTheDenseMetricSpacing) {
  // A 3 cm thick wall: a motion through it is caught only with checks < 3 cm apart.
  const auto thin = test::boxField<2>(test::makeBox<2>({0, 0}, {10, 10}),
                                      {test::makeBox<2>({4.985, 0}, {5.015, 10})}, 0.002, 0.1);
  const Body2& none = kPoint;
  const auto si = makeSpaceInformation<2>(thin, none, 0.5);
  const double segment = si->getStateSpace()->getLongestValidSegmentLength();
  EXPECT_NEAR(segment, 0.02, 1e-9);  // min(0.02, resolution / 2)
  EXPECT_LE(segment, thin.resolution() / 2);
  for (double y = 0.5; y < 10; y += 0.37) {
    EXPECT_FALSE(si->checkMotion(stateAt<2>(si, Vec<2>(1.0, y)).get(),
                                 stateAt<2>(si, Vec<2>(9.0, 10 - y)).get()))
        << y;
  }
  EXPECT_TRUE(si->checkMotion(stateAt<2>(si, Vec<2>(1.0, 1.0)).get(),
                              stateAt<2>(si, Vec<2>(4.0, 9.0)).get()));
  // An explicit spacing is honoured; one coarser than resolution / 2 is refused.
  const auto fine = makeSpaceInformation<2>(thin, none, 0.5, 0.01);
  EXPECT_NEAR(fine->getStateSpace()->getLongestValidSegmentLength(), 0.01, 1e-9);
  EXPECT_THROW(makeSpaceInformation<2>(thin, none, 0.5, 0.06), InvalidArgument);
  OmplOptions<2> coarse;
  coarse.motionSpacing = 0.2;
  EXPECT_THROW(OmplPlanner<2>(thin, PlannerKind::RrtStar, coarse), InvalidArgument);
}

class OmplPlannerTest : public ::testing::TestWithParam<PlannerKind> {};

TEST_P(OmplPlannerTest, PathOnTheWallWorldIsValidUnderTheDenseMetric) {
  const auto field = wallWorld2();
  OmplOptions<2> options;
  options.timeBudget = 0.3;
  options.seed = 11;
  OmplPlanner<2> planner(field, GetParam(), options);
  const Vec<2> start(2, 2), goal(8, 2);
  const auto result = planner.solve(start, goal);
  ASSERT_EQ(result.status, PlannerStatus::ExactSolution) << toString(result.status);
  ASSERT_GE(result.path.rows(), 3);  // the straight line is blocked
  EXPECT_LE((result.path.row(0).transpose() - start).norm(), 1e-9);
  EXPECT_LE((result.path.row(result.path.rows() - 1).transpose() - goal).norm(), 1e-6);
  // The independent dense metric agrees the path is collision-free.
  const PathMetrics m = evaluatePath<2>(field, result.path, start, goal);
  EXPECT_TRUE(m.success);
  EXPECT_LT(m.maxOccupancy, 0.5);
  EXPECT_DOUBLE_EQ(m.maxOccupancy, result.metrics.maxOccupancy);
  // Brute force: every 5 mm along the path the field is below 0.5, and the path went round the
  // wall's end (y > 7) to get from one side to the other.
  const PointSet<2> dense = densify<2>(result.path, 0.005);
  double top = 0;
  for (Eigen::Index i = 0; i < dense.rows(); ++i) {
    EXPECT_LT(field.occupancy(Vec<2>(dense.row(i).transpose())), 0.5);
    top = std::max(top, dense(i, 1));
  }
  EXPECT_GT(top, 7.0);
  EXPECT_GE(m.length, 2 * std::hypot(3.0, 5.0));  // round the wall's end, shortest possible
  EXPECT_GT(result.planSeconds, 0);
  EXPECT_GT(result.iterations, 0);
}

INSTANTIATE_TEST_SUITE_P(AllPlanners, OmplPlannerTest,
                         ::testing::Values(PlannerKind::RrtStar, PlannerKind::PrmStar,
                                           PlannerKind::RrtConnect),
                         [](const auto& info) { return toString(info.param); });

TEST(OmplPlanner, WithABodyTheWholeFootprintStaysFree) {
  const auto field = wallWorld2();
  OmplOptions<2> options;
  options.timeBudget = 0.3;
  options.bodyPoints = discBody(0.4, 12);
  OmplPlanner<2> planner(field, PlannerKind::RrtConnect, options);
  const auto result = planner.solve(Vec<2>(2, 2), Vec<2>(8, 2));
  ASSERT_EQ(result.status, PlannerStatus::ExactSolution);
  const PointSet<2> dense = densify<2>(result.path, 0.01);
  for (Eigen::Index i = 0; i < dense.rows(); ++i)
    EXPECT_LT(planner.bodyOccupancy(dense.row(i).transpose()), 0.5);
}

TEST(OmplPlanner, SameSeedGivesTheSamePathWithinOneProcess) {
  const auto field = wallWorld2();
  const Vec<2> start(2, 2), goal(8, 2);
  OmplOptions<2> connect;
  connect.seed = 7;
  connect.timeBudget = 5.0;  // RRT-Connect stops at its first solution, long before
  OmplOptions<2> star = connect;
  star.maxIterations = 400;  // RRT* stops on the cap, long before the budget
  star.timeBudget = 60.0;

  const auto a = OmplPlanner<2>(field, PlannerKind::RrtConnect, connect).solve(start, goal);
  const auto s1 = OmplPlanner<2>(field, PlannerKind::RrtStar, star).solve(start, goal);
  // Something else draws OMPL random numbers in between.
  OmplOptions<2> other;
  other.timeBudget = 0.05;
  other.seed = 99;
  OmplPlanner<2>(field, PlannerKind::PrmStar, other).solve(start, goal);
  const auto b = OmplPlanner<2>(field, PlannerKind::RrtConnect, connect).solve(start, goal);
  const auto s2 = OmplPlanner<2>(field, PlannerKind::RrtStar, star).solve(start, goal);

  ASSERT_EQ(a.status, PlannerStatus::ExactSolution);
  ASSERT_EQ(a.path.rows(), b.path.rows());
  EXPECT_TRUE(a.path == b.path);
  ASSERT_EQ(s1.status, PlannerStatus::ExactSolution);
  ASSERT_EQ(s1.path.rows(), s2.path.rows());
  EXPECT_TRUE(s1.path == s2.path);
  EXPECT_EQ(s1.iterations, s2.iterations);

  connect.seed = 8;
  const auto c = OmplPlanner<2>(field, PlannerKind::RrtConnect, connect).solve(start, goal);
  ASSERT_EQ(c.status, PlannerStatus::ExactSolution);
  EXPECT_FALSE(c.path.rows() == a.path.rows() && c.path == a.path);
}

TEST(OmplCoarsePath, SimplifiedRrtConnectPathIsValidShorterAndDeterministic) {
  const auto field = wallWorld2();
  const Vec<2> start(2, 2), goal(8, 2);
  CoarsePathOptions<2> raw;
  raw.seed = 5;
  raw.attempts = 1;
  raw.simplifyRounds = 0;
  CoarsePathOptions<2> simplified = raw;
  simplified.simplifyRounds = 3;
  const auto r = coarsePath<2>(field, start, goal, raw);
  const auto s = coarsePath<2>(field, start, goal, simplified);
  const auto s2 = coarsePath<2>(field, start, goal, simplified);
  ASSERT_EQ(r.status, PlannerStatus::ExactSolution);
  ASSERT_EQ(s.status, PlannerStatus::ExactSolution);
  EXPECT_TRUE(s.metrics.success);
  EXPECT_LE(s.path.rows(), r.path.rows());
  EXPECT_LE(s.metrics.length, r.metrics.length + 1e-9);
  EXPECT_LE(s.metrics.length, 1.5 * 2 * std::hypot(3.0, 5.0));
  EXPECT_TRUE(s.path.rows() == s2.path.rows() && s.path == s2.path);
  EXPECT_LE((s.path.row(0).transpose() - start).norm(), 1e-9);
  EXPECT_LE((s.path.row(s.path.rows() - 1).transpose() - goal).norm(), 1e-9);

  // More attempts: the first one is the single attempt above (same seed sequence), so the best
  // of several is never longer; and it is reproducible too.
  CoarsePathOptions<2> several = simplified;
  several.attempts = 6;
  several.goodEnough = 0;  // run all six
  const auto m = coarsePath<2>(field, start, goal, several);
  const auto m2 = coarsePath<2>(field, start, goal, several);
  ASSERT_EQ(m.status, PlannerStatus::ExactSolution);
  EXPECT_LE(m.metrics.length, s.metrics.length + 1e-12);
  EXPECT_GT(m.iterations, s.iterations);
  EXPECT_TRUE(m.path.rows() == m2.path.rows() && m.path == m2.path);
}

TEST(OmplPlanner, ThreeDimensionalWorld) {
  const auto field = wallWorld3();
  const Vec<3> start(2, 2, 5), goal(8, 2, 5);
  for (PlannerKind kind : {PlannerKind::RrtConnect, PlannerKind::RrtStar}) {
    OmplOptions<3> options;
    options.timeBudget = 0.3;
    const auto result = OmplPlanner<3>(field, kind, options).solve(start, goal);
    ASSERT_EQ(result.status, PlannerStatus::ExactSolution) << toString(kind);
    const PathMetrics m = evaluatePath<3>(field, result.path, start, goal);
    EXPECT_TRUE(m.success) << toString(kind);
  }
  const auto coarse = coarsePath<3>(field, start, goal);
  EXPECT_EQ(coarse.status, PlannerStatus::ExactSolution);
}

TEST(OmplPlanner, UnreachableGoalGivesNoExactSolution) {
  // The goal sits in a closed room.
  const std::vector<Box<2>> walls = {
      test::makeBox<2>({6, 0.5}, {9.5, 1}), test::makeBox<2>({6, 3}, {9.5, 3.5}),
      test::makeBox<2>({6, 0.5}, {6.5, 3.5}), test::makeBox<2>({9, 0.5}, {9.5, 3.5})};
  const auto field = test::boxField<2>(test::makeBox<2>({0, 0}, {10, 10}), walls, 0.05, 0.1);
  for (PlannerKind kind : {PlannerKind::RrtStar, PlannerKind::RrtConnect, PlannerKind::PrmStar}) {
    OmplOptions<2> options;
    options.timeBudget = 0.15;
    const auto result = OmplPlanner<2>(field, kind, options).solve(Vec<2>(2, 2), Vec<2>(7.75, 2));
    EXPECT_NE(result.status, PlannerStatus::ExactSolution) << toString(kind);
    if (hasPath(result.status)) {
      EXPECT_FALSE(result.metrics.success);
    } else {
      EXPECT_EQ(result.status, PlannerStatus::NoSolution) << toString(kind);
      EXPECT_EQ(result.path.rows(), 0);
    }
  }
}

TEST(OmplCoarsePath, UnreachableGoalEndsOnTheIterationCapWithoutAClock) {
  // The closed room above: no wall-clock cap (the default), so only the iteration cap ends the
  // search; the first attempt without a path ends the attempts, and the outcome is the same
  // every time.
  const std::vector<Box<2>> walls = {
      test::makeBox<2>({6, 0.5}, {9.5, 1}), test::makeBox<2>({6, 3}, {9.5, 3.5}),
      test::makeBox<2>({6, 0.5}, {6.5, 3.5}), test::makeBox<2>({9, 0.5}, {9.5, 3.5})};
  const auto field = test::boxField<2>(test::makeBox<2>({0, 0}, {10, 10}), walls, 0.05, 0.1);
  CoarsePathOptions<2> o;
  ASSERT_EQ(o.timeBudget, 0.0);
  o.maxIterations = 300;
  const auto a = coarsePath<2>(field, Vec<2>(2, 2), Vec<2>(7.75, 2), o);
  const auto b = coarsePath<2>(field, Vec<2>(2, 2), Vec<2>(7.75, 2), o);
  EXPECT_NE(a.status, PlannerStatus::ExactSolution);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_TRUE(a.path.rows() == b.path.rows() && a.path == b.path);
  // The first attempt ended without a path, so no other attempt ran: the trees are exactly those
  // of a single attempt (same seed sequence), not 16 attempts' worth.
  CoarsePathOptions<2> one = o;
  one.attempts = 1;
  EXPECT_EQ(coarsePath<2>(field, Vec<2>(2, 2), Vec<2>(7.75, 2), one).iterations, a.iterations);
}

TEST(OmplPlanner, InvalidQueriesAndOptions) {
  const auto field = wallWorld2();
  OmplPlanner<2> planner(field, PlannerKind::RrtConnect);
  EXPECT_EQ(planner.solve(Vec<2>(5, 3), Vec<2>(8, 2)).status, PlannerStatus::InvalidStart);
  EXPECT_EQ(planner.solve(Vec<2>(2, 2), Vec<2>(5, 1)).status, PlannerStatus::InvalidGoal);
  EXPECT_THROW(planner.solve(Vec<2>(-1, 2), Vec<2>(8, 2)), InvalidArgument);
  EXPECT_THROW(planner.solve(Vec<2>(2, 2), Vec<2>(8, 11)), InvalidArgument);
  EXPECT_THROW(planner.solve(Vec<2>(NAN, 2), Vec<2>(8, 2)), InvalidArgument);
  try {
    planner.solve(Vec<2>(2, 2), Vec<2>(8, 12.5));
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("goal (8, 12.5)"), std::string::npos) << e.what();
  }
  const auto bad = [&](auto mutate) {
    OmplOptions<2> o;
    mutate(o);
    EXPECT_THROW(OmplPlanner<2>(field, PlannerKind::RrtStar, o), InvalidArgument);
  };
  bad([](OmplOptions<2>& o) { o.seed = 0; });
  bad([](OmplOptions<2>& o) { o.timeBudget = 0; });
  bad([](OmplOptions<2>& o) { o.timeBudget = NAN; });
  bad([](OmplOptions<2>& o) { o.validThreshold = -0.1; });
  bad([](OmplOptions<2>& o) { o.goalBias = 1.5; });
  bad([](OmplOptions<2>& o) { o.maxIterations = -1; });
  bad([](OmplOptions<2>& o) { o.bodyPoints = {Vec<2>(NAN, 0)}; });
  bad([](OmplOptions<2>& o) { o.bodyPoints.clear(); });
  EXPECT_THROW(plannerKindFromString("rrt"), InvalidArgument);
  EXPECT_EQ(plannerKindFromString("prmstar"), PlannerKind::PrmStar);
  CoarsePathOptions<2> coarse;
  coarse.simplifyRounds = -1;
  EXPECT_THROW(coarsePath<2>(field, Vec<2>(2, 2), Vec<2>(8, 2), coarse), InvalidArgument);
  const auto badCoarse = [&](auto mutate) {
    CoarsePathOptions<2> c;
    mutate(c);
    EXPECT_THROW(coarsePath<2>(field, Vec<2>(2, 2), Vec<2>(8, 2), c), InvalidArgument);
  };
  badCoarse([](CoarsePathOptions<2>& c) { c.maxIterations = -1; });
  badCoarse([](CoarsePathOptions<2>& c) { c.timeBudget = -1; });
  badCoarse([](CoarsePathOptions<2>& c) { c.maxIterations = 0; });  // and no time budget: no end
  // A clock cap alone, or both caps, that the attempts do not reach: the same path as the
  // iteration cap alone (each attempt ends at its first solution).
  CoarsePathOptions<2> capped;
  capped.seed = 5;
  const auto c = coarsePath<2>(field, Vec<2>(2, 2), Vec<2>(8, 2), capped);
  ASSERT_EQ(c.status, PlannerStatus::ExactSolution);
  CoarsePathOptions<2> timed = capped;
  timed.timeBudget = 60.0;
  for (long cap : {0L, capped.maxIterations}) {
    timed.maxIterations = cap;
    const auto t = coarsePath<2>(field, Vec<2>(2, 2), Vec<2>(8, 2), timed);
    EXPECT_TRUE(t.path.rows() == c.path.rows() && t.path == c.path) << cap;
  }
}

TEST(OmplObjective, OccupancyWeightedLengthIsTheIntegral) {
  const Body2& none = kPoint;
  // Constant field: cost = length (1 + w p), exactly.
  const test::ConstantField<2> flat(test::makeBox<2>({0, 0}, {10, 10}), 0.2);
  const auto si = makeSpaceInformation<2>(flat, none, 0.5);
  const auto objective = makeObjective<2>(si, flat, none, 3.0, 0.1);
  const Vec<2> a(1, 1), b(4, 5);
  EXPECT_NEAR(objective->motionCost(stateAt<2>(si, a).get(), stateAt<2>(si, b).get()).value(),
              5.0 * (1 + 3.0 * 0.2), 1e-12);
  EXPECT_NEAR(
      objective->motionCostHeuristic(stateAt<2>(si, a).get(), stateAt<2>(si, b).get()).value(),
      5.0, 1e-12);
  // Varying field: against a fine midpoint-rule integral.
  const auto field = wallWorld2();
  const auto si2 = makeSpaceInformation<2>(field, none, 0.5);
  const auto weighted = makeObjective<2>(si2, field, none, 2.0, 0.01);
  const Vec<2> c(3.5, 7.5), d(6.5, 6.5);
  const int n = 200000;
  double integral = 0;
  for (int i = 0; i < n; ++i)
    integral += 1 + 2.0 * field.occupancy(Vec<2>(c + (d - c) * ((i + 0.5) / n)));
  integral *= (d - c).norm() / n;
  EXPECT_NEAR(weighted->motionCost(stateAt<2>(si2, c).get(), stateAt<2>(si2, d).get()).value(),
              integral, 1e-3 * integral);
  // Weight 0 is plain path length.
  const auto length = makeObjective<2>(si2, field, none, 0.0, 0.1);
  EXPECT_NEAR(length->motionCost(stateAt<2>(si2, c).get(), stateAt<2>(si2, d).get()).value(),
              (d - c).norm(), 1e-12);
}

TEST(OmplPlanner, ClearanceWeightedRrtStarFindsAValidPath) {
  const auto field = wallWorld2();
  OmplOptions<2> options;
  options.timeBudget = 0.3;
  options.clearanceWeight = 5.0;
  const auto result =
      OmplPlanner<2>(field, PlannerKind::RrtStar, options).solve(Vec<2>(2, 2), Vec<2>(8, 2));
  ASSERT_EQ(result.status, PlannerStatus::ExactSolution);
  EXPECT_TRUE(result.metrics.success);
}

}  // namespace
}  // namespace sfgmp::ompl
