/// \file test_navigation.cpp
/// \brief SfgmpNavigation: MRPT's reactive navigator on a simulated robot along SFGMP's
/// waypoints, in a fixture room with known geometry. It reaches a goal through a door without
/// collision; with the goal walled in it reports not reached; driven blind into a wall it
/// reports the collision; the collision figures agree with the footprint on the map.

#include "sfgmp/mrpt/navigation.hpp"
#include "../io/test_support.hpp"
#include "fixtures/worlds.hpp"
#include "sfgmp/world.hpp"

#include <gtest/gtest.h>
#include <mrpt/config/CConfigFile.h>
#include <mrpt/config/CConfigFileMemory.h>
#include <mrpt/system/os.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

using sfgmp::Vec;
using sfgmp::mrpt::NavigationOptions;
using sfgmp::mrpt::NavigationResult;
using sfgmp::mrpt::SfgmpNavigation;

namespace {

// A 10 m x 6 m room (10 cm walls) split at x = 5 by a wall with a 1.2 m door at y in [2.6, 3.8].
sfgmp::World<2> room() {
  sfgmp::World<2> w = sfgmp::test::walledRoom();
  w.boxes.push_back({Vec<2>(5, 1.325), Vec<2>(0.1, 1.275)});  // y in [0.05, 2.6]
  w.boxes.push_back({Vec<2>(5, 4.875), Vec<2>(0.1, 1.075)});  // y in [3.8, 5.95]
  w.start = Vec<2>(1.5, 3.0);
  w.goal = Vec<2>(8.5, 3.0);
  return w;
}

// The room with the goal walled in (a closed 1.6 m x 1.6 m box of walls around it).
sfgmp::World<2> walledGoal() {
  sfgmp::World<2> w = room();
  w.boxes.push_back({Vec<2>(8.5, 2.2), Vec<2>(0.8, 0.05)});
  w.boxes.push_back({Vec<2>(8.5, 3.8), Vec<2>(0.8, 0.05)});
  w.boxes.push_back({Vec<2>(7.7, 3.0), Vec<2>(0.05, 0.85)});
  w.boxes.push_back({Vec<2>(9.3, 3.0), Vec<2>(0.05, 0.85)});
  return w;
}

sfgmp::HilbertMap<2> fit(const sfgmp::World<2>& world) {
  sfgmp::WorldSamplingOptions so;
  so.seed = 11;
  so.occupiedPerMetre = 20;
  so.freeDensity = 40;
  sfgmp::HilbertMapOptions o;
  o.spacing = 0.1;
  o.gamma = 60;
  o.margin = 0.0;
  o.epochs = 5;
  return sfgmp::HilbertMap<2>::fit(sfgmp::sampleTrainingData(world, so), o);
}

const sfgmp::HilbertMap<2>& roomMap() {
  static const sfgmp::HilbertMap<2> m = fit(room());
  return m;
}

const sfgmp::HilbertMap<2>& walledMap() {
  static const sfgmp::HilbertMap<2> m = fit(walledGoal());
  return m;
}

mrpt::config::CConfigFileMemory config() {
  return mrpt::config::CConfigFileMemory(sfgmp::mrpt::defaultNavigationConfig());
}

mrpt::math::TPose2D pose(const Vec<2>& p, double phi = 0) { return {p.x(), p.y(), phi}; }

// The figures a run reports must be those of its own trajectory: the max occupancy under the
// footprint at every recorded pose is at most the reported maximum (which also covers the
// poses between steps), and collisions are counted exactly when that maximum reaches the
// threshold.
// With `before` (a run whose map changed at `switchTime`), the poses driven until then were
// measured on the earlier map and the later ones on nav's current map; the pose of the step
// at the switch (row i is at about i time steps) on the lower of the two.
void expectHonest(const SfgmpNavigation& nav, const NavigationResult& r,
                  const SfgmpNavigation* before = nullptr, double switchTime = 0) {
  double recomputed = 0;
  const double dt = nav.options().timeStep;
  for (Eigen::Index i = 0; i < r.trajectory.rows(); ++i) {
    const ::mrpt::math::TPose2D p{r.trajectory(i, 0), r.trajectory(i, 1), r.trajectory(i, 2)};
    double q = nav.footprintOccupancy(p);
    if (before) {
      const double t = static_cast<double>(i) * dt;
      if (t < switchTime - 0.5 * dt)
        q = before->footprintOccupancy(p);
      else if (t <= switchTime + 0.5 * dt)
        q = std::min(q, before->footprintOccupancy(p));
    }
    recomputed = std::max(recomputed, q);
  }
  EXPECT_LE(recomputed, r.maxOccupancy + 1e-12);
  EXPECT_EQ(r.collisions > 0, r.maxOccupancy >= nav.options().collisionThreshold)
      << r.collisions << " collisions, max occupancy " << r.maxOccupancy;
  double length = 0;
  for (Eigen::Index i = 1; i < r.trajectory.rows(); ++i)
    length += (r.trajectory.row(i).head<2>() - r.trajectory.row(i - 1).head<2>()).norm();
  EXPECT_NEAR(length, r.pathLength, 1e-9);
  // MRPT's simulator integrates in 0.5 ms firmware periods: its clock is within one per step.
  EXPECT_NEAR(r.simSeconds, (r.trajectory.rows() - 1) * nav.options().timeStep,
              5e-4 * r.trajectory.rows());
}

// The smallest signed distance from the driven positions to the true obstacles.
double clearance(const sfgmp::World<2>& w, const NavigationResult& r) {
  double c = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < r.trajectory.rows(); ++i)
    c = std::min(c, w.signedDistance(Vec<2>(r.trajectory(i, 0), r.trajectory(i, 1))));
  return c;
}

}  // namespace

TEST(SfgmpNavigation, FootprintIsTheNavigatorsRobotShape) {
  const auto cfg = config();
  const SfgmpNavigation nav(roomMap(), cfg);
  // reactive2d_config.ini's robot: the polygon x in [-0.2, 0.1], y in [-0.1, 0.1].
  const auto& body = nav.footprint();
  ASSERT_GT(body.size(), 4u);
  for (const auto& u : body) {
    EXPECT_GE(u.x(), -0.2 - 1e-6);
    EXPECT_LE(u.x(), 0.1 + 1e-6);
    EXPECT_LE(std::abs(u.y()), 0.1 + 1e-6);
  }
  // Against the wall x = 0.1 (inner face of the left wall): touching it is a collision, 0.5 m
  // away is not.
  EXPECT_GE(nav.footprintOccupancy({0.25, 3.0, 0.0}), 0.5);  // the back corner at x = 0.05
  EXPECT_LT(nav.footprintOccupancy({1.0, 3.0, 0.0}), 0.5);
  // The simulated laser sees the walls where they are, within the map's blur (a few times its
  // 0.1 m resolution at worst, near corners; mostly much less).
  const auto points = nav.simulateLaser({2.0, 3.0, 0.0});
  ASSERT_GT(points.size(), 200u);
  const sfgmp::World<2> w = room();
  std::vector<double> errors;
  for (const auto& p : points) {
    const Vec<2> x = Vec<2>(2.0, 3.0) + p;
    errors.push_back(std::abs(w.signedDistance(x)));
    EXPECT_LT(errors.back(), 0.3) << x.transpose();
  }
  std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
  EXPECT_LT(errors[errors.size() / 2], 0.1);
}

TEST(SfgmpNavigation, ReachesTheGoalThroughTheDoorWithoutCollision) {
  const auto cfg = config();
  SfgmpNavigation nav(roomMap(), cfg);
  const sfgmp::World<2> w = room();
  // A folder of this run's own: another test run on the machine writes the same file name.
  const sfgmp::test::TempDir tmp;
  const auto navlog = tmp.path() / "sfgmp_test_nav.reactivenavlog";
  const NavigationResult r = nav.run(pose(w.start), w.goal, navlog.string());
  EXPECT_TRUE(r.planFound);
  EXPECT_TRUE(r.reached) << r.outcome;
  EXPECT_EQ(r.outcome, "reached");
  EXPECT_EQ(r.collisions, 0);
  EXPECT_LT(r.maxOccupancy, 0.5);
  EXPECT_LE((Vec<2>(r.trajectory(r.trajectory.rows() - 1, 0),
                    r.trajectory(r.trajectory.rows() - 1, 1)) - w.goal).norm(),
            nav.options().goalTolerance);
  // The robot went through the door (the only way), clear of the true walls.
  EXPECT_GT(clearance(w, r), 0.05);
  EXPECT_GT(r.pathLength, (w.goal - w.start).norm() - 0.5);
  expectHonest(nav, r);
  // MRPT's navigation log was written (a non-empty MRPT archive).
  ASSERT_TRUE(std::filesystem::exists(navlog));
  EXPECT_GT(std::filesystem::file_size(navlog), 1000u);
  std::filesystem::remove(navlog);
  // Same inputs, same run.
  const NavigationResult again = nav.run(pose(w.start), w.goal);
  EXPECT_EQ(again.reached, r.reached);
  ASSERT_EQ(again.trajectory.rows(), r.trajectory.rows());
  EXPECT_EQ(again.trajectory, r.trajectory);
}

TEST(SfgmpNavigation, FacingAwayFromThePathTurnsOnTheSpotFirst) {
  // Started facing the wall behind it (the path leaves the other way), the robot first turns
  // on the spot until it faces the first waypoint, then drives to the goal without collision.
  const auto cfg = config();
  SfgmpNavigation nav(roomMap(), cfg);
  const sfgmp::World<2> w = room();
  const NavigationResult r = nav.run(pose(w.start, 3.14159265358979), w.goal);
  EXPECT_TRUE(r.reached) << r.outcome;
  EXPECT_EQ(r.collisions, 0);
  ASSERT_GT(r.turnSteps, 0);
  ASSERT_GT(r.trajectory.rows(), r.turnSteps);
  // During the turn the robot's position does not change; its heading ends within the turn
  // tolerance of the bearing of the path ahead (the goal lies straight ahead through the door).
  for (Eigen::Index i = 1; i <= r.turnSteps; ++i)
    EXPECT_LT((r.trajectory.row(i).head<2>() - r.trajectory.row(0).head<2>()).norm(), 1e-9) << i;
  const double heading = r.trajectory(r.turnSteps, 2);
  EXPECT_LT(std::abs(std::remainder(heading, 2 * 3.14159265358979)), 0.6);
  expectHonest(nav, r);
}

TEST(SfgmpNavigation, WalledInGoalIsReportedNotReached) {
  const auto cfg = config();
  NavigationOptions o;
  o.maxReplans = 2;
  o.timeout = 60;
  SfgmpNavigation nav(walledMap(), cfg, o);
  const sfgmp::World<2> w = walledGoal();
  const NavigationResult r = nav.run(pose(w.start), w.goal);
  EXPECT_FALSE(r.planFound);
  EXPECT_FALSE(r.reached);
  EXPECT_NE(r.outcome, "reached");
  const Vec<2> end(r.trajectory(r.trajectory.rows() - 1, 0),
                   r.trajectory(r.trajectory.rows() - 1, 1));
  EXPECT_GT((end - w.goal).norm(), 0.6);  // outside the walls around the goal
  expectHonest(nav, r);
}

TEST(SfgmpNavigation, ABlindRobotDrivenIntoAWallReportsTheCollision) {
  // A laser that never returns (the threshold above any occupancy) leaves the navigator blind;
  // with the goal walled in it drives straight at the walls, and (the simulator being
  // kinematic) through them. The run must say so.
  const auto cfg = config();
  NavigationOptions o;
  o.laserThreshold = 0.9999;
  o.maxReplans = 0;
  o.timeout = 30;
  SfgmpNavigation nav(walledMap(), cfg, o);
  const sfgmp::World<2> w = walledGoal();
  const NavigationResult r = nav.run(pose(Vec<2>(6.0, 3.0)), w.goal);
  EXPECT_FALSE(r.planFound);
  EXPECT_GE(r.collisions, 1);
  EXPECT_GE(r.maxOccupancy, 0.5);
  expectHonest(nav, r);
  // And it did touch the true walls: the footprint's centre came within its half-length of one.
  EXPECT_LT(clearance(w, r), 0.2);
}

TEST(SfgmpNavigation, ReplansWhenTheMapChanges) {
  // Two seconds in, an obstacle appears on the second half of the planned path: SFGMP replans
  // on the new map from the robot's pose and the robot still reaches the goal without touching
  // it.
  sfgmp::World<2> changed = room();
  changed.discs.push_back({Vec<2>(7.0, 2.7), 0.4});
  const sfgmp::HilbertMap<2> newMap = fit(changed);
  const auto cfg = config();
  SfgmpNavigation nav(roomMap(), cfg);
  const sfgmp::World<2> w = room();
  bool switched = false;
  double switchTime = 0;
  const NavigationResult r =
      nav.run(pose(w.start), w.goal, {}, [&](SfgmpNavigation& n, double t) {
        if (!switched && t >= 2.0) {
          n.setMap(newMap);
          switched = true;
          switchTime = t;
        }
      });
  ASSERT_TRUE(switched);
  EXPECT_TRUE(r.reached) << r.outcome;
  EXPECT_GE(r.replans, 1);
  EXPECT_GE(r.plans.size(), 2u);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_GT(clearance(changed, r), 0.05);  // clear of the new obstacle and the walls
  const SfgmpNavigation before(roomMap(), cfg);
  expectHonest(nav, r, &before, switchTime);
}

TEST(SfgmpNavigation, ShippedConfigurationIsMrptsReactive2dConfig) {
  // Every key of MRPT's own file (mrpt-common) holds the same value in ours, with PTG0 and PTG1
  // swapped and the reference distance (NAV_MAX_REF_DIST: ref_distance and the PTGs'
  // refDistance) 4 m instead of 10 m (see the notes in navigation.ini); ours only adds the
  // [CSfgmpPathPlanner] section.
  const auto ourKey = [](std::string k) {
    if (k.rfind("PTG0_", 0) == 0)
      k[3] = '1';
    else if (k.rfind("PTG1_", 0) == 0)
      k[3] = '0';
    return k;
  };
  const std::string mrptFile = mrpt::system::find_mrpt_shared_dir() +
                               "config_files/navigation-ptgs/reactive2d_config.ini";
  if (!std::filesystem::exists(mrptFile)) GTEST_SKIP() << "mrpt-common not installed";
  const mrpt::config::CConfigFile theirs(mrptFile);
  const auto ours = config();
  std::vector<std::string> sections, keys, ourSections;
  theirs.getAllSections(sections);
  ours.getAllSections(ourSections);
  ASSERT_GT(sections.size(), 5u);
  int compared = 0;
  for (const auto& s : sections) {
    theirs.getAllKeys(s, keys);
    for (const auto& k : keys) {
      const bool refDistance =
          k == "ref_distance" ||
          (k.rfind("PTG", 0) == 0 && k.find("_refDistance") != std::string::npos);
      if (refDistance) {
        EXPECT_EQ(theirs.read_double(s, k, 0), 10.0) << s << "/" << k;
        EXPECT_EQ(ours.read_double(s, ourKey(k), 0), 4.0) << s << "/" << k;
      } else {
        EXPECT_EQ(ours.read_string(s, ourKey(k), "<missing>"), theirs.read_string(s, k, ""))
            << s << "/" << k;
      }
      ++compared;
    }
  }
  EXPECT_GT(compared, 50);
  for (const auto& s : ourSections)
    EXPECT_TRUE(s == "CSfgmpPathPlanner" ||
                std::find(sections.begin(), sections.end(), s) != sections.end())
        << s;
}

TEST(SfgmpNavigation, BadInput) {
  const auto cfg = config();
  SfgmpNavigation nav(roomMap(), cfg);
  EXPECT_THROW(nav.run(pose(Vec<2>(-5, 3)), Vec<2>(8, 3)), sfgmp::InvalidArgument);
  EXPECT_THROW(nav.run(pose(Vec<2>(1, 3)), Vec<2>(NAN, 3)), sfgmp::InvalidArgument);
  NavigationOptions o;
  o.timeStep = 0;
  EXPECT_THROW(SfgmpNavigation(roomMap(), cfg, o), sfgmp::InvalidArgument);
}
