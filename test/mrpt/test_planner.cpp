/// \file test_planner.cpp
/// \brief CSfgmpPathPlanner on a CHilbertMap of a world with known geometry: a collision-free
/// path from origin to target, and PlannerSimple2D's conventions checked against
/// mrpt::nav::PlannerSimple2D itself on a grid of the same world (path contents, robot radius,
/// the threshold's sense, notFound), waypoints for navigation.

#include "sfgmp/mrpt/CSfgmpPathPlanner.h"
#include "fixtures/worlds.hpp"
#include "sfgmp/world.hpp"

#include <gtest/gtest.h>
#include <mrpt/config/CConfigFileMemory.h>
#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/nav/planners/PlannerSimple2D.h>

#include <functional>
#include <sstream>

#include <cmath>
#include <deque>
#include <memory>

using sfgmp::Vec;
using sfgmp::mrpt::CHilbertMap;
using sfgmp::mrpt::CSfgmpPathPlanner;

namespace {

// A 10 m x 6 m world with a disc blocking the straight line from (1, 3) to (9, 3.2) (off its
// centre: a line through the very centre of an obstacle is the documented hard case).
struct Fixture {
  sfgmp::World<2> world;
  std::unique_ptr<CHilbertMap> map;

  Fixture() {
    world.bounds.lo = Vec<2>(0, 0);
    world.bounds.hi = Vec<2>(10, 6);
    world.discs.push_back({Vec<2>(5, 2.6), 0.8});  // blocks the line 0.5 m off its centre
    world.start = Vec<2>(1, 3);
    world.goal = Vec<2>(9, 3.2);
    sfgmp::WorldSamplingOptions so;
    so.seed = 3;
    const auto data = sfgmp::sampleTrainingData(world, so);
    sfgmp::HilbertMapOptions o;
    o.spacing = 0.2;
    o.gamma = 25;
    o.margin = 0.0;
    o.epochs = 5;
    map = std::make_unique<CHilbertMap>(sfgmp::HilbertMap<2>::fit(data, o));
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

mrpt::poses::CPose2D pose(const Vec<2>& p, double phi = 0) { return {p.x(), p.y(), phi}; }

// A Hilbert map of `world` (as the fixture's).
std::unique_ptr<CHilbertMap> fitMap(const sfgmp::World<2>& world) {
  sfgmp::WorldSamplingOptions so;
  so.seed = 3;
  so.occupiedPerMetre = 20;
  so.freeDensity = 40;  // enough free evidence for a 0.6 m gap to be learnt as free
  sfgmp::HilbertMapOptions o;
  o.spacing = 0.1;
  o.gamma = 60;
  o.margin = 0.0;
  o.epochs = 5;
  return std::make_unique<CHilbertMap>(
      sfgmp::HilbertMap<2>::fit(sfgmp::sampleTrainingData(world, so), o));
}

// MRPT's grid over `world`'s bounds (5 cm): each cell holds the probability of being FREE that
// `pFree` gives at its centre.
mrpt::maps::COccupancyGridMap2D grid(const sfgmp::World<2>& world,
                                     const std::function<float(const Vec<2>&)>& pFree) {
  mrpt::maps::COccupancyGridMap2D g(static_cast<float>(world.bounds.lo.x()),
                                    static_cast<float>(world.bounds.hi.x()),
                                    static_cast<float>(world.bounds.lo.y()),
                                    static_cast<float>(world.bounds.hi.y()), 0.05f);
  for (unsigned y = 0; y < g.getSizeY(); ++y)
    for (unsigned x = 0; x < g.getSizeX(); ++x)
      g.setCell(static_cast<int>(x), static_cast<int>(y),
                pFree(Vec<2>(g.idx2x(x), g.idx2y(y))));
  return g;
}

mrpt::maps::COccupancyGridMap2D grid(const sfgmp::World<2>& world) {
  return grid(world, [&](const Vec<2>& x) { return world.signedDistance(x) < 0 ? 0.0f : 1.0f; });
}

// Both planners' answers for one query.
struct Answers {
  std::deque<mrpt::math::TPoint2D> ours, theirs;
  bool oursNotFound = false, theirsNotFound = false;
  sfgmp::SfgmpResult<2> result;
};

Answers both(const sfgmp::OccupancyField<2>& field, const mrpt::maps::COccupancyGridMap2D& g,
             const Vec<2>& a, const Vec<2>& b, const CSfgmpPathPlanner& ours,
             const mrpt::nav::PlannerSimple2D& theirs, float maxLength = -1) {
  Answers r;
  ours.computePath(field, pose(a), pose(b), r.ours, r.oursNotFound, maxLength, &r.result);
  theirs.computePath(g, pose(a), pose(b), r.theirs, r.theirsNotFound, maxLength);
  return r;
}

// Smallest signed distance to the world's obstacles along the polyline origin, path...
double clearance(const sfgmp::World<2>& w, const Vec<2>& origin,
                 const std::deque<mrpt::math::TPoint2D>& path) {
  double c = w.signedDistance(origin);
  Vec<2> a = origin;
  for (const auto& q : path) {
    const Vec<2> b(q.x, q.y);
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.01)));
    for (int k = 1; k <= n; ++k)
      c = std::min(c, w.signedDistance(Vec<2>(a + (b - a) * (static_cast<double>(k) / n))));
    a = b;
  }
  return c;
}

using sfgmp::test::walledRoom;

}  // namespace

TEST(CSfgmpPathPlanner, FindsACollisionFreePathAroundTheObstacle) {
  const auto& f = fixture();
  // The fitted map sees the disc's boundary (its interior, never observed, stays near 0.5).
  ASSERT_GT(f.map->occupancy(5 - 0.8, 2.6), 0.5);
  ASSERT_GE(f.map->occupancy(5, 2.6), 0.5);
  CSfgmpPathPlanner planner;
  std::deque<mrpt::math::TPoint2D> path;
  bool notFound = true;
  sfgmp::SfgmpResult<2> result;
  planner.computePath(f.map->occupancyField(), pose(f.world.start), pose(f.world.goal), path,
                      notFound, -1, &result);
  ASSERT_FALSE(notFound) << sfgmp::toString(result.status);
  EXPECT_EQ(result.status, sfgmp::PlannerStatus::ExactSolution);
  ASSERT_GE(path.size(), 3u);
  // As PlannerSimple2D: the origin is not in the path, the target is, exactly.
  EXPECT_GT(std::hypot(path.front().x - f.world.start.x(), path.front().y - f.world.start.y()),
            planner.options.minStepInReturnedPath);
  EXPECT_EQ(path.back().x, f.world.goal.x());
  EXPECT_EQ(path.back().y, f.world.goal.y());
  // Every straight step of the returned path, from the origin on, is collision-free on the map
  // (p < 0.5, sampled every centimetre) and the robot's disc (0.35 m) clears the true disc
  // (up to the map's blur of about its resolution).
  EXPECT_GT(clearance(f.world, f.world.start, path), planner.options.robotRadius - 0.1);
  for (size_t i = 0; i < path.size(); ++i) {
    const Vec<2> a = i == 0 ? f.world.start : Vec<2>(path[i - 1].x, path[i - 1].y);
    const Vec<2> b(path[i].x, path[i].y);
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.01)));
    for (int k = 0; k <= n; ++k) {
      const Vec<2> x = a + (b - a) * (static_cast<double>(k) / n);
      ASSERT_LT(f.map->occupancy(x.x(), x.y()), 0.5) << "segment " << i;
      ASSERT_GT(f.world.signedDistance(x), 0.0) << "segment " << i;
    }
    // Points are at least minStepInReturnedPath apart except where a step would cut a corner.
    if (i + 1 < path.size()) {
      EXPECT_LE((b - a).norm(), 2 * planner.options.minStepInReturnedPath);
    }
  }
  // The CHilbertMap overload gives the same path (same seed).
  std::deque<mrpt::math::TPoint2D> again;
  bool notFound2 = true;
  planner.computePath(*f.map, pose(f.world.start), pose(f.world.goal), again, notFound2);
  ASSERT_FALSE(notFound2);
  ASSERT_EQ(again.size(), path.size());
  for (size_t i = 0; i < path.size(); ++i) EXPECT_EQ(again[i].x, path[i].x);
}

TEST(CSfgmpPathPlanner, WaypointsForTheNavigator) {
  const auto& f = fixture();
  CSfgmpPathPlanner planner;
  planner.options.waypointAllowedDistance = 0.3;
  std::deque<mrpt::math::TPoint2D> path;
  bool notFound = true;
  planner.computePath(*f.map, pose(f.world.start), pose(f.world.goal), path, notFound);
  ASSERT_FALSE(notFound);
  const auto seq = planner.toWaypointSequence(path, 0.5);
  ASSERT_EQ(seq.waypoints.size(), path.size());  // the path holds no origin
  for (size_t i = 0; i < seq.waypoints.size(); ++i) {
    EXPECT_EQ(seq.waypoints[i].target.x, path[i].x);
    EXPECT_EQ(seq.waypoints[i].target.y, path[i].y);
    EXPECT_EQ(seq.waypoints[i].allowed_distance, 0.3);
    EXPECT_EQ(seq.waypoints[i].allow_skip, i + 1 < seq.waypoints.size());
  }
  ASSERT_TRUE(seq.waypoints.back().target_heading.has_value());
  EXPECT_EQ(*seq.waypoints.back().target_heading, 0.5);
  EXPECT_FALSE(seq.waypoints.front().target_heading.has_value());
}

TEST(CSfgmpPathPlanner, NotFoundCasesFollowPlannerSimple2D) {
  const auto& f = fixture();
  CSfgmpPathPlanner planner;
  std::deque<mrpt::math::TPoint2D> path = {{1, 1}};
  bool notFound = false;
  // Longer than allowed: not found, empty path.
  planner.computePath(*f.map, pose(f.world.start), pose(f.world.goal), path, notFound, 3.0f);
  EXPECT_TRUE(notFound);
  EXPECT_TRUE(path.empty());
  // The target inside the obstacle.
  sfgmp::SfgmpResult<2> result;
  planner.computePath(f.map->occupancyField(), pose(f.world.start), pose(Vec<2>(5, 2.6)), path,
                      notFound, -1, &result);
  EXPECT_TRUE(notFound);
  EXPECT_TRUE(path.empty());
  EXPECT_EQ(result.status, sfgmp::PlannerStatus::InvalidGoal);
  // Outside the map: notFound, as PlannerSimple2D documents.
  path = {{1, 1}};
  notFound = false;
  planner.computePath(*f.map, pose(Vec<2>(-50, 0)), pose(f.world.goal), path, notFound);
  EXPECT_TRUE(notFound);
  EXPECT_TRUE(path.empty());
  planner.computePath(*f.map, pose(f.world.start), pose(Vec<2>(3, 60)), path, notFound);
  EXPECT_TRUE(notFound);
  // Misuse: NaN.
  EXPECT_THROW(planner.computePath(*f.map, pose(Vec<2>(std::nan(""), 1)), pose(f.world.goal),
                                   path, notFound),
               sfgmp::InvalidArgument);
}

TEST(CSfgmpPathPlanner, OptionsFromIni) {
  mrpt::config::CConfigFileMemory cfg(std::string(
      "[PLANNER]\nrobotRadius = 0.2\nrimPoints = 6\nmaxIterations = 50\nseed = 9\n"
      "useHeadings = true\nwaypointAllowSkip = false\n"));
  CSfgmpPathPlanner::TOptions o;
  o.loadFromConfigFile(cfg, "PLANNER");
  EXPECT_DOUBLE_EQ(o.robotRadius, 0.2);
  EXPECT_EQ(o.rimPoints, 6);
  EXPECT_EQ(o.maxIterations, 50);
  EXPECT_EQ(o.seed, 9u);
  EXPECT_TRUE(o.useHeadings);
  EXPECT_FALSE(o.waypointAllowSkip);
  CSfgmpPathPlanner planner(o);
  const auto so =
      planner.sfgmpOptions(mrpt::poses::CPose2D(0, 0, 0), mrpt::poses::CPose2D(3, 4, 1));
  EXPECT_EQ(so.bodyPoints.size(), 1u);  // the footprint is applied through the field
  EXPECT_EQ(planner.footprint(0.1).size(), 7u);  // six on the rim and the centre
  EXPECT_EQ(so.maxIterations, 50);
  ASSERT_TRUE(so.startHeading.has_value());
  EXPECT_NEAR(so.startHeading->x(), 5.0, 1e-12);  // |target - origin| = 5, heading 0
  ASSERT_TRUE(so.goalHeading.has_value());
  EXPECT_NEAR(so.goalHeading->y(), 5.0 * std::sin(1.0), 1e-12);

  mrpt::config::CConfigFileMemory saved;
  o.saveToConfigFile(saved, "P");
  CSfgmpPathPlanner::TOptions back;
  back.loadFromConfigFile(saved, "P");
  EXPECT_EQ(back.seed, 9u);
  EXPECT_DOUBLE_EQ(back.robotRadius, 0.2);

  mrpt::config::CConfigFileMemory bad(std::string("[P]\nstepSize = -1\n"));
  try {
    o.loadFromConfigFile(bad, "P");
    ADD_FAILURE() << "a negative step size was accepted";
  } catch (const sfgmp::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("stepSize"), std::string::npos) << e.what();
  }
  mrpt::config::CConfigFileMemory worse(std::string("[P]\nuseHeadings = maybe\n"));
  EXPECT_THROW(o.loadFromConfigFile(worse, "P"), sfgmp::InvalidArgument);
}

TEST(CSfgmpPathPlanner, InitialisationFromIni) {
  // SfgmpOptions::init is a key of the planner's section like every other SFGMP field: the
  // default is auto, it is read, saved, dumped, and the report-only names are refused.
  CSfgmpPathPlanner::TOptions o;
  EXPECT_EQ(o.init, sfgmp::Initialisation::Auto);
  mrpt::config::CConfigFileMemory cfg(std::string("[P]\ninit = global\n"));
  o.loadFromConfigFile(cfg, "P");
  EXPECT_EQ(o.init, sfgmp::Initialisation::Global);
  EXPECT_EQ(CSfgmpPathPlanner(o).sfgmpOptions(pose(Vec<2>(0, 0)), pose(Vec<2>(1, 0))).init,
            sfgmp::Initialisation::Global);
  mrpt::config::CConfigFileMemory saved;
  o.saveToConfigFile(saved, "S");
  EXPECT_EQ(saved.read_string("S", "init", ""), "global");
  std::ostringstream dump;
  o.dumpToTextStream(dump);
  EXPECT_NE(dump.str().find("init"), std::string::npos);
  for (const char* bad : {"warm", "given", "sideways"}) {
    mrpt::config::CConfigFileMemory b(std::string("[P]\ninit = ") + bad + "\n");
    try {
      CSfgmpPathPlanner::TOptions x;
      x.loadFromConfigFile(b, "P");
      ADD_FAILURE() << "init = " << bad << " was accepted";
    } catch (const sfgmp::InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find("init"), std::string::npos) << e.what();
    }
  }
}

namespace {

// The planner's result on the fixture's query (found, or the calling test fails).
sfgmp::SfgmpResult<2> fixturePlan(const CSfgmpPathPlanner& planner) {
  const auto& f = fixture();
  std::deque<mrpt::math::TPoint2D> path;
  bool notFound = true;
  sfgmp::SfgmpResult<2> r;
  planner.computePath(f.map->occupancyField(), pose(f.world.start), pose(f.world.goal), path,
                      notFound, -1, &r);
  EXPECT_FALSE(notFound) << sfgmp::toString(r.status);
  return r;
}

}  // namespace

TEST(CSfgmpPathPlanner, AutoInitialisationUsesTheGlobalStageWhenTheLineIsBlocked) {
  // The straight line crosses the disc: auto starts from the global stage's corridors. A
  // free line (both ends on the same side of the disc) is refined from the line itself.
  const auto& f = fixture();
  const CSfgmpPathPlanner planner;
  std::deque<mrpt::math::TPoint2D> path;
  bool notFound = true;
  sfgmp::SfgmpResult<2> r = fixturePlan(planner);
  EXPECT_EQ(r.init.requested, sfgmp::Initialisation::Auto);
  EXPECT_EQ(r.init.used, sfgmp::Initialisation::Global);
  EXPECT_GE(r.init.starts.size(), 1u);
  planner.computePath(f.map->occupancyField(), pose(Vec<2>(1, 5)), pose(Vec<2>(9, 5.2)), path,
                      notFound, -1, &r);
  ASSERT_FALSE(notFound);
  EXPECT_EQ(r.init.used, sfgmp::Initialisation::Straight);
}

TEST(CSfgmpPathPlanner, GlobalLatticeIsFinerForADiscRobot) {
  // The global stage rounds the disc's body points to lattice offsets (up to h / sqrt(2) outside
  // the disc): for a disc robot the lattice is a quarter of the field's resolution unless the
  // .ini sets globalStage.cellSize; a point robot keeps the core's default (0).
  CSfgmpPathPlanner planner;
  EXPECT_DOUBLE_EQ(planner.latticeSpacing(0.1), 0.025);
  planner.options.globalStage.cellSize = 0.07;
  EXPECT_DOUBLE_EQ(planner.latticeSpacing(0.1), 0.07);
  planner.options.globalStage.cellSize = 0;
  planner.options.robotRadius = 0;
  EXPECT_DOUBLE_EQ(planner.latticeSpacing(0.1), 0.0);
  // The lattice a disc robot's query used: with the goal walled in, the global stage says at
  // which resolution it found no path.
  sfgmp::World<2> w = walledRoom();
  w.boxes.push_back({Vec<2>(9, 2.0), Vec<2>(0.8, 0.05)});
  w.boxes.push_back({Vec<2>(9, 4.0), Vec<2>(0.8, 0.05)});
  w.boxes.push_back({Vec<2>(8.2, 3.0), Vec<2>(0.05, 1.05)});
  const auto map = fitMap(w);
  ASSERT_DOUBLE_EQ(map->occupancyField().resolution(), 0.1);
  const CSfgmpPathPlanner disc;
  std::deque<mrpt::math::TPoint2D> path;
  bool notFound = false;
  sfgmp::SfgmpResult<2> r;
  disc.computePath(map->occupancyField(), pose(w.start), pose(w.goal), path, notFound, -1, &r);
  EXPECT_TRUE(notFound);
  EXPECT_EQ(r.status, sfgmp::PlannerStatus::NoSolution);
  EXPECT_NE(r.init.message.find("(0.025 m)"), std::string::npos) << r.init.message;
}

TEST(CSfgmpPathPlanner, ReplanIsWarmStartedFromThePreviousResult) {
  const auto& f = fixture();
  const CSfgmpPathPlanner planner;
  std::deque<mrpt::math::TPoint2D> path;
  bool notFound = true;
  const sfgmp::SfgmpResult<2> first = fixturePlan(planner);
  ASSERT_GE(first.path.rows(), 2);
  // From a point a third of the way along the first path: the rest of it is the prior.
  const Eigen::Index k = first.path.rows() / 3;
  const Vec<2> along = first.path.row(k).transpose();
  std::deque<mrpt::math::TPoint2D> again;
  sfgmp::SfgmpResult<2> r;
  planner.replan(f.map->occupancyField(), pose(along), pose(f.world.goal), first, again, notFound,
                 &r);
  ASSERT_FALSE(notFound) << sfgmp::toString(r.status);
  EXPECT_EQ(r.init.requested, sfgmp::Initialisation::Warm);
  EXPECT_EQ(r.init.used, sfgmp::Initialisation::Warm);  // the rest of the path is still free
  EXPECT_EQ(again.back().x, f.world.goal.x());
  EXPECT_GT(clearance(f.world, along, again), planner.options.robotRadius - 0.1);
  // The replanned path keeps to the side of the disc the first one took.
  const auto side = [&](const sfgmp::PointSet<2>& p) {
    double m = 0;
    for (Eigen::Index i = 0; i < p.rows(); ++i)
      if (std::abs(p(i, 0) - 5.0) < 0.5) m += p(i, 1) - 2.6;
    return m > 0;
  };
  EXPECT_EQ(side(r.path), side(first.path));
  // No previous path: misuse.
  EXPECT_THROW(planner.replan(f.map->occupancyField(), pose(along), pose(f.world.goal),
                              sfgmp::SfgmpResult<2>{}, again, notFound),
               sfgmp::InvalidArgument);
}

TEST(CSfgmpPathPlanner, ReplanAroundANewObstacleGoesThroughTheGlobalStage) {
  // The map changes under the previous path (a second disc on it): the rest of that path is
  // blocked, so the global stage's corridors are refined beside it and the new path clears both
  // discs.
  const auto& f = fixture();
  const CSfgmpPathPlanner planner;
  std::deque<mrpt::math::TPoint2D> path;
  bool notFound = true;
  const sfgmp::SfgmpResult<2> first = fixturePlan(planner);
  ASSERT_GE(first.path.rows(), 2);
  // The first path's point nearest x = 7 gets a disc of 0.5 m on it.
  Eigen::Index k = 0;
  (first.path.col(0).array() - 7.0).abs().minCoeff(&k);
  sfgmp::World<2> changed = f.world;
  changed.discs.push_back({Vec<2>(first.path.row(k).transpose()), 0.5});
  const auto map = fitMap(changed);
  const Vec<2> from = first.path.row(first.path.rows() / 5).transpose();
  sfgmp::SfgmpResult<2> r;
  planner.replan(map->occupancyField(), pose(from), pose(f.world.goal), first, path, notFound,
                 &r);
  ASSERT_FALSE(notFound) << sfgmp::toString(r.status) << " " << r.init.message;
  EXPECT_EQ(r.init.requested, sfgmp::Initialisation::Warm);
  // The blocked rest first, then the corridors (either may win: the best refinement is kept).
  EXPECT_GE(r.init.starts.size(), 2u);
  EXPECT_GE(r.init.starts.front().startMaxOccupancy, 0.5);
  EXPECT_GT(clearance(changed, from, path), planner.options.robotRadius - 0.1);
}

// ---------- PlannerSimple2D's conventions, against PlannerSimple2D on a grid ----------

TEST(CSfgmpPathPlannerConventions, DefaultsAreThoseOfPlannerSimple2D) {
  const CSfgmpPathPlanner ours;
  const mrpt::nav::PlannerSimple2D theirs;
  EXPECT_FLOAT_EQ(static_cast<float>(ours.options.robotRadius), theirs.robotRadius);
  EXPECT_FLOAT_EQ(static_cast<float>(ours.options.occupancyThreshold), theirs.occupancyThreshold);
  EXPECT_FLOAT_EQ(static_cast<float>(ours.options.minStepInReturnedPath),
                  theirs.minStepInReturnedPath);
  // The radius is a footprint: the disc's rim at most half the resolution apart, and the centre.
  const auto body = ours.footprint(0.1);
  ASSERT_GE(body.size(), 2u);
  EXPECT_EQ(body[0], Vec<2>::Zero());
  for (size_t i = 1; i < body.size(); ++i) {
    EXPECT_NEAR(body[i].norm(), 0.35, 1e-12);
    EXPECT_LE((body[i] - body[i + 1 < body.size() ? i + 1 : 1]).norm(), 0.05 + 1e-12);
  }
}

TEST(CSfgmpPathPlannerConventions, PathContentsAsPlannerSimple2D) {
  sfgmp::World<2> w = walledRoom();
  w.discs.push_back({Vec<2>(5, 2.3), 0.8});  // the robot disc on the straight line hits it
  const auto map = fitMap(w);
  const auto g = grid(w);
  const CSfgmpPathPlanner ours;
  const mrpt::nav::PlannerSimple2D theirs;
  const Answers r = both(map->occupancyField(), g, w.start, w.goal, ours, theirs);
  ASSERT_FALSE(r.theirsNotFound);
  ASSERT_FALSE(r.oursNotFound) << sfgmp::toString(r.result.status) << " max p "
                               << r.result.metrics.maxOccupancy;
  for (const auto* path : {&r.ours, &r.theirs}) {
    ASSERT_GE(path->size(), 2u);
    // No origin: the first point is more than minStep from it.
    EXPECT_GT(std::hypot(path->front().x - w.start.x(), path->front().y - w.start.y()),
              ours.options.minStepInReturnedPath);
    // The target itself is last.
    EXPECT_EQ(path->back().x, w.goal.x());
    EXPECT_EQ(path->back().y, w.goal.y());
    // The robot's disc clears the obstacles (both maps blur the geometry by about 0.1 m).
    EXPECT_GT(clearance(w, w.start, *path), ours.options.robotRadius - 0.1);
  }
  // A target within minStep of the origin: the path is just the target.
  const Vec<2> near = w.start + Vec<2>(0.1, 0.1);
  const Answers s = both(map->occupancyField(), g, w.start, near, ours, theirs);
  ASSERT_FALSE(s.oursNotFound);
  ASSERT_FALSE(s.theirsNotFound);
  ASSERT_EQ(s.ours.size(), 1u);
  ASSERT_EQ(s.theirs.size(), 1u);
  EXPECT_EQ(s.ours.front().x, near.x());
  EXPECT_EQ(s.theirs.front().x, near.x());
}

TEST(CSfgmpPathPlannerConventions, RobotRadiusIsAFootprintAsInPlannerSimple2D) {
  // A wall across the room with a 0.6 m gap on the start-goal line: a 0.35 m disc cannot pass
  // (for either planner), a 0.1 m one can.
  sfgmp::World<2> w = walledRoom();
  w.boxes.push_back({Vec<2>(5, 1.375), Vec<2>(0.1, 1.325)});  // y in [0.05, 2.7]
  w.boxes.push_back({Vec<2>(5, 4.625), Vec<2>(0.1, 1.325)});  // y in [3.3, 5.95]
  const auto map = fitMap(w);
  const auto g = grid(w);
  CSfgmpPathPlanner ours;
  mrpt::nav::PlannerSimple2D theirs;
  Answers r = both(map->occupancyField(), g, w.start, w.goal, ours, theirs);
  EXPECT_TRUE(r.theirsNotFound);
  EXPECT_TRUE(r.oursNotFound) << sfgmp::toString(r.result.status);
  EXPECT_TRUE(r.ours.empty());
  // The point-robot path through the gap exists: the footprint, not the map, blocks it.
  ours.options.robotRadius = 0.1;
  theirs.robotRadius = 0.1f;
  r = both(map->occupancyField(), g, w.start, w.goal, ours, theirs);
  EXPECT_FALSE(r.theirsNotFound);
  ASSERT_FALSE(r.oursNotFound) << sfgmp::toString(r.result.status) << " max p "
                               << r.result.metrics.maxOccupancy;
  EXPECT_GT(clearance(w, w.start, r.ours), 0.0);
  EXPECT_GT(clearance(w, w.start, r.theirs), 0.0);
}

namespace {

// p = 0.4 in a smooth band 4.5 < x < 5.5 across the room (and 0 elsewhere): free at
// occupancyThreshold 0.5 (P(free) 0.6 > 0.5), an obstacle at 0.7 (0.6 <= 0.7).
class BandField final : public sfgmp::OccupancyField<2> {
 public:
  double occupancy(const Vec<2>& x) const override {
    const auto s = [](double z) { return 1.0 / (1.0 + std::exp(-z)); };
    return 0.4 * s(40 * (x.x() - 4.5)) * s(40 * (5.5 - x.x()));
  }
  double occupancy(const Vec<2>& x, Vec<2>& g) const override {
    const double h = 1e-6;
    g.x() = (occupancy(Vec<2>(x.x() + h, x.y())) - occupancy(Vec<2>(x.x() - h, x.y()))) / (2 * h);
    g.y() = 0;
    return occupancy(x);
  }
  sfgmp::Box<2> bounds() const override { return {Vec<2>(0, 0), Vec<2>(10, 6)}; }
  double resolution() const override { return 0.1; }
};

}  // namespace

TEST(CSfgmpPathPlannerConventions, ThresholdReadAsPlannerSimple2DReadsIt) {
  const BandField field;
  sfgmp::World<2> w;
  w.bounds = field.bounds();
  const auto g = grid(w, [&](const Vec<2>& x) {
    return static_cast<float>(1.0 - field.occupancy(x));  // the grid holds P(free)
  });
  CSfgmpPathPlanner ours;
  mrpt::nav::PlannerSimple2D theirs;
  const Vec<2> a(1, 3), b(9, 3);
  Answers r = both(field, g, a, b, ours, theirs);
  EXPECT_FALSE(r.theirsNotFound);
  EXPECT_FALSE(r.oursNotFound) << sfgmp::toString(r.result.status);
  ours.options.occupancyThreshold = 0.7;
  theirs.occupancyThreshold = 0.7f;
  r = both(field, g, a, b, ours, theirs);
  EXPECT_TRUE(r.theirsNotFound);
  EXPECT_TRUE(r.oursNotFound) << sfgmp::toString(r.result.status);
  EXPECT_TRUE(r.ours.empty());
}

TEST(CSfgmpPathPlannerConventions, NotFoundAsPlannerSimple2D) {
  // The goal walled in by a closed box of walls.
  sfgmp::World<2> w = walledRoom();
  w.boxes.push_back({Vec<2>(9, 2.0), Vec<2>(0.8, 0.05)});
  w.boxes.push_back({Vec<2>(9, 4.0), Vec<2>(0.8, 0.05)});
  w.boxes.push_back({Vec<2>(8.2, 3.0), Vec<2>(0.05, 1.05)});
  const auto map = fitMap(w);
  const auto g = grid(w);
  const CSfgmpPathPlanner ours;
  const mrpt::nav::PlannerSimple2D theirs;
  Answers r = both(map->occupancyField(), g, w.start, w.goal, ours, theirs);
  EXPECT_TRUE(r.theirsNotFound);
  EXPECT_TRUE(r.oursNotFound) << sfgmp::toString(r.result.status);
  EXPECT_TRUE(r.ours.empty());
  // Reachable, but longer than maxSearchPathLength: not found, empty, for both.
  const Vec<2> reachable(7, 1);
  r = both(map->occupancyField(), g, w.start, reachable, ours, theirs, 3.0f);
  EXPECT_TRUE(r.theirsNotFound);
  EXPECT_TRUE(r.oursNotFound);
  EXPECT_TRUE(r.ours.empty());
  EXPECT_TRUE(r.theirs.empty());
  // The origin outside the map: not found, no exception, for both.
  r = both(map->occupancyField(), g, Vec<2>(-3, 3), w.goal, ours, theirs);
  EXPECT_TRUE(r.theirsNotFound);
  EXPECT_TRUE(r.oursNotFound);
}
