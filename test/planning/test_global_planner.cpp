/// \file test_global_planner.cpp
/// \brief The global stage against oracles: known shortest corridors (a maze, two corridors of
/// known lengths), a sealed world, a brute-force search on a small lattice, distinct homotopy
/// classes, footprints, 3D alternatives, and the lattice's reuse and invalidation.

#include "fixtures/worlds.hpp"
#include "sfgmp/footprint_field.hpp"
#include "sfgmp/global_planner.hpp"
#include "sfgmp/sfgmp_planner.hpp"  // discFootprint

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <vector>

namespace sfgmp {
namespace {

using test::GeometryField;

/// True when every point of the densely sampled path is outside the obstacles.
template <int D>
bool clearOf(const World<D>& w, const PointSet<D>& path, double margin = 0.0) {
  const PointSet<D> dense = densify<D>(path, 0.01);
  for (Eigen::Index i = 0; i < dense.rows(); ++i)
    if (!(w.signedDistance(Vec<D>(dense.row(i).transpose())) > margin)) return false;
  return true;
}

/// The point of the densely sampled path whose x is nearest `x`, coordinate `axis`.
template <int D>
double coordinateWhereXIs(const PointSet<D>& path, double x, int axis) {
  const PointSet<D> d = densify<D>(path, 0.01);
  Eigen::Index best = 0;
  for (Eigen::Index i = 0; i < d.rows(); ++i)
    if (std::abs(d(i, 0) - x) < std::abs(d(best, 0) - x)) best = i;
  return d(best, axis);
}

TEST(GlobalPlanner, FindsTheMazesOneSolutionAtItsKnownLength) {
  GlobalPlanner<2>::clearCache();
  const World<2> w = test::mazeWorld();
  const GeometryField<2> field(w, 0.05, 0.1);
  GlobalPlannerOptions o;
  o.occupancyWeight = 0;  // shortest length: the taut string is the oracle
  o.corridors = 3;
  GlobalPlanner<2> gp(o);
  const GlobalPlan<2> plan = gp.plan(field, w.start, w.goal);
  ASSERT_EQ(plan.status, PlannerStatus::ExactSolution) << plan.message;
  // One solution: every wall is attached to the border, so there is one homotopy class.
  ASSERT_EQ(plan.corridors.size(), 1u);
  const Corridor<2>& c = plan.corridors.front();
  const double shortest = test::mazeShortestLength();
  const double h = gp.info().cellSize;
  EXPECT_GE(c.length, shortest - 1e-9);
  // Simplified lattice path: within a few cells of the taut string round six corners.
  EXPECT_LE(c.length, shortest + 6 * h) << "h " << h;
  EXPECT_TRUE(clearOf<2>(w, c.path));
  EXPECT_EQ((c.path.row(0).transpose() - w.start).norm(), 0.0);
  EXPECT_EQ((c.path.row(c.path.rows() - 1).transpose() - w.goal).norm(), 0.0);
  EXPECT_TRUE(c.word.empty());
  EXPECT_EQ(gp.info().islands, 0);
}

TEST(GlobalPlanner, ReturnsBothCorridorsAtTheirKnownLengthsInDistinctClasses) {
  const World<2> w = test::twoCorridorWorld();
  const GeometryField<2> field(w, 0.05, 0.1);
  GlobalPlannerOptions o;
  o.occupancyWeight = 0;
  o.corridors = 2;
  o.corridorSlack = 0.5;
  GlobalPlanner<2> gp(o);
  const GlobalPlan<2> plan = gp.plan(field, w.start, w.goal);
  ASSERT_EQ(plan.status, PlannerStatus::ExactSolution) << plan.message;
  ASSERT_EQ(plan.corridors.size(), 2u);
  const double below = 2 * std::sqrt(10.0) + 2, above = 2 * std::sqrt(13.0) + 2;
  const double h = gp.info().cellSize;
  const Corridor<2>& a = plan.corridors[0];
  const Corridor<2>& b = plan.corridors[1];
  EXPECT_NEAR(a.length, below, 3 * h);
  EXPECT_NEAR(b.length, above, 3 * h);
  EXPECT_GE(a.length, below - 1e-9);
  EXPECT_GE(b.length, above - 1e-9);
  // Geometry: the first passes below the box, the second above.
  EXPECT_LT(coordinateWhereXIs<2>(a.path, 5.0, 1), 2.0);
  EXPECT_GT(coordinateWhereXIs<2>(b.path, 5.0, 1), 5.0);
  // Distinct classes by the crossing words, which the polylines reproduce.
  EXPECT_NE(a.word, b.word);
  EXPECT_EQ(gp.homotopyWord(a.path), a.word);
  EXPECT_EQ(gp.homotopyWord(b.path), b.word);
  EXPECT_EQ(gp.info().islands, 1);
  EXPECT_TRUE(clearOf<2>(w, a.path) && clearOf<2>(w, b.path));
  // A slack below their ratio keeps the best one only.
  o.corridorSlack = 0.05;
  const GlobalPlan<2> tight = GlobalPlanner<2>(o).plan(field, w.start, w.goal);
  ASSERT_EQ(tight.corridors.size(), 1u);
  EXPECT_EQ(tight.corridors[0].word, a.word);
}

TEST(GlobalPlanner, KCorridorsAreInDistinctHomotopyClasses) {
  // Three boxes in a row: many classes; each returned corridor has its own reduced word, and
  // two corridors with different words cannot be deformed into one another (checked by the
  // loop one and the other form: its word does not reduce to the empty word).
  World<2> w;
  w.bounds = {Vec<2>(0, 0), Vec<2>(12, 8)};
  for (double x : {3.0, 6.0, 9.0}) w.boxes.push_back({Vec<2>(x, 4.0), Vec<2>(0.6, 1.2)});
  w.start = Vec<2>(1, 4.2);
  w.goal = Vec<2>(11, 3.8);
  const GeometryField<2> field(w, 0.05, 0.1);
  GlobalPlannerOptions o;
  o.corridors = 4;
  o.corridorSlack = 1.0;
  GlobalPlanner<2> gp(o);
  const GlobalPlan<2> plan = gp.plan(field, w.start, w.goal);
  ASSERT_EQ(plan.status, PlannerStatus::ExactSolution);
  ASSERT_EQ(plan.corridors.size(), 4u);
  EXPECT_EQ(gp.info().islands, 3);
  std::set<std::vector<int>> words;
  for (const auto& c : plan.corridors) {
    EXPECT_EQ(gp.homotopyWord(c.path), c.word);
    words.insert(c.word);
    EXPECT_TRUE(clearOf<2>(w, c.path));
  }
  EXPECT_EQ(words.size(), 4u);
  for (std::size_t i = 0; i < plan.corridors.size(); ++i)
    for (std::size_t j = i + 1; j < plan.corridors.size(); ++j) {
      const PointSet<2>& a = plan.corridors[i].path;
      const PointSet<2>& b = plan.corridors[j].path;
      PointSet<2> loop(a.rows() + b.rows(), 2);
      loop.topRows(a.rows()) = a;
      loop.bottomRows(b.rows()) = b.colwise().reverse();
      EXPECT_FALSE(gp.homotopyWord(loop).empty()) << i << " " << j;
    }
  // Costs in order; the first is the best of all.
  for (std::size_t i = 1; i < plan.corridors.size(); ++i)
    EXPECT_LE(plan.corridors[i - 1].cost, plan.corridors[i].cost);
}

TEST(GlobalPlanner, ReportsNoPathOnASealedWorldWithoutSearching) {
  const World<2> w = test::sealedWorld();
  const GeometryField<2> field(w, 0.05, 0.1);
  GlobalPlanner<2> gp;
  const GlobalPlan<2> plan = gp.plan(field, w.start, w.goal);
  EXPECT_EQ(plan.status, PlannerStatus::NoSolution);
  EXPECT_TRUE(plan.corridors.empty());
  EXPECT_NE(plan.message.find("different free regions"), std::string::npos) << plan.message;
  EXPECT_EQ(plan.expansions, 0);  // decided by the component labels
  // Occupied ends are statuses too; ends outside the bounds are errors.
  EXPECT_EQ(gp.plan(field, Vec<2>(1.5, 3.0), w.goal).status, PlannerStatus::InvalidStart);
  EXPECT_EQ(gp.plan(field, w.start, Vec<2>(4.5, 2.0)).status, PlannerStatus::InvalidGoal);
  EXPECT_THROW(gp.plan(field, w.start, Vec<2>(9, 3)), InvalidArgument);
  EXPECT_THROW(gp.plan(field, Vec<2>(std::nan(""), 1), w.goal), InvalidArgument);
}

TEST(GlobalPlanner, AgreesWithBellmanFordOnASmallLattice) {
  World<2> w;
  w.bounds = {Vec<2>(0, 0), Vec<2>(3, 2)};
  w.discs.push_back({Vec<2>(1.4, 1.1), 0.45});
  w.boxes.push_back({Vec<2>(2.2, 0.6), Vec<2>(0.15, 0.5)});
  const GeometryField<2> field(w, 1.0 / 6.0, 0.1);  // soft: the occupancy term matters
  GlobalPlannerOptions o;
  o.cellSize = 0.1;
  o.occupancyWeight = 4.0;
  o.minObstacleSize = 10;  // no rays: one class, the plain shortest path
  GlobalPlanner<2> gp(o);
  // The lattice, rebuilt here from its definition.
  const int nx = 31, ny = 21;
  const double h = 0.1;
  std::vector<double> c(nx * ny);
  std::vector<char> valid(nx * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double p = field.occupancy(Vec<2>(h * i, h * j));
      c[j * nx + i] = static_cast<float>(p);
      valid[j * nx + i] = p < 0.5 && i > 0 && j > 0 && i < nx - 1 && j < ny - 1;
    }
  const auto at = [&](int i, int j) { return j * nx + i; };
  const int s = at(3, 10), g = at(27, 10);
  ASSERT_TRUE(valid[s] && valid[g]);
  // Bellman-Ford: relax every move until nothing changes.
  std::vector<double> d(nx * ny, std::numeric_limits<double>::infinity());
  d[s] = 0;
  for (bool changed = true; changed;) {
    changed = false;
    for (int j = 1; j < ny - 1; ++j)
      for (int i = 1; i < nx - 1; ++i) {
        const int u = at(i, j);
        if (!valid[u] || !std::isfinite(d[u])) continue;
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            if (!di && !dj) continue;
            const int v = at(i + di, j + dj);
            if (!valid[v]) continue;
            if (di && dj && (!valid[at(i + di, j)] || !valid[at(i, j + dj)])) continue;
            const double len = h * std::sqrt(double(di * di + dj * dj));
            const double cost = d[u] + len * (1 + 4.0 * 0.5 * (c[u] + c[v]));
            if (cost < d[v] - 1e-15) {
              d[v] = cost;
              changed = true;
            }
          }
      }
  }
  const GlobalPlan<2> plan = gp.plan(field, Vec<2>(h * 3, h * 10), Vec<2>(h * 27, h * 10));
  ASSERT_EQ(plan.status, PlannerStatus::ExactSolution) << plan.message;
  EXPECT_NEAR(plan.corridors.front().latticeCost, d[g], 1e-6);
  // Simplification never raises the cost.
  EXPECT_LE(plan.corridors.front().cost, plan.corridors.front().latticeCost + 1e-6);
}

TEST(GlobalPlanner, TheFootprintMustFitThroughAGap) {
  World<2> w;
  w.bounds = {Vec<2>(0, 0), Vec<2>(6, 4)};
  w.boxes.push_back({Vec<2>(3, 0.875), Vec<2>(0.2, 0.875)});  // y in [0, 1.75]
  w.boxes.push_back({Vec<2>(3, 3.125), Vec<2>(0.2, 0.875)});  // y in [2.25, 4]: a 0.5 m gap
  w.start = Vec<2>(1, 2);
  w.goal = Vec<2>(5, 2);
  const GeometryField<2> field(w, 0.05, 0.1);
  for (double radius : {0.0, 0.15, 0.35}) {
    GlobalPlannerOptions o;
    o.footprintRadius = radius;
    const GlobalPlan<2> plan = GlobalPlanner<2>(o).plan(field, w.start, w.goal);
    if (radius < 0.25) {
      ASSERT_EQ(plan.status, PlannerStatus::ExactSolution) << radius << " " << plan.message;
      EXPECT_TRUE(clearOf<2>(w, plan.corridors.front().path, radius - 0.05)) << radius;
    } else {
      EXPECT_EQ(plan.status, PlannerStatus::NoSolution) << radius;
    }
  }
  // Body points: a 0.6 m wide bar (three points) does not fit; a point does.
  std::vector<Vec<2>> bar = {Vec<2>(0, -0.3), Vec<2>(0, 0), Vec<2>(0, 0.3)};
  EXPECT_EQ(GlobalPlanner<2>({}, bar).plan(field, w.start, w.goal).status,
            PlannerStatus::NoSolution);
}

TEST(GlobalPlanner, ThreeDimensionsAlternativesPassThroughDifferentWindows) {
  // A wall across the whole box at x = 3 with two windows, at y = 1 and y = 3 (z = 2).
  World<3> w;
  w.bounds = {Vec<3>(0, 0, 0), Vec<3>(6, 4, 4)};
  w.boxes.push_back({Vec<3>(3, 2, 0.75), Vec<3>(0.1, 2, 0.75)});
  w.boxes.push_back({Vec<3>(3, 2, 3.25), Vec<3>(0.1, 2, 0.75)});
  w.boxes.push_back({Vec<3>(3, 0.25, 2), Vec<3>(0.1, 0.25, 0.5)});
  w.boxes.push_back({Vec<3>(3, 2, 2), Vec<3>(0.1, 0.5, 0.5)});
  w.boxes.push_back({Vec<3>(3, 3.75, 2), Vec<3>(0.1, 0.25, 0.5)});
  w.start = Vec<3>(1, 2.2, 2);
  w.goal = Vec<3>(5, 2.2, 2);
  const GeometryField<3> field(w, 0.05, 0.2);
  GlobalPlannerOptions o;
  o.corridors = 2;
  o.corridorSlack = 0.5;
  GlobalPlanner<3> gp(o);
  const GlobalPlan<3> plan = gp.plan(field, w.start, w.goal);
  ASSERT_EQ(plan.status, PlannerStatus::ExactSolution) << plan.message;
  ASSERT_EQ(plan.corridors.size(), 2u);
  std::vector<double> windows;
  for (const auto& c : plan.corridors) {
    EXPECT_TRUE(clearOf<3>(w, c.path));
    windows.push_back(coordinateWhereXIs<3>(c.path, 3.0, 1));
  }
  // The nearer window (y = 3, start and goal at y = 2.2) first, then the other one.
  EXPECT_GT(windows[0], 2.5);
  EXPECT_LT(windows[1], 1.5);
  // Sealed in 3D: close both windows.
  World<3> sealed = w;
  sealed.boxes.push_back({Vec<3>(3, 2, 2), Vec<3>(0.1, 2, 0.5)});
  const GeometryField<3> closed(sealed, 0.05, 0.2);
  EXPECT_EQ(GlobalPlanner<3>(o).plan(closed, w.start, w.goal).status, PlannerStatus::NoSolution);
}

TEST(GlobalPlanner, TheLatticeIsBuiltOncePerRevisionAndShared) {
  GlobalPlanner<2>::clearCache();
  const World<2> w = test::fixtureWorld();
  HilbertMap<2> map = test::fixtureMap();  // a copy: a new revision
  EXPECT_NE(map.revision(), test::fixtureMap().revision());
  GlobalPlanner<2> gp;
  const Vec<2> s(0.7, 3.5), g(5.3, 3.5);
  const GlobalPlan<2> first = gp.plan(map, s, g);
  ASSERT_EQ(first.status, PlannerStatus::ExactSolution) << first.message;
  EXPECT_GT(first.buildSeconds, 0.0);
  EXPECT_EQ(gp.plan(map, s, g).buildSeconds, 0.0);
  // Another planner with the same options and body points: the process-wide cache.
  GlobalPlanner<2> other;
  const GlobalPlan<2> shared = other.plan(map, s, g);
  EXPECT_EQ(shared.buildSeconds, 0.0);
  EXPECT_EQ(shared.corridors.front().path, first.corridors.front().path);
  EXPECT_GT(other.info().bytes, 0u);
  // Training changes the revision: the next query rebuilds.
  const std::uint64_t before = map.revision();
  LabelledPoints<2> wall;
  wall.points.resize(40, 2);
  wall.labels.resize(40);
  wall.scan = Eigen::VectorXi::Constant(40, -1);
  for (int i = 0; i < 40; ++i) {
    wall.points.row(i) << 2.0 + 0.05 * i, 3.5;
    wall.labels[i] = 1;
  }
  for (int e = 0; e < 20; ++e) map.partialFit(wall);
  EXPECT_NE(map.revision(), before);
  const GlobalPlan<2> after = gp.plan(map, s, g);
  EXPECT_GT(after.buildSeconds, 0.0);
  // refresh() over the changed region agrees with the rebuild.
  HilbertMap<2> again = test::fixtureMap();
  GlobalPlanner<2> incremental;
  incremental.build(again);
  for (int e = 0; e < 20; ++e) again.partialFit(wall);
  Box<2> changed;
  changed.lo = Vec<2>(2.0, 3.5).array() - 1.5;
  changed.hi = Vec<2>(4.0, 3.5).array() + 1.5;
  const LatticeInfo li = incremental.refresh(again, changed);
  EXPECT_EQ(li.revision, again.revision());
  const GlobalPlan<2> viaRefresh = incremental.plan(again, s, g);
  EXPECT_EQ(viaRefresh.buildSeconds, 0.0);
  ASSERT_EQ(viaRefresh.corridors.size(), after.corridors.size());
  EXPECT_NEAR(viaRefresh.corridors.front().length, after.corridors.front().length, 1e-6);
  EXPECT_EQ(li.validNodes, GlobalPlanner<2>().build(again).validNodes);
}

TEST(GlobalPlanner, AFootprintFieldIsSampledThroughItsBase) {
  // A FootprintField made per query (as the MRPT planner does) reuses one lattice of its base
  // map, and agrees with planning on the base with the same body points.
  GlobalPlanner<2>::clearCache();
  const World<2> w = test::twoCorridorWorld();
  const GeometryField<2> base(w, 0.05, 0.1);
  const std::vector<Vec<2>> body = discFootprint<2>(0.3, 12, true);
  GlobalPlannerOptions o;
  o.corridors = 2;
  o.corridorSlack = 0.5;
  GlobalPlanner<2> gp(o);
  const FootprintField<2> first(base, body);
  const GlobalPlan<2> a = gp.plan(first, w.start, w.goal);
  ASSERT_EQ(a.status, PlannerStatus::ExactSolution) << a.message;
  EXPECT_GT(a.buildSeconds, 0.0);
  const FootprintField<2> second(base, body);
  EXPECT_EQ(first.revision(), second.revision());
  EXPECT_NE(first.revision(), base.revision());
  const GlobalPlan<2> b = GlobalPlanner<2>(o).plan(second, w.start, w.goal);
  EXPECT_EQ(b.buildSeconds, 0.0);
  ASSERT_EQ(b.corridors.size(), a.corridors.size());
  EXPECT_EQ(b.corridors[0].path, a.corridors[0].path);
  // The same robot as body points on the base: the same corridors (validity by the max over
  // the body; the cost is the mean there, the max through the footprint field, so compare
  // the classes and keep the lengths close).
  const GlobalPlan<2> viaBody = GlobalPlanner<2>(o, body).plan(base, w.start, w.goal);
  ASSERT_EQ(viaBody.corridors.size(), a.corridors.size());
  for (std::size_t i = 0; i < a.corridors.size(); ++i) {
    EXPECT_EQ(viaBody.corridors[i].word, a.corridors[i].word);
    EXPECT_NEAR(viaBody.corridors[i].length, a.corridors[i].length, 0.5);
    EXPECT_TRUE(clearOf<2>(w, a.corridors[i].path, 0.25));
  }
}

TEST(GlobalPlanner, BadOptionsAreNamed) {
  GlobalPlannerOptions o;
  o.corridors = 0;
  EXPECT_THROW(o.validate(), InvalidArgument);
  o = {};
  o.validThreshold = 1.5;
  EXPECT_THROW(GlobalPlanner<2>{o}, InvalidArgument);
  o = {};
  o.cellSize = -1;
  try {
    o.validate();
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("cellSize"), std::string::npos);
  }
  EXPECT_THROW(GlobalPlanner<2>({}, std::vector<Vec<2>>{}), InvalidArgument);
}

TEST(GlobalPlanner, TheNodeCapIsAutomaticPerDimension) {
  // 0: 2^25 nodes in 2D, 2^22 in 3D (a 3D query's cost grows with the cube of 1 / cellSize).
  GlobalPlannerOptions o;
  EXPECT_EQ(o.maxNodes, 0);
  EXPECT_EQ(o.resolvedMaxNodes(2), std::int64_t(1) << 25);
  EXPECT_EQ(o.resolvedMaxNodes(3), std::int64_t(1) << 22);
  o.maxNodes = 1000;
  EXPECT_EQ(o.resolvedMaxNodes(3), 1000);
  o.maxNodes = 5;
  try {
    o.validate();
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("maxNodes"), std::string::npos) << e.what();
  }
  // A 3D lattice that half the resolution would make too big is coarsened to the 3D cap:
  // 40 x 16 x 4 m at h = 0.05 (half the field's 0.1 m) would be 801 x 321 x 81 = 20.8 M nodes.
  World<3> w;
  w.bounds = Box<3>{Vec<3>(0, 0, 0), Vec<3>(40, 16, 4)};
  const GeometryField<3> field(w, 0.05, 0.1);
  GlobalPlanner<3> gp{GlobalPlannerOptions{}};
  gp.build(field);
  EXPECT_LE(gp.info().nodes, std::int64_t(1) << 22);
  EXPECT_GT(gp.info().nodes, std::int64_t(1) << 21);
  EXPECT_GT(gp.info().cellSize, 0.05);
}

TEST(GlobalPlanner, OptionsRoundTripThroughTheirTextForm) {
  // The table is what the CLI, Python, the MRPT .ini and JSON see: every field, nested in
  // SfgmpOptions as globalStage.*, back to the same value.
  SfgmpOptions<2> o;
  o.init = Initialisation::Straight;
  o.threads = 3;
  o.globalStage.cellSize = 0.07;
  o.globalStage.corridors = 5;
  o.globalStage.maxNodes = 123456;
  o.globalStage.occupancyWeight = -1.0;
  SfgmpOptions<2> back;
  fieldsFromText(fieldsToText(o), back, "test");
  EXPECT_EQ(back.init, Initialisation::Straight);
  EXPECT_EQ(back.threads, 3);
  EXPECT_EQ(back.globalStage.cellSize, 0.07);
  EXPECT_EQ(back.globalStage.corridors, 5);
  EXPECT_EQ(back.globalStage.maxNodes, 123456);
  EXPECT_EQ(fieldsToText(back), fieldsToText(o));
  SfgmpOptions<2> bad;
  EXPECT_TRUE(setFieldText(bad, "globalStage.corridors", "0", "test"));
  try {
    bad.validate();
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("globalStage.corridors"), std::string::npos) << e.what();
  }
  // "given" and "warm" name results, not options.
  EXPECT_TRUE(setFieldText(bad = {}, "init", "warm", "test"));
  EXPECT_THROW(bad.validate(), InvalidArgument);
  EXPECT_THROW(initialisationFromString("given"), InvalidArgument);
}

}  // namespace
}  // namespace sfgmp
