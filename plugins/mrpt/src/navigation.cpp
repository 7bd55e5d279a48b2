/// \file navigation.cpp
/// \brief MRPT's reactive navigator on a simulated differential-drive robot, SFGMP's waypoints,
/// a ray-cast laser and an honest collision count.

#include "sfgmp/mrpt/navigation.hpp"

#include "sfgmp/footprint_field.hpp"

#include <mrpt/config/CConfigFileMemory.h>
#include <mrpt/core/Clock.h>
#include <mrpt/kinematics/CVehicleSimul_DiffDriven.h>
#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/nav/reactive/CReactiveNavigationSystem.h>
#include <mrpt/nav/reactive/CRobot2NavInterfaceForSimulator.h>
#include <mrpt/nav/tpspace/CParameterizedTrajectoryGenerator.h>
#include <mrpt/system/filesystem.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <stdlib.h>  // mkdtemp
#include <deque>
#include <filesystem>
#include <limits>
#include <string>

namespace sfgmp::mrpt {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The robot as MRPT's simulator interface, its obstacles sensed by the ray-cast laser.
class SimulatedRobot final : public ::mrpt::nav::CRobot2NavInterfaceForSimulator_DiffDriven {
 public:
  SimulatedRobot(::mrpt::kinematics::CVehicleSimul_DiffDriven& sim, const SfgmpNavigation& nav,
                 double laserHeight)
      : CRobot2NavInterfaceForSimulator_DiffDriven(sim), sim_(sim), nav_(nav),
        height_(static_cast<float>(laserHeight)) {
    setMinLoggingLevel(::mrpt::system::LVL_ERROR);
  }

  bool senseObstacles(::mrpt::maps::CSimplePointsMap& obstacles,
                      ::mrpt::system::TTimeStamp& timestamp) override {
    obstacles.clear();
    timestamp = ::mrpt::system::now();
    for (const Vec<2>& p : nav_.simulateLaser(sim_.getCurrentGTPose()))
      obstacles.insertPoint(static_cast<float>(p.x()), static_cast<float>(p.y()), height_);
    return true;
  }
  // The navigator's events are read from its state; they need not print.
  void sendNavigationStartEvent() override {}
  void sendNavigationEndEvent() override {}
  void sendWaypointReachedEvent(int, bool) override {}
  void sendNewWaypointTargetEvent(int) override {}
  void sendNavigationEndDueToErrorEvent() override {}
  void sendWaySeemsBlockedEvent() override {}
  void sendApparentCollisionEvent() override {}
  void sendCannotGetCloserToBlockedTargetEvent() override {}

 private:
  ::mrpt::kinematics::CVehicleSimul_DiffDriven& sim_;
  const SfgmpNavigation& nav_;
  float height_;
};

// The footprint of the navigator's robot shape (PTG 0's polygon or circle), as body points
// at most `spacing` apart on its boundary plus the centre.
std::vector<Vec<2>> robotFootprint(const ::mrpt::nav::CParameterizedTrajectoryGenerator& ptg,
                                   double spacing) {
  if (const auto* poly = dynamic_cast<const ::mrpt::nav::CPTG_RobotShape_Polygonal*>(&ptg)) {
    const auto& shape = poly->getRobotShape();
    if (shape.size() >= 3) {
      PointSet<2> v(static_cast<Eigen::Index>(shape.size()), 2);
      for (size_t i = 0; i < shape.size(); ++i)
        v.row(static_cast<Eigen::Index>(i)) << shape[i].x, shape[i].y;
      return polygonFootprint(v, spacing, true);
    }
  }
  const double r = ptg.getMaxRobotRadius();
  if (!(r > 0)) throw InvalidArgument("navigation: the navigator's robot shape is empty");
  return discBody<2>(r, spacing);
}

Vec<2> position(const ::mrpt::math::TPose2D& p) { return {p.x, p.y}; }

// MRPT's clock follows the simulation during a run, so that the navigator's timestamps (pose,
// obstacles, its delay statistics) are simulated time: the run does not depend on how fast the
// machine is. The clock is process-wide in MRPT; the previous source is restored at the end.
class SimulatedClock {
 public:
  SimulatedClock() : previous_(::mrpt::Clock::getActiveClock()) {
    set(0.0);
    ::mrpt::Clock::setActiveClock(::mrpt::Clock::Simulated);
  }
  ~SimulatedClock() { ::mrpt::Clock::setActiveClock(previous_); }
  SimulatedClock(const SimulatedClock&) = delete;
  SimulatedClock& operator=(const SimulatedClock&) = delete;
  /// Simulated seconds since the start of the run.
  static void set(double t) {
    ::mrpt::Clock::setSimulatedTime(::mrpt::Clock::fromDouble(kEpoch + t));
  }

 private:
  static constexpr double kEpoch = 1.0e9;  // any fixed instant (s since 1970)
  ::mrpt::Clock::Source previous_;
};

// A copy of every section and key of `config`.
::mrpt::config::CConfigFileMemory copyConfig(const ::mrpt::config::CConfigFileBase& config) {
  ::mrpt::config::CConfigFileMemory out;
  std::vector<std::string> sections, keys;
  config.getAllSections(sections);
  for (const auto& s : sections) {
    config.getAllKeys(s, keys);
    for (const auto& k : keys) out.write(s, k, config.read_string(s, k, ""));
  }
  return out;
}

// Points of `dense` more than `step` apart from the previous kept one (the first from the
// first row), then `goal`.
std::deque<::mrpt::math::TPoint2D> waypointsAlong(const PointSet<2>& dense, const Vec<2>& goal,
                                                  double step) {
  const PointSet<2> fine = densify<2>(dense, 0.5 * step);
  std::deque<::mrpt::math::TPoint2D> out;
  Vec<2> last = fine.row(0).transpose();
  for (Eigen::Index i = 1; i + 1 < fine.rows(); ++i) {
    const Vec<2> p = fine.row(i).transpose();
    if ((p - last).norm() <= step) continue;
    out.emplace_back(p.x(), p.y());
    last = p;
  }
  out.emplace_back(goal.x(), goal.y());
  return out;
}

}  // namespace

// The simulated robot and its navigator, made afresh for every run so that a run does not
// depend on the ones before it (the navigator keeps hysteresis, obstacle keyframes, ...).
struct SfgmpNavigation::Impl {
  ::mrpt::kinematics::CVehicleSimul_DiffDriven sim;
  SimulatedRobot robot;
  ::mrpt::nav::CReactiveNavigationSystem nav;

  Impl(const SfgmpNavigation& owner, const ::mrpt::config::CConfigFileBase& config,
       double laserHeight, const std::string& scratchDir)
      : robot(sim, owner, laserHeight), nav(robot, false, false) {
    nav.setMinLoggingLevel(::mrpt::system::LVL_ERROR);
    nav.enableTimeLog(false);
    nav.loadConfigFile(config);
    nav.setLogFileDirectory(scratchDir);  // no navlog unless run() asks for one
    nav.initialize();
  }
  ~Impl() {
    // MRPT dumps its timing tables to stdout on destruction unless they are cleared quietly
    // (as MRPT's own navigation tests do).
    const_cast<::mrpt::system::CTimeLogger&>(nav.getTimeLogger()).clear(true);
    const_cast<::mrpt::system::CTimeLogger&>(nav.getDelaysTimeLogger()).clear(true);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
};

SfgmpNavigation::SfgmpNavigation(const OccupancyField<2>& map,
                                 const ::mrpt::config::CConfigFileBase& config,
                                 const NavigationOptions& options)
    : map_(&map), options_(options) {
  options_.validate();
  CSfgmpPathPlanner::TOptions po;
  po.loadFromConfigFile(config, "CSfgmpPathPlanner");
  planner_ = CSfgmpPathPlanner(po);
  // The final waypoint is reached where the run counts the goal as reached.
  planner_.options.waypointAllowedDistance =
      std::min(planner_.options.waypointAllowedDistance, options_.goalTolerance);

  config_ = std::make_unique<::mrpt::config::CConfigFileMemory>(copyConfig(config));
  // A navigator built now checks the configuration up front and gives the robot's shape.
  char scratch[] = "/tmp/sfgmp-navigation-XXXXXX";
  if (::mkdtemp(scratch) == nullptr)
    throw std::runtime_error("navigation: cannot create a scratch directory under /tmp");
  scratchDir_ = scratch;
  // MRPT caches the PTGs' collision grids (ReacNavGrid_*.dat.gz): MRPT 2.5.8 in the working
  // directory, later versions in [CAbstractPTGBasedReactive] ptg_cache_files_directory ("." by
  // default), which is pointed at the scratch directory unless the configuration names one.
  if (!config.keyExists("CAbstractPTGBasedReactive", "ptg_cache_files_directory"))
    config_->write("CAbstractPTGBasedReactive", "ptg_cache_files_directory", scratchDir_);
  try {
    const Impl probe(*this, *config_, options_.laserHeight, scratchDir_);
    if (probe.nav.getPTG_count() == 0)
      throw InvalidArgument("navigation: the configuration defines no PTG");
    footprint_ = robotFootprint(*probe.nav.getPTG(0), 0.5 * map.resolution());
    // SFGMP plans for the robot being driven: unless the configuration sets robotRadius, the disc
    // is the one circumscribing the navigator's robot shape.
    if (!config.keyExists("CSfgmpPathPlanner", "robotRadius"))
      planner_.options.robotRadius = probe.nav.getPTG(0)->getMaxRobotRadius();
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove_all(scratchDir_, ignored);
    throw;
  }

  const int n = options_.laserBeams;
  beamDirections_.resize(n, 2);
  for (int i = 0; i < n; ++i) {
    // A full turn has no ends: n beams 2 pi / n apart; otherwise both ends of the aperture.
    const bool full = options_.laserAperture >= 2 * kPi - 1e-9;
    const double a =
        -0.5 * options_.laserAperture + options_.laserAperture * i / (full ? n : n - 1);
    beamDirections_.row(i) << std::cos(a), std::sin(a);
  }
}

SfgmpNavigation::~SfgmpNavigation() {
  std::error_code ignored;
  if (!scratchDir_.empty()) std::filesystem::remove_all(scratchDir_, ignored);
}

void SfgmpNavigation::setMap(const OccupancyField<2>& map) { map_ = &map; }

std::vector<Vec<2>> SfgmpNavigation::simulateLaser(const ::mrpt::math::TPose2D& pose) const {
  const double c = std::cos(pose.phi), s = std::sin(pose.phi);
  PointSet<2> world(beamDirections_.rows(), 2);
  world.col(0) = c * beamDirections_.col(0) - s * beamDirections_.col(1);
  world.col(1) = s * beamDirections_.col(0) + c * beamDirections_.col(1);
  RayCastOptions ro;
  ro.threshold = options_.laserThreshold;
  ro.maxRange = options_.laserRange;
  ro.tolerance = 1e-3;
  std::vector<RayHit> hits;
  castRays<2>(*map_, position(pose), world, ro, hits);
  std::vector<Vec<2>> points;
  points.reserve(hits.size());
  for (std::size_t i = 0; i < hits.size(); ++i)
    if (hits[i].hit)
      points.push_back(hits[i].range *
                       beamDirections_.row(static_cast<Eigen::Index>(i)).transpose());
  return points;
}

double SfgmpNavigation::footprintOccupancy(const ::mrpt::math::TPose2D& pose) const {
  const double c = std::cos(pose.phi), s = std::sin(pose.phi);
  double q = 0;
  for (const Vec<2>& u : footprint_)
    q = std::max(q, map_->occupancy(Vec<2>(pose.x + c * u.x() - s * u.y(),
                                           pose.y + s * u.x() + c * u.y())));
  return q;
}

NavigationResult SfgmpNavigation::run(const ::mrpt::math::TPose2D& start, const Vec<2>& goal,
                                      const std::string& navlog, const StepCallback& onStep) {
  if (!std::isfinite(start.x) || !std::isfinite(start.y) || !std::isfinite(start.phi) ||
      !goal.allFinite())
    throw InvalidArgument("navigate: start or goal is not finite");
  const Box<2> bounds = map_->bounds();
  if (!bounds.contains(position(start)) || !bounds.contains(goal))
    throw InvalidArgument("navigate: start or goal is outside the map's bounds");

  const SimulatedClock clock;
  Impl impl(*this, *config_, options_.laserHeight, scratchDir_);
  auto& nav = impl.nav;
  auto& sim = impl.sim;
  sim.setCurrentGTPose(start);

  // MRPT writes its log into a directory of its own; the file is moved to `navlog` at the end.
  std::string logDir;
  if (!navlog.empty()) {
    const std::filesystem::path target(navlog);
    logDir = (target.parent_path().empty() ? std::filesystem::path(".") : target.parent_path())
                 .string() +
             "/." + target.filename().string() + ".tmp-navlog";
    std::filesystem::remove_all(logDir);
    std::filesystem::create_directories(logDir);
    nav.setLogFileDirectory(logDir);
    nav.enableLogFile(true);
  }

  NavigationResult out;
  const mrpt::poses::CPose2D goalPose(goal.x(), goal.y(), 0.0);
  std::vector<Vec<3>> trajectory{Vec<3>(start.x, start.y, start.phi)};
  const OccupancyField<2>* plannedOn = map_;
  bool havePlan = false;
  SfgmpResult<2> last;  // the latest plan with a path: the warm start of the next

  // Collision measurement between consecutive poses, sampled at most half the map's resolution
  // apart in translation (and 2 degrees in rotation).
  bool inCollision = false;
  const auto measure = [&](const ::mrpt::math::TPose2D& a, const ::mrpt::math::TPose2D& b) {
    const double dphi = std::remainder(b.phi - a.phi, 2 * kPi);
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    const int n = std::max({1, static_cast<int>(std::ceil(len / (0.5 * map_->resolution()))),
                            static_cast<int>(std::ceil(std::abs(dphi) / (2 * kPi / 180)))});
    for (int k = 1; k <= n; ++k) {
      const double f = static_cast<double>(k) / n;
      const ::mrpt::math::TPose2D p(a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), a.phi + f * dphi);
      const double q = footprintOccupancy(p);
      out.maxOccupancy = std::max(out.maxOccupancy, q);
      const bool now = q >= options_.collisionThreshold;
      if (now && !inCollision) ++out.collisions;
      inCollision = now;
    }
  };
  out.maxOccupancy = footprintOccupancy(start);
  inCollision = out.maxOccupancy >= options_.collisionThreshold;
  if (inCollision) out.collisions = 1;

  // One simulated step of timeStep with whatever command the robot holds, measured and
  // recorded; returns the simulated time.
  const auto advance = [&]() {
    const ::mrpt::math::TPose2D before = sim.getCurrentGTPose();
    sim.simulateOneTimeStep(options_.timeStep);
    SimulatedClock::set(sim.getTime());
    const ::mrpt::math::TPose2D now = sim.getCurrentGTPose();
    measure(before, now);
    trajectory.emplace_back(now.x, now.y, now.phi);
    out.pathLength += std::hypot(now.x - before.x, now.y - before.y);
    const double t = sim.getTime();
    if (onStep) onStep(*this, t);
    return t;
  };

  // Turns the robot on the spot until it faces `target` within turnTolerance, at the PTGs'
  // top angular speed. MRPT 2.5.8's motion decider compiles its score formulas on the first
  // navigation step with the variables of PTG 0's candidate; a waypoint beside or behind a
  // robot at rest lies outside every PTG's domain, PTG 0's candidate then has none, and every
  // step throws "Undefined symbol: 'target_d_norm'" (the robot never moves). Facing the first
  // waypoint puts it on PTG 0's straight path. Only from a pose whose planning disc (the one
  // circumscribing the robot, which a turn on the spot sweeps) is free.
  const double turnRate = impl.nav.getPTG(0)->getMaxAngVel();
  const auto turnTowards = [&](const ::mrpt::math::TPoint2D& target) {
    const int maxSteps =
        static_cast<int>(std::ceil(kPi / std::max(1e-6, turnRate * options_.timeStep))) + 10;
    for (int k = 0; k < maxSteps; ++k) {
      const ::mrpt::math::TPose2D p = sim.getCurrentGTPose();
      const double error = std::remainder(std::atan2(target.y - p.y, target.x - p.x) - p.phi,
                                          2 * kPi);
      if (std::abs(error) <= options_.turnTolerance) break;
      const double w = std::clamp(error / options_.timeStep, -turnRate, turnRate);
      sim.movementCommand(0.0, w);
      advance();
      ++out.turnSteps;
    }
    sim.movementCommand(0.0, 0.0);
  };

  // Plans from the robot's pose and sends the waypoints to the navigator: the first plan from
  // scratch (the planner's init, auto by default), every later one warm-started from the latest
  // result with a path (SfgmpPlanner::replan: the rest of that GP path, with the global stage's
  // corridors beside it when it is blocked or its refinement collides). With a collision-free
  // plan the robot first faces its first waypoint (turnTowards).
  const auto planAndSend = [&](const ::mrpt::math::TPose2D& from) {
    const mrpt::poses::CPose2D origin(from.x, from.y, from.phi);
    std::deque<::mrpt::math::TPoint2D> path;
    bool notFound = true;
    SfgmpResult<2> r;
    const auto t0 = std::chrono::steady_clock::now();
    if (pathSource_) {
      notFound = !pathSource_(from, goal, path);
      if (notFound) path.clear();
      // The plan as a polyline from the robot's position (what `plans` holds).
      r.path.resize(static_cast<Eigen::Index>(path.size()) + 1, 2);
      r.path.row(0) << from.x, from.y;
      for (std::size_t i = 0; i < path.size(); ++i)
        r.path.row(static_cast<Eigen::Index>(i) + 1) << path[i].x, path[i].y;
      if (path.empty()) r.path.resize(0, 2);
    } else if (havePlan && last.path.rows() >= 2) {
      planner_.replan(*map_, origin, goalPose, last, path, notFound, &r);
    } else {
      planner_.computePath(*map_, origin, goalPose, path, notFound, -1, &r);
    }
    out.planSeconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (r.path.rows() >= 2) {
      out.plans.push_back(r.path);
      last = r;
    }
    if (notFound) {
      // No collision-free plan: the robot still follows SFGMP's best path (or the straight
      // line) and the reactive navigator avoids what it senses; waypoints within the PTGs'
      // reach, minStepInReturnedPath apart, as for a found path.
      PointSet<2> line(2, 2);
      line.row(0) << from.x, from.y;
      line.row(1) = goal.transpose();
      path = waypointsAlong(r.path.rows() >= 2 ? r.path : line, goal,
                            planner_.options.minStepInReturnedPath);
    } else if (options_.turnTolerance < kPi && !path.empty()) {
      turnTowards(path.front());
    }
    plannedOn = map_;
    havePlan = true;
    nav.navigateWaypoints(planner_.toWaypointSequence(path));
    return !notFound;
  };

  out.planFound = planAndSend(start);
  double timeout = options_.timeout;
  if (timeout <= 0) {
    const double planned = out.plans.empty() ? (goal - position(start)).norm()
                                             : pathLength<2>(out.plans.front());
    timeout = 60.0 + 5.0 * planned;
  }

  int waypoint = -1;
  double waypointBest = std::numeric_limits<double>::infinity(), lastProgress = 0;
  const auto replanOrEnd = [&](const char* outcome) {
    if (out.replans >= options_.maxReplans) {
      out.outcome = outcome;
      return false;
    }
    ++out.replans;
    if (nav.getCurrentState() == ::mrpt::nav::CAbstractNavigator::NAV_ERROR) nav.resetNavError();
    planAndSend(sim.getCurrentGTPose());
    waypoint = -1;
    waypointBest = std::numeric_limits<double>::infinity();
    lastProgress = sim.getTime();
    return true;
  };

  while (true) {
    nav.navigationStep();
    const double t = advance();
    const ::mrpt::math::TPose2D now = sim.getCurrentGTPose();
    const double toGoal = (position(now) - goal).norm();
    const auto state = nav.getCurrentState();
    if (state == ::mrpt::nav::CAbstractNavigator::IDLE) {
      if (toGoal <= options_.goalTolerance) {
        out.reached = true;
        out.outcome = "reached";
        break;
      }
      if (!replanOrEnd("stopped")) break;
      continue;
    }
    if (state == ::mrpt::nav::CAbstractNavigator::NAV_ERROR) {
      if (!replanOrEnd("navigation_error")) break;
      continue;
    }
    if (t >= timeout) {
      out.outcome = "timeout";
      break;
    }
    if (map_ != plannedOn) {  // the map changed under the plan
      if (!replanOrEnd("navigation_error")) break;
      continue;
    }
    // Stall: no progress towards the current waypoint for stallSeconds.
    const auto status = nav.getWaypointNavStatus();
    const int current = status.waypoint_index_current_goal;
    double toWaypoint = toGoal;
    if (current >= 0 && current < static_cast<int>(status.waypoints.size()))
      toWaypoint = std::hypot(now.x - status.waypoints[current].target.x,
                              now.y - status.waypoints[current].target.y);
    if (current != waypoint || toWaypoint < waypointBest - options_.stallDistance) {
      waypoint = current;
      waypointBest = toWaypoint;
      lastProgress = t;
    } else if (t - lastProgress > options_.stallSeconds) {
      if (!replanOrEnd("stalled")) break;
    }
  }
  nav.cancel();
  out.simSeconds = sim.getTime();
  out.trajectory.resize(static_cast<Eigen::Index>(trajectory.size()), 3);
  for (std::size_t i = 0; i < trajectory.size(); ++i)
    out.trajectory.row(static_cast<Eigen::Index>(i)) = trajectory[i].transpose();

  if (!navlog.empty()) {
    nav.enableLogFile(false);  // closes the file
    std::string file;
    for (const auto& e : std::filesystem::directory_iterator(logDir))
      if (e.path().extension() == ".reactivenavlog") file = e.path().string();
    if (file.empty()) {
      std::filesystem::remove_all(logDir);
      throw std::runtime_error("navigate: MRPT wrote no navigation log into " + logDir);
    }
    std::filesystem::rename(file, navlog);  // same directory tree: atomic
    std::filesystem::remove_all(logDir);
  }
  return out;
}

}  // namespace sfgmp::mrpt
