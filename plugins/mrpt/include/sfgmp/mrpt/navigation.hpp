#pragma once
/// \file navigation.hpp
/// \brief SFGMP inside MRPT's navigation stack, on a simulated robot: MRPT's reactive navigator
/// (mrpt::nav::CReactiveNavigationSystem with its PTGs, through CWaypointsNavigator) drives a
/// simulated differential-drive robot along CSfgmpPathPlanner's waypoints, sensing obstacles
/// with a 2D laser simulated on the occupancy map by ray casting (sfgmp::castRay); SFGMP
/// replans from the robot's pose, warm-started from the rest of the previous path, when the
/// robot stalls or the map changes. Collisions are measured, not assumed: the robot's own
/// footprint (the navigator's robot shape) against the map at every simulated step.

#include "sfgmp/mrpt/CSfgmpPathPlanner.h"
#include "sfgmp/mrpt/mrpt_namespace.hpp"
#include "sfgmp/occupancy_field.hpp"
#include "sfgmp/option_table.hpp"
#include "sfgmp/raycast.hpp"

#include <mrpt/config/CConfigFileBase.h>
#include <mrpt/config/CConfigFileMemory.h>
#include <mrpt/math/TPose2D.h>

#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace sfgmp::mrpt {

/// \brief The navigation configuration shipped with sfgmp: MRPT's reactive2d_config.ini
/// (mrpt-common, navigation-ptgs/) with the same sections and keys, plus a [CSfgmpPathPlanner]
/// section (CSfgmpPathPlanner::TOptions). Any file in MRPT's format may replace it.
std::string defaultNavigationConfig();

/// \brief What the simulation measures and when SFGMP replans (the navigator's own parameters
/// come from the MRPT configuration). Fields: OptionTable<mrpt::NavigationOptions> below.
struct NavigationOptions {
  double timeStep = 0.1;
  double timeout = 0.0;
  double goalTolerance = 0.35;
  double stallSeconds = 10.0;
  double stallDistance = 0.2;
  int maxReplans = 10;
  double collisionThreshold = 0.5;
  int laserBeams = 360;
  double laserAperture = 6.283185307179586;
  double laserRange = 10.0;
  double laserThreshold = 0.5;
  double laserHeight = 0.4;
  double turnTolerance = 0.17453292519943295;

  /// \brief Throws InvalidArgument naming the first option out of range.
  void validate() const;
};

}  // namespace sfgmp::mrpt

namespace sfgmp {

/// \brief The fields of mrpt::NavigationOptions.
template <>
struct OptionTable<mrpt::NavigationOptions> {
  static constexpr const char* name = "NavigationOptions";
  template <class V>
  static void visit(V&& v) {
    using O = mrpt::NavigationOptions;
    v(field("timeStep", &O::timeStep, "s", "simulated time per navigation step").positive());
    v(field("timeout", &O::timeout, "s",
            "simulated-time budget; 0: 60 s plus 5 s per metre of the first planned path")
          .nonNegative());
    v(field("goalTolerance", &O::goalTolerance, "m",
            "reached when the robot's centre is this close to the goal")
          .positive());
    v(field("stallSeconds", &O::stallSeconds, "s",
            "replan when the robot has come no closer than stallDistance to its current "
            "waypoint for this long")
          .positive());
    v(field("stallDistance", &O::stallDistance, "m", "progress that resets the stall clock")
          .positive());
    v(field("maxReplans", &O::maxReplans, "",
            "replans allowed before the run ends without the goal")
          .nonNegative());
    v(field("collisionThreshold", &O::collisionThreshold, "",
            "a point of the robot's footprint with occupancy at or above this is in collision")
          .inOpenRange(0, 1));
    v(field("laserBeams", &O::laserBeams, "", "simulated laser: beams, evenly over the aperture")
          .atLeast(2));
    v(field("laserAperture", &O::laserAperture, "rad",
            "simulated laser field of view (the default: a full turn; with 270 degrees the "
            "navigator sees nothing behind the robot, takes a waypoint there as reachable "
            "through unseen walls and backs into them with MRPT's backward PTG)")
          .inLeftOpenRange(0, 2 * 3.14159265358979323846));
    v(field("laserRange", &O::laserRange, "m", "simulated laser range").positive());
    v(field("laserThreshold", &O::laserThreshold, "",
            "a beam returns where occupancy first reaches this")
          .inOpenRange(0, 1));
    v(field("laserHeight", &O::laserHeight, "m",
            "z of the laser points (within the navigator's obstacle band)"));
    v(field("turnTolerance", &O::turnTolerance, "rad",
            "before following a collision-free plan (the first and every replan) the robot "
            "turns on the spot until it faces the plan's first waypoint within this (10 "
            "degrees); pi or more: no turn")
          .positive());
  }
};

}  // namespace sfgmp

namespace sfgmp::mrpt {

inline void NavigationOptions::validate() const { validateFields(*this); }

/// \brief How a run ended.
struct NavigationResult {
  bool reached = false;      ///< the robot's centre ended within goalTolerance of the goal
  int collisions = 0;        ///< times the footprint went from free into collision
  double maxOccupancy = 0;   ///< max occupancy under the footprint along the driven trajectory
  double simSeconds = 0;     ///< simulated time (s)
  double pathLength = 0;     ///< length driven (m)
  int replans = 0;           ///< SFGMP replans after the first plan
  bool planFound = false;    ///< the first plan was collision-free (else the goal is sent alone)
  int turnSteps = 0;         ///< simulated steps spent turning on the spot (in simSeconds)
  /// "reached"; "timeout" (the time budget ran out); with no replan left: "navigation_error"
  /// (the navigator gave up), "stopped" (it ended away from the goal), "stalled" (no progress
  /// for stallSeconds).
  std::string outcome;
  /// Driven poses (x, y in m, heading in rad), one row per step, the start first.
  PointSet<3> trajectory;
  /// SFGMP's dense path of every plan, in order (with a PathSource: the robot's position, then
  /// the waypoints)
  std::vector<PointSet<2>> plans;
  double planSeconds = 0;  ///< wall time spent in SFGMP (or the PathSource) (s)
};

/// \brief One simulated robot, its MRPT navigator and SFGMP, on an occupancy map.
///
/// Every run() builds a fresh simulator and navigator (PTGs included) from the configuration,
/// so runs are independent and, with MRPT's clock switched to simulated time for the run
/// (mrpt::Clock::Simulated, process-wide, restored afterwards), repeatable: same inputs, same
/// trajectory. The simulator is kinematic: a robot that collides drives on, and the run counts
/// the collision. MRPT 2.5.8 caches the PTGs' collision grids as ReacNavGrid_*.dat.gz in the
/// working directory, as its own applications do (later MRPT versions: in a scratch directory
/// of this object, removed with it).
class SfgmpNavigation {
 public:
  /// \brief Navigation on `map` (kept by reference: it must outlive this, or be replaced with
  /// setMap) configured by `config` (MRPT's navigation format, see defaultNavigationConfig).
  /// Throws InvalidArgument on bad options, std::exception from MRPT on a bad configuration.
  SfgmpNavigation(const OccupancyField<2>& map, const ::mrpt::config::CConfigFileBase& config,
                  const NavigationOptions& options = {});
  ~SfgmpNavigation();
  SfgmpNavigation(const SfgmpNavigation&) = delete;
  SfgmpNavigation& operator=(const SfgmpNavigation&) = delete;

  /// \brief Called after every simulated step with the simulated time (s); it may call setMap.
  using StepCallback = std::function<void(SfgmpNavigation&, double)>;

  /// \brief Drives from `start` (x, y in m, heading in rad) to `goal`. With `navlog` set, MRPT's
  /// navigation log of the run (for navlog-viewer) is written there (atomically).
  /// Throws InvalidArgument when start or goal is not finite or outside the map.
  NavigationResult run(const ::mrpt::math::TPose2D& start, const Vec<2>& goal,
                       const std::string& navlog = {}, const StepCallback& onStep = {});

  /// \brief Replaces the map the robot senses, collides with and plans on (from the next
  /// step; SFGMP replans then). `map` must outlive its use.
  void setMap(const OccupancyField<2>& map);

  /// \brief A global planner in place of SFGMP, e.g. a baseline: given the robot's pose and the
  /// goal it fills `path` with waypoints in PlannerSimple2D's convention (no origin, the goal
  /// last) and returns whether the path was found. It is called where SFGMP would be (the first
  /// plan, every replan); the rest of the run (turn, navigator, laser, measurement) is the same.
  using PathSource = std::function<bool(const ::mrpt::math::TPose2D& from, const Vec<2>& goal,
                                        std::deque<::mrpt::math::TPoint2D>& path)>;
  /// \brief Installs a PathSource (empty: SFGMP, the default).
  void setPathSource(PathSource source) { pathSource_ = std::move(source); }

  /// \brief The footprint collisions are measured with (robot frame, m): the navigator's robot
  /// shape, its boundary sampled at most half the map's resolution apart, and its centre.
  const std::vector<Vec<2>>& footprint() const { return footprint_; }
  /// \brief The planner: its options come from the configuration's [CSfgmpPathPlanner]
  /// section; without a robotRadius key there, the disc circumscribing the navigator's robot
  /// shape (PTG 0's) is planned for.
  const CSfgmpPathPlanner& planner() const { return planner_; }
  /// \brief The options.
  const NavigationOptions& options() const { return options_; }

  /// \brief The simulated laser's returns from `pose`, as points in the robot frame (m).
  std::vector<Vec<2>> simulateLaser(const ::mrpt::math::TPose2D& pose) const;
  /// \brief Max occupancy under the footprint at `pose`.
  double footprintOccupancy(const ::mrpt::math::TPose2D& pose) const;

 private:
  struct Impl;
  std::unique_ptr<::mrpt::config::CConfigFileMemory> config_;
  std::string scratchDir_;  // MRPT's PTG caches, removed with this object
  const OccupancyField<2>* map_;
  NavigationOptions options_;
  CSfgmpPathPlanner planner_;
  PathSource pathSource_;
  std::vector<Vec<2>> footprint_;
  PointSet<2> beamDirections_;  // unit vectors in the robot frame
};

}  // namespace sfgmp::mrpt
