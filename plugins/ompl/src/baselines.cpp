/// \file baselines.cpp
/// \brief RRT*, PRM* and RRT-Connect from OMPL 1.5 on an OccupancyField (see baselines.hpp).

#include "sfgmp/ompl/baselines.hpp"

#include "sfgmp/ompl/space.hpp"
#include "sfgmp/path_metrics.hpp"

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <sstream>

namespace sfgmp::ompl {
namespace ob = ::ompl::base;
namespace og = ::ompl::geometric;

namespace {

/// Serialises OMPL queries: OMPL's seed generator (and its log level) are process-wide.
std::mutex& omplMutex() {
  static std::mutex m;
  return m;
}

/// Raises OMPL's log level to at least `level` for a scope and restores it afterwards.
class LogLevelGuard {
 public:
  explicit LogLevelGuard(::ompl::msg::LogLevel level) : saved_(::ompl::msg::getLogLevel()) {
    if (level > saved_) ::ompl::msg::setLogLevel(level);
  }
  ~LogLevelGuard() { ::ompl::msg::setLogLevel(saved_); }
  LogLevelGuard(const LogLevelGuard&) = delete;
  LogLevelGuard& operator=(const LogLevelGuard&) = delete;

 private:
  ::ompl::msg::LogLevel saved_;
};

/// Re-seeds OMPL's seed generator. Must run, under omplMutex(), before any OMPL object of the
/// query (space, planner, simplifier) is constructed: each ompl::RNG draws its seed when built.
void seedOmpl(std::uint32_t seed) {
  // After the first RNG exists OMPL logs an error here but re-seeds all the same.
  LogLevelGuard quiet(::ompl::msg::LOG_NONE);
  ::ompl::RNG::setSeed(seed);
}

std::string pointText(const double* v, int d) {
  std::ostringstream os;
  os << "(";
  for (int i = 0; i < d; ++i) os << (i ? ", " : "") << v[i];
  os << ")";
  return os.str();
}

template <int D>
void requireFinite(const Vec<D>& x, const char* what) {
  if (!x.allFinite())
    throw InvalidArgument(std::string(what) + " " + pointText(x.data(), D) + " is not finite");
}

template <int D>
void requireInside(const Box<D>& bounds, const Vec<D>& x, const char* what) {
  if (!bounds.contains(x))
    throw InvalidArgument(std::string(what) + " " + pointText(x.data(), D) +
                          " lies outside the field's bounds " + pointText(bounds.lo.data(), D) +
                          " .. " + pointText(bounds.hi.data(), D));
}

/// What one query needs: problem setup shared by OmplPlanner::solve and coarsePath.
struct QuerySettings {
  double validThreshold;
  double motionSpacing;
  double range;
  double clearanceWeight;
  double costSpacing;
  double goalBias;
  double goalTolerance;
  double timeBudget;   ///< wall-clock cap on all attempts together (s); 0: none
  long maxIterations;  ///< cap on each attempt's termination checks; 0: none
  bool stopAtFailure;  ///< skip the remaining attempts once one ends without a path
  int simplifyRounds;  ///< rounds of reduceVertices + shortcutPath; 0: none
  int attempts;        ///< independent planner runs; the shortest complete path is kept
  double goodEnough;   ///< stop the attempts once an exact path is <= this x |goal - start|
  std::uint32_t seed;
};

/// Deterministic simplification: `rounds` passes of reduceVertices + shortcutPath (their step
/// counts depend on the path only; their random choices come from the simplifier's seeded RNG).
void simplifyRounds(og::PathSimplifier& simplifier, og::PathGeometric& path, int rounds) {
  for (int r = 0; r < rounds; ++r) {
    const bool reduced = simplifier.reduceVertices(path);
    const bool shortened = simplifier.shortcutPath(path);
    if (!reduced && !shortened) break;
  }
}

template <int D>
PlannerResult<D> runQuery(const OccupancyField<D>& field, PlannerKind kind,
                          const std::vector<Vec<D>>& body, const QuerySettings& q,
                          const Vec<D>& start, const Vec<D>& goal) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  requireFinite<D>(start, "start");
  requireFinite<D>(goal, "goal");
  const Box<D> bounds = field.bounds();
  requireInside<D>(bounds, start, "start");
  requireInside<D>(bounds, goal, "goal");

  PlannerResult<D> result;
  const double threshold = q.validThreshold;
  // An occupied end: no path, and the metrics say how occupied (every path would touch it).
  if (bodyOccupancy<D>(field, body, start, threshold) >= threshold) {
    result.metrics.maxOccupancy =
        bodyOccupancy<D>(field, body, start, std::numeric_limits<double>::infinity());
    result.status = PlannerStatus::InvalidStart;
    result.planSeconds = elapsed();
    return result;
  }
  if (bodyOccupancy<D>(field, body, goal, threshold) >= threshold) {
    result.metrics.maxOccupancy =
        bodyOccupancy<D>(field, body, goal, std::numeric_limits<double>::infinity());
    result.status = PlannerStatus::InvalidGoal;
    result.planSeconds = elapsed();
    return result;
  }

  std::lock_guard<std::mutex> lock(omplMutex());
  LogLevelGuard quiet(::ompl::msg::LOG_WARN);
  seedOmpl(q.seed);

  const ob::SpaceInformationPtr si =
      makeSpaceInformation<D>(field, body, threshold, q.motionSpacing);
  const auto space = si->getStateSpace();
  const ob::OptimizationObjectivePtr objective =
      makeObjective<D>(si, field, body, q.clearanceWeight, q.costSpacing);

  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> s(space), g(space);
  for (int i = 0; i < D; ++i) {
    s[i] = start[i];
    g[i] = goal[i];
  }
  pdef->setStartAndGoalStates(s, g, q.goalTolerance);
  pdef->setOptimizationObjective(objective);

  const auto makePlanner = [&]() -> ob::PlannerPtr {
    switch (kind) {
      case PlannerKind::RrtStar: {
        auto p = std::make_shared<og::RRTstar>(si);
        if (q.range > 0) p->setRange(q.range);
        p->setGoalBias(q.goalBias);
        return p;
      }
      case PlannerKind::PrmStar:
        return std::make_shared<og::PRMstar>(si);
      case PlannerKind::RrtConnect: {
        auto p = std::make_shared<og::RRTConnect>(si);
        if (q.range > 0) p->setRange(q.range);
        return p;
      }
    }
    throw InvalidArgument("unknown planner kind");
  };

  // Independent attempts (one for the baselines; coarsePath may ask for several) within one
  // overall budget; the shortest complete path wins. Every OMPL object is created after
  // seedOmpl(), in the same order for the same query, so the attempts are reproducible.
  // No wall-clock cap (timeBudget 0): every attempt ends on its iteration cap or its first
  // solution, so the result depends on the seed only, never on the machine's load.
  const bool timed = q.timeBudget > 0;
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(timed ? q.timeBudget : 0);
  ob::PlannerStatus lastStatus = ob::PlannerStatus::UNKNOWN;
  bool havePath = false;
  bool bestExact = false;
  double bestLength = std::numeric_limits<double>::infinity();
  for (int attempt = 0; attempt < q.attempts; ++attempt) {
    const double remaining =
        std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    if (timed && attempt > 0 && remaining <= 0) break;
    pdef->clearSolutionPaths();
    const ob::PlannerPtr planner = makePlanner();
    planner->setProblemDefinition(pdef);
    planner->setup();
    ob::PlannerTerminationCondition ptc =
        timed ? ob::timedPlannerTerminationCondition(std::max(remaining, 1e-6))
              : ob::plannerNonTerminatingCondition();
    if (q.maxIterations > 0) {
      auto calls = std::make_shared<long>(0);
      const long cap = q.maxIterations;
      ptc = ob::plannerOrTerminationCondition(
          ptc, ob::PlannerTerminationCondition([calls, cap] { return ++*calls > cap; }));
    }
    lastStatus = planner->solve(ptc);

    const auto& properties = planner->getPlannerProgressProperties();
    if (auto it = properties.find("iterations INTEGER"); it != properties.end()) {
      result.iterations += std::stoi(it->second());
    } else {
      ob::PlannerData data(si);
      planner->getPlannerData(data);
      result.iterations += static_cast<int>(data.numVertices());
    }
    const bool exact = pdef->hasExactSolution();
    if (pdef->hasSolution()) {
      auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
      if (q.simplifyRounds > 0 && path->getStateCount() > 2) {
        og::PathSimplifier simplifier(si, ob::GoalPtr(), objective);
        simplifyRounds(simplifier, *path, q.simplifyRounds);
      }
      const double length = path->length();
      // An exact solution beats any approximate one; then the shorter path wins.
      const bool better = !havePath || (exact && !bestExact) ||
                          (exact == bestExact && length < bestLength);
      if (better) {
        const auto n = static_cast<Eigen::Index>(path->getStateCount());
        result.path.resize(n, D);
        for (Eigen::Index k = 0; k < n; ++k)
          result.path.row(k) = toPoint<D>(path->getState(static_cast<unsigned>(k))).transpose();
        havePath = true;
        bestExact = exact;
        bestLength = length;
      }
      if (bestExact && bestLength <= q.goodEnough * (goal - start).norm()) break;
    }
    // An attempt that ended without reaching the goal (no path, or OMPL's approximate one):
    // the same query from another seed rarely connects what a whole attempt did not, and
    // without this an unreachable goal would cost attempts x maxIterations.
    if (!exact && q.stopAtFailure) break;
  }

  if (havePath) {
    result.metrics = evaluatePath(field, result.path, start, goal);
    result.status = bestExact && result.metrics.success ? PlannerStatus::ExactSolution
                                                        : PlannerStatus::ApproximateSolution;
  } else if (lastStatus == ob::PlannerStatus::INVALID_START) {
    result.status = PlannerStatus::InvalidStart;
  } else if (lastStatus == ob::PlannerStatus::INVALID_GOAL) {
    result.status = PlannerStatus::InvalidGoal;
  } else {
    result.status = PlannerStatus::NoSolution;
  }
  result.planSeconds = elapsed();
  return result;
}

}  // namespace

std::uint32_t omplSeed(std::uint64_t seed) {
  return static_cast<std::uint32_t>(seed % 2147483647ULL) + 1U;
}

std::string toString(PlannerKind kind) {
  switch (kind) {
    case PlannerKind::RrtStar: return "rrtstar";
    case PlannerKind::PrmStar: return "prmstar";
    case PlannerKind::RrtConnect: return "rrtconnect";
  }
  return "unknown";
}

PlannerKind plannerKindFromString(const std::string& name) {
  if (name == "rrtstar") return PlannerKind::RrtStar;
  if (name == "prmstar") return PlannerKind::PrmStar;
  if (name == "rrtconnect") return PlannerKind::RrtConnect;
  throw InvalidArgument("unknown OMPL planner '" + name +
                        "' (expected rrtstar, prmstar or rrtconnect)");
}

template <int D>
void OmplOptions<D>::validate() const {
  validateFields(*this);
  checkBodyPoints<D>(bodyPoints, "OmplOptions::bodyPoints");
}

template <int D>
void CoarsePathOptions<D>::validate() const {
  validateFields(*this);
  if (maxIterations == 0 && timeBudget == 0)
    throw InvalidArgument(
        "CoarsePathOptions: maxIterations and timeBudget are both 0 (no limit): an unreachable "
        "goal would never end; set either");
  checkBodyPoints<D>(bodyPoints, "CoarsePathOptions::bodyPoints");
}

template <int D>
OmplPlanner<D>::OmplPlanner(const OccupancyField<D>& field, PlannerKind kind,
                            const OmplOptions<D>& options)
    : field_(&field), kind_(kind) {
  setOptions(options);
}

template <int D>
void OmplPlanner<D>::setOptions(const OmplOptions<D>& options) {
  options.validate();
  motionSpacingFor(*field_, options.motionSpacing);  // throws when coarser than resolution / 2
  options_ = options;
}

template <int D>
double OmplPlanner<D>::motionSpacing() const {
  return motionSpacingFor(*field_, options_.motionSpacing);
}

template <int D>
double OmplPlanner<D>::bodyOccupancy(const Point& x) const {
  return sfgmp::ompl::bodyOccupancy<D>(*field_, options_.bodyPoints, x,
                                       std::numeric_limits<double>::infinity());
}

template <int D>
bool OmplPlanner<D>::isValid(const Point& x) const {
  if (!x.allFinite() || !field_->bounds().contains(x)) return false;
  return sfgmp::ompl::bodyOccupancy<D>(*field_, options_.bodyPoints, x, options_.validThreshold) <
         options_.validThreshold;
}

template <int D>
PlannerResult<D> OmplPlanner<D>::solve(const Point& start, const Point& goal) {
  QuerySettings q{};
  q.validThreshold = options_.validThreshold;
  q.motionSpacing = motionSpacing();
  q.range = options_.range;
  q.clearanceWeight = options_.clearanceWeight;
  q.costSpacing = options_.costSpacing > 0 ? options_.costSpacing : field_->resolution();
  q.goalBias = options_.goalBias;
  q.goalTolerance = options_.goalTolerance;
  q.timeBudget = options_.timeBudget;
  q.maxIterations = options_.maxIterations;
  q.stopAtFailure = false;
  q.simplifyRounds = options_.simplify ? 3 : 0;
  q.attempts = 1;
  q.goodEnough = 0;
  q.seed = options_.seed;
  return runQuery<D>(*field_, kind_, options_.bodyPoints, q, start, goal);
}

template <int D>
PlannerResult<D> coarsePath(const OccupancyField<D>& field, const Vec<D>& start,
                            const Vec<D>& goal, const CoarsePathOptions<D>& options) {
  options.validate();
  QuerySettings q{};
  q.validThreshold = options.validThreshold;
  // Coarse by design: SFGMP refines the path, so the coarsest spacing allowed is the default.
  q.motionSpacing = options.motionSpacing > 0 ? motionSpacingFor(field, options.motionSpacing)
                                              : field.resolution() / 2.0;
  q.range = options.range;
  q.clearanceWeight = 0;
  q.costSpacing = field.resolution();
  q.goalBias = 0.05;
  q.goalTolerance = 1e-6;
  q.timeBudget = options.timeBudget;
  q.maxIterations = options.maxIterations;
  q.stopAtFailure = true;
  q.simplifyRounds = options.simplifyRounds;
  q.attempts = options.attempts;
  q.goodEnough = options.goodEnough;
  q.seed = options.seed;
  return runQuery<D>(field, PlannerKind::RrtConnect, options.bodyPoints, q, start, goal);
}

template <int D>
SfgmpFromCoarse<D> solveFromCoarsePath(SfgmpPlanner<D>& planner, const Vec<D>& start,
                                       const Vec<D>& goal, const CoarsePathOptions<D>& coarse,
                                       double endpointTolerance) {
  SfgmpFromCoarse<D> out;
  out.coarse = coarsePath<D>(planner.field(), start, goal, coarse);
  out.coarseUsed = out.coarse.path.rows() >= 2 &&
                   out.coarse.metrics.startError <= endpointTolerance &&
                   out.coarse.metrics.goalError <= endpointTolerance;
  out.result = out.coarseUsed ? planner.solve(start, goal, out.coarse.path)
                              : planner.solve(start, goal);
  return out;
}

template struct OmplOptions<2>;
template struct OmplOptions<3>;
template struct CoarsePathOptions<2>;
template struct CoarsePathOptions<3>;
template class OmplPlanner<2>;
template class OmplPlanner<3>;
template PlannerResult<2> coarsePath<2>(const OccupancyField<2>&, const Vec<2>&, const Vec<2>&,
                                        const CoarsePathOptions<2>&);
template PlannerResult<3> coarsePath<3>(const OccupancyField<3>&, const Vec<3>&, const Vec<3>&,
                                        const CoarsePathOptions<3>&);

template SfgmpFromCoarse<2> solveFromCoarsePath<2>(SfgmpPlanner<2>&, const Vec<2>&,
                                                   const Vec<2>&, const CoarsePathOptions<2>&,
                                                   double);
template SfgmpFromCoarse<3> solveFromCoarsePath<3>(SfgmpPlanner<3>&, const Vec<3>&,
                                                   const Vec<3>&, const CoarsePathOptions<3>&,
                                                   double);

}  // namespace sfgmp::ompl
