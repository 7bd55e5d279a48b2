/// \file test_sfgmp.cpp
/// \brief SFGMP (Algorithm 1) on fixture worlds: properties, not magic numbers.

#include "fixtures/worlds.hpp"
#include "sfgmp/sfgmp_planner.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace sfgmp {
namespace {

using test::fixtureMap;
using test::fixtureWorld;

TEST(Sfgmp, LowersTheObjectiveAndEndsCollisionFree) {
  const World<2> w = fixtureWorld();
  const HilbertMap<2>& map = fixtureMap();
  // The straight line is blocked.
  PointSet<2> line(2, 2);
  line.row(0) = w.start.transpose();
  line.row(1) = w.goal.transpose();
  ASSERT_FALSE(evaluatePath<2>(map, line, w.start, w.goal).success);
  for (std::uint64_t seed : {0u, 1u, 2u}) {
    SfgmpOptions<2> o;
    o.init = Initialisation::Straight;  // Algorithm 1 without an initial path
    o.seed = seed;
    SfgmpPlanner<2> planner(map, o);
    const SfgmpResult<2> r = planner.solve(w.start, w.goal);
    ASSERT_EQ(r.status, PlannerStatus::ExactSolution) << "seed " << seed;
    EXPECT_TRUE(r.metrics.success);
    EXPECT_LT(r.metrics.maxOccupancy, 0.5);
    ASSERT_FALSE(r.trace.empty());
    EXPECT_LT(r.trace.back().objective, r.trace.front().objective);
    EXPECT_LT(r.trace.back().maxOccupancy, r.trace.front().maxOccupancy);
    // Collision-free in the true geometry too.
    const PathMetrics m =
        evaluatePath<2>(map, r.path, w.start, w.goal, {}, w.signedDistanceFunction());
    EXPECT_GT(m.minClearance, 0.0);
    EXPECT_EQ(r.iterations, static_cast<int>(r.trace.size()));
    EXPECT_GT(r.meanUpdateSeconds, 0.0);
    // The GP path agrees with the polyline it produced.
    for (double t : {0.0, 0.37, 1.0}) {
      const Eigen::Index row = std::lround(t * (r.path.rows() - 1));
      EXPECT_LT((r.gp(static_cast<double>(row) / (r.path.rows() - 1)) -
                 Vec<2>(r.path.row(row).transpose()))
                    .norm(),
                1e-12);
    }
  }
}

TEST(Sfgmp, BoundaryConditionsHoldAfterEveryIteration) {
  const World<2> w = fixtureWorld();
  SfgmpOptions<2> o;
  o.init = Initialisation::Straight;  // one run of Algorithm 1 (auto may refine several)
  o.maxIterations = 150;
  o.tolerance = 0;  // run them all
  o.path.maxTerms = 80;  // compactions happen often
  SfgmpPlanner<2> planner(fixtureMap(), o);
  int calls = 0;
  double worst = 0;
  planner.setCallback([&](const IterationRecord&, const GPPath<2>& p) {
    ++calls;
    worst = std::max({worst, (p(0.0) - w.start).norm(), (p(1.0) - w.goal).norm()});
  });
  const SfgmpResult<2> r = planner.solve(w.start, w.goal);
  EXPECT_EQ(calls, 150);
  EXPECT_GT(r.gp.compactions(), 5);
  EXPECT_LT(worst, 1e-6);
  EXPECT_LT(r.metrics.startError, 1e-6);
  EXPECT_LT(r.metrics.goalError, 1e-6);
}

TEST(Sfgmp, HeadingConstraintsHold) {
  const World<2> w = fixtureWorld();
  SfgmpOptions<2> o;
  o.startHeading = Vec<2>(0.0, 4.0);  // leave upwards
  o.goalHeading = Vec<2>(4.6, 0.0);
  SfgmpPlanner<2> planner(fixtureMap(), o);
  const SfgmpResult<2> r = planner.solve(w.start, w.goal);
  Vec<2> d0, d1;
  r.gp.evaluate(0.0, nullptr, &d0);
  r.gp.evaluate(1.0, nullptr, &d1);
  EXPECT_LT((d0 - *o.startHeading).norm(), 0.05);
  EXPECT_LT((d1 - *o.goalHeading).norm(), 0.05);
}

TEST(Sfgmp, PureSmoothnessRunLowersDynamicsCost) {
  // Field = 0: only the smoothness term acts; U_dyn = 1/2 int ||xi'||^2 must fall. (With the
  // sign printed in Eq. (18) it would grow.)
  const test::ConstantField<2> field({Vec<2>(-1, -3), Vec<2>(11, 3)});
  PointSet<2> wiggly(7, 2);
  wiggly << 0, 0, 1.5, 1.5, 3, -1.5, 5, 1.5, 7, -1.5, 8.5, 1.5, 10, 0;
  SfgmpOptions<2> o;
  o.lambda = 0.05;
  o.maxIterations = 200;
  o.stepDecay = 0;
  o.tolerance = 0;
  SfgmpPlanner<2> planner(field, o);
  std::vector<double> udyn;
  planner.setCallback([&](const IterationRecord&, const GPPath<2>& p) {
    udyn.push_back(p.dynamicsCost());
  });
  const GPPath<2> initial = GPPath<2>::fromPolyline(wiggly, o.path);
  const SfgmpResult<2> r = planner.solve(Vec<2>(0, 0), Vec<2>(10, 0), wiggly);
  ASSERT_EQ(udyn.size(), 200u);
  const double u0 = initial.dynamicsCost();
  EXPECT_LT(udyn.front(), u0);
  EXPECT_LT(udyn.back(), 0.7 * u0);
  // Never above the start and decreasing on average (stochastic, so not strictly monotone).
  for (double u : udyn) EXPECT_LE(u, u0 * (1 + 1e-9));
  EXPECT_LT(udyn[199], udyn[99]);
  EXPECT_GE(udyn.back(), 0.5 * 100.0 - 1e-6);  // the straight line's 1/2 |goal - start|^2
}

/// The field p_k(x) = p(x / k): the same world k times larger.
class ScaledField final : public OccupancyField<2> {
 public:
  ScaledField(const OccupancyField<2>& base, double k) : base_(base), k_(k) {}
  double occupancy(const Vec<2>& x) const override { return base_.occupancy(x / k_); }
  double occupancy(const Vec<2>& x, Vec<2>& g) const override {
    const double p = base_.occupancy(x / k_, g);
    g /= k_;
    return p;
  }
  Box<2> bounds() const override {
    const Box<2> b = base_.bounds();
    return {k_ * b.lo, k_ * b.hi};
  }
  double resolution() const override { return k_ * base_.resolution(); }

 private:
  const OccupancyField<2>& base_;
  double k_;
};

TEST(Sfgmp, NormalizedLambdaKeepsTheBalanceOfTheTwoTermsOnAnyScale) {
  // In a world k times larger, with the lengths in the options scaled to match (eta_0 in m^2,
  // noises and kernel variance in m^2, the step cap and tolerance in m), the normalised
  // objective gives exactly the k times larger path: both gradient terms shrink by 1 / k.
  // With the raw lambda the smoothness term grows by k relative to the obstacle term.
  const World<2> w = fixtureWorld();
  const HilbertMap<2>& map = fixtureMap();
  const double k = 3.0;
  const ScaledField big(map, k);
  const auto scaled = [k](SfgmpOptions<2> o) {
    o.stepSize *= k * k;
    o.maxStep *= k;
    o.tolerance *= k;
    o.observationNoise *= k * k;
    o.boundaryNoise *= k * k;
    o.path.kernel.variance *= k * k;
    return o;
  };
  for (bool normalize : {true, false}) {
    SfgmpOptions<2> o;
    o.init = Initialisation::Straight;  // Algorithm 1 from the line on both scales
    o.seed = 3;
    o.normalizeLambda = normalize;
    if (!normalize) o.lambda = 0.25 / (w.goal - w.start).squaredNorm();  // same at scale 1
    SfgmpPlanner<2> small(map, o), large(big, scaled(o));
    const SfgmpResult<2> a = small.solve(w.start, w.goal);
    const SfgmpResult<2> b = large.solve(k * w.start, k * w.goal);
    ASSERT_EQ(a.status, PlannerStatus::ExactSolution);
    double gap = 0;
    for (double t = 0; t <= 1.0; t += 0.01) gap = std::max(gap, (b.gp(t) / k - a.gp(t)).norm());
    if (normalize) {
      EXPECT_EQ(a.iterations, b.iterations);
      EXPECT_LT(gap, 1e-6);
      // (the output polyline and the dense check sample at most 2 cm apart on both scales, so
      // not at exactly the same t)
      EXPECT_NEAR(b.metrics.length, k * a.metrics.length, 1e-4 * k * a.metrics.length);
      EXPECT_NEAR(b.metrics.maxOccupancy, a.metrics.maxOccupancy, 1e-3);
    } else {
      EXPECT_GT(gap, 0.05);  // the raw lambda pulls the large path tighter
    }
  }
}

TEST(Sfgmp, ReturnsTheBestIterateAndNeverWorsensAValidInitialPath) {
  const World<2> w = fixtureWorld();
  const HilbertMap<2>& map = fixtureMap();
  SfgmpOptions<2> o;
  o.seed = 4;
  const SfgmpResult<2> first = SfgmpPlanner<2>(map, o).solve(w.start, w.goal);
  ASSERT_TRUE(first.metrics.success);
  // Far too much smoothing: the iterates are pulled through the obstacles.
  o.lambda = 200;
  o.maxIterations = 60;
  SfgmpPlanner<2> planner(map, o);
  std::vector<GPPath<2>> iterates;
  planner.setCallback([&](const IterationRecord&, const GPPath<2>& p) { iterates.push_back(p); });
  const SfgmpResult<2> r = planner.solve(w.start, w.goal, first.path);
  ASSERT_FALSE(r.trace.empty());
  EXPECT_GT(r.trace.back().maxOccupancy, 0.5);  // the last iterate collides ...
  EXPECT_TRUE(r.metrics.success);                // ... the returned path does not
  // It is the initial path or the valid iterate of the lowest objective.
  int best = -1;
  for (int i = 0; i < static_cast<int>(r.trace.size()); ++i)
    if (r.trace[static_cast<std::size_t>(i)].maxOccupancy < 0.5 &&
        (best < 0 || r.trace[static_cast<std::size_t>(i)].objective <
                         r.trace[static_cast<std::size_t>(best)].objective))
      best = i;
  const GPPath<2> initial = GPPath<2>::fromPolyline(first.path, o.path);
  double toInitial = 0, toBest = best >= 0 ? 0.0 : 1e9;
  for (double t = 0.05; t < 1.0; t += 0.05) {
    toInitial = std::max(toInitial, (r.gp(t) - initial(t)).norm());
    if (best >= 0)
      toBest = std::max(toBest, (r.gp(t) - iterates[static_cast<std::size_t>(best)](t)).norm());
  }
  EXPECT_TRUE(toInitial < 1e-3 || toBest < 1e-12) << toInitial << " " << toBest;
  // keepBest = false: the last iterate, in collision.
  o.keepBest = false;
  const SfgmpResult<2> last = SfgmpPlanner<2>(map, o).solve(w.start, w.goal, first.path);
  EXPECT_FALSE(last.metrics.success);
}

TEST(Sfgmp, SameSeedSamePathDifferentSeedDifferentPath) {
  const World<2> w = fixtureWorld();
  SfgmpOptions<2> o;
  o.seed = 7;
  SfgmpPlanner<2> a(fixtureMap(), o), b(fixtureMap(), o);
  const SfgmpResult<2> ra = a.solve(w.start, w.goal);
  const SfgmpResult<2> rb = b.solve(w.start, w.goal);
  EXPECT_EQ(ra.iterations, rb.iterations);
  ASSERT_EQ(ra.path.rows(), rb.path.rows());
  EXPECT_EQ(ra.path, rb.path);  // bitwise
  o.seed = 8;
  SfgmpPlanner<2> c(fixtureMap(), o);
  const SfgmpResult<2> rc = c.solve(w.start, w.goal);
  EXPECT_GT((rc.gp(0.5) - ra.gp(0.5)).norm(), 1e-6);
}

TEST(Sfgmp, EvaluationCostStaysBounded) {
  const World<2> w = fixtureWorld();
  SfgmpOptions<2> o;
  o.maxIterations = 1500;
  o.tolerance = 0;
  o.recordTrace = true;
  o.convergenceSamples = 11;
  o.keepBest = false;  // r.gp is then the last of the 1500 iterates
  SfgmpPlanner<2> planner(fixtureMap(), o);
  const SfgmpResult<2> r = planner.solve(w.start, w.goal);
  ASSERT_EQ(r.trace.size(), 1500u);
  int most = 0;
  for (const auto& rec : r.trace) most = std::max(most, rec.terms);
  EXPECT_LE(most, o.path.resolvedMaxTerms());
  EXPECT_GT(r.gp.compactions(), 50);
  EXPECT_LT(r.gp.maxCompactionError(), 1e-6);
}

TEST(Sfgmp, JointBatchConditioningAlsoWorks) {
  const World<2> w = fixtureWorld();
  SfgmpOptions<2> o;
  o.sequential = false;
  o.observationNoise = 1e-2;
  SfgmpPlanner<2> planner(fixtureMap(), o);
  const SfgmpResult<2> r = planner.solve(w.start, w.goal);
  EXPECT_TRUE(hasPath(r.status));
  EXPECT_LT(r.metrics.startError, 1e-6);
  EXPECT_LT(r.trace.back().objective, r.trace.front().objective);
}

TEST(Sfgmp, InvalidStartGoalAndBadArguments) {
  const World<2> w = fixtureWorld();
  SfgmpPlanner<2> planner(fixtureMap());
  const Vec<2> inside = w.discs[0].centre + Vec<2>(0.55, 0.0);  // on the occupied ring
  ASSERT_GE(fixtureMap().occupancy(inside), 0.5);
  EXPECT_EQ(planner.solve(inside, w.goal).status, PlannerStatus::InvalidStart);
  EXPECT_EQ(planner.solve(w.start, inside).status, PlannerStatus::InvalidGoal);
  EXPECT_TRUE(planner.solve(inside, w.goal).path.rows() == 0);
  EXPECT_THROW(planner.solve(Vec<2>(NAN, 1), w.goal), InvalidArgument);
  EXPECT_THROW(planner.solve(w.start, Vec<2>(100, 1)), InvalidArgument);
  try {
    planner.solve(w.start, Vec<2>(100, 1));
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("goal"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("100"), std::string::npos);
  }
  SfgmpOptions<2> bad;
  bad.stepSize = -1;
  EXPECT_THROW(SfgmpPlanner<2>(fixtureMap(), bad), InvalidArgument);
  bad = {};
  bad.preconditioner << 1, 0, 0, -1;
  EXPECT_THROW(SfgmpPlanner<2>(fixtureMap(), bad), InvalidArgument);
  bad = {};
  bad.bodyPoints.clear();
  EXPECT_THROW(SfgmpPlanner<2>(fixtureMap(), bad), InvalidArgument);
}

TEST(Sfgmp, TimeBudgetStopsTheRun) {
  const World<2> w = fixtureWorld();
  SfgmpOptions<2> o;
  o.timeBudget = 1e-9;  // ends after the first iteration
  SfgmpPlanner<2> planner(fixtureMap(), o);
  const SfgmpResult<2> r = planner.solve(w.start, w.goal);
  EXPECT_EQ(r.iterations, 1);
  EXPECT_TRUE(r.status == PlannerStatus::Timeout || r.status == PlannerStatus::ExactSolution);
  EXPECT_FALSE(r.converged);
}

TEST(Sfgmp, DiscFootprintRobotKeepsItsRadius) {
  const World<2> w = fixtureWorld();
  SfgmpOptions<2> o;
  o.bodyPoints = discFootprint<2>(0.15, 8);
  ASSERT_EQ(o.bodyPoints.size(), 9u);
  for (std::size_t i = 1; i < o.bodyPoints.size(); ++i)
    EXPECT_NEAR(o.bodyPoints[i].norm(), 0.15, 1e-12);
  SfgmpPlanner<2> planner(fixtureMap(), o);
  const SfgmpResult<2> r = planner.solve(w.start, w.goal);
  EXPECT_EQ(r.status, PlannerStatus::ExactSolution);
  const PathMetrics m =
      evaluatePath<2>(fixtureMap(), r.path, w.start, w.goal, {}, w.signedDistanceFunction());
  EXPECT_GT(m.minClearance, 0.1);
  PointSet<2> square(4, 2);
  square << -0.2, -0.1, 0.2, -0.1, 0.2, 0.1, -0.2, 0.1;
  const auto poly = polygonFootprint(square, 0.05);
  EXPECT_EQ(poly.size(), 1u + 8 + 4 + 8 + 4);
}

}  // namespace
}  // namespace sfgmp
