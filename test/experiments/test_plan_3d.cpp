/// \file test_plan_3d.cpp
/// \brief Planning in 3D on a Hilbert map, as `sfgmp plan --radius` does it: a ball robot goes
/// around a box standing in a room (known geometry: the exact distance to the box), with SFGMP
/// from its coarse RRT-Connect prior and with RRT*, both on the largest occupancy under the ball.

#include "fixtures/worlds.hpp"
#include "sfgmp/experiments/planners.hpp"
#include "sfgmp/footprint_field.hpp"
#include "sfgmp/path_metrics.hpp"

#include <gtest/gtest.h>

namespace sfgmp {
namespace {

class Plan3D : public ::testing::TestWithParam<std::string> {};

TEST_P(Plan3D, BallRobotGoesAroundTheBoxInTheRoom) {
  const World<3> room = test::fixtureRoom3();
  const HilbertMap<3>& map = test::fixtureRoomMap3();
  const double radius = 0.25;
  // The map knows the box: occupied at its centre, free at start and goal.
  EXPECT_GT(map.occupancy(room.boxes[0].centre), 0.9);
  EXPECT_LT(map.occupancy(room.start), 0.2);
  EXPECT_LT(map.occupancy(room.goal), 0.2);
  // The straight line runs through the box.
  EXPECT_LT(room.signedDistance(0.5 * (room.start + room.goal)), -0.2);

  const FootprintField<3> robot(map, discBody<3>(radius, map.resolution()));
  experiments::PlannerOptions<3> o;
  o.sfgmp.seed = 3;
  o.sfgmp.init = Initialisation::Coarse;
  o.coarse.seed = o.ompl.seed = 3;
  // RRT* ends on an iteration cap, not on the clock, so the test sees the same path on any
  // machine and under the sanitizers (with 0.5 s of wall clock an ASan build got a third of the
  // samples, and a path 2.4 times the line). The time budget is only a safety cap.
  o.ompl.maxIterations = 500;
  o.ompl.timeBudget = 60.0;
  const auto outcome = experiments::plan<3>(experiments::plannerFromName(GetParam()), robot,
                                            room.start, room.goal, o);
  const PlannerResult<3>& r = outcome.result;
  ASSERT_GE(r.path.rows(), 2);
  const PathMetrics m = evaluatePath<3>(robot, r.path, room.start, room.goal, {},
                                        room.signedDistanceFunction());
  EXPECT_TRUE(m.success) << toString(r.status) << ", max occupancy " << m.maxOccupancy;
  EXPECT_LT(m.maxOccupancy, 0.5);
  // The ball stays outside the box: its centre keeps (nearly) a radius from the box surface
  // all along the path (the map's 0.5 contour lies within a few cm of the surface).
  EXPECT_GT(m.minClearance, radius - 0.1);
  // ... and the path does go around, not through: longer than the line, far shorter than a
  // detour around the room.
  const double line = (room.goal - room.start).norm();
  EXPECT_GT(m.length, line + 0.1);
  EXPECT_LT(m.length, 2.0 * line);
}

INSTANTIATE_TEST_SUITE_P(SfgmpAndRrtStar, Plan3D, ::testing::Values("sfgmp", "rrtstar"),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace sfgmp
