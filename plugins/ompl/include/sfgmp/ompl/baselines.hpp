#pragma once
/// \file baselines.hpp
/// \brief The sampling-based baselines of the paper's §IV-B — RRT* (Karaman & Frazzoli 2010),
/// PRM* (Karaman & Frazzoli 2011) and RRT-Connect (Kuffner & LaValle 2000), all from OMPL 1.5 —
/// on any OccupancyField, and SFGMP's coarse initial path (§III-C-2: "a coarse path from a
/// sampling-based planner" used as the GP prior mean).
///
/// The planning problem every baseline solves:
///  - state space: R^D (ompl::base::RealVectorStateSpace) bounded by field.bounds();
///  - a state x is valid when the occupancy at every robot body point x + u_k is below
///    `validThreshold` (P_valid, default 0.5) and x lies inside the bounds;
///  - motions are checked at points at most `motionSpacing` apart (default: the dense metric's
///    spacing min(0.02 m, resolution / 2), never coarser than resolution / 2), through OMPL's
///    longest-valid-segment fraction of the space's extent;
///  - objective: path length, or length + clearanceWeight * integral of p along the path;
///  - termination: a wall-clock budget (and optionally an iteration cap).
///
/// Seeding (OMPL 1.5.2 semantics, checked against its RandomNumbers.cpp): every ompl::RNG takes
/// its seed from one process-wide seed generator when it is constructed; ompl::RNG::setSeed
/// re-seeds that generator (after the first RNG exists it also logs "Random number generation
/// already started", which we silence — the re-seeding still happens). Each solve() therefore
/// takes a process-wide lock, calls ompl::RNG::setSeed(seed) and only then builds the space,
/// planner and simplifier, so every RNG inside gets the same seed sequence for the same seed,
/// however many queries ran before in the process. Consequences:
///  - RRT* and RRT-Connect draw the same samples for the same seed; their result is identical
///    when the run ends on an iteration cap (maxIterations) or at the first solution
///    (RRT-Connect, coarsePath), before the time budget. A run ended by the time budget stops
///    after a machine-dependent number of samples.
///  - PRM* is never bit-reproducible: OMPL alternates its grow and expand phases on wall-clock
///    sub-budgets and checks for solutions in a second thread.
///  - Queries are serialised process-wide (the seed generator is global state); OMPL's log
///    level is raised to warnings during a query and restored afterwards.

#include "sfgmp/occupancy_field.hpp"
#include "sfgmp/option_table.hpp"
#include "sfgmp/planner_status.hpp"
#include "sfgmp/sfgmp_planner.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace sfgmp::ompl {

/// \brief An OMPL seed (1 .. 2^31 - 1; OMPL rejects 0) derived from a 64-bit seed: seed mod
/// (2^31 - 1) + 1.
std::uint32_t omplSeed(std::uint64_t seed);

/// \brief Which OMPL planner.
enum class PlannerKind { RrtStar, PrmStar, RrtConnect };

/// \brief "rrtstar", "prmstar", "rrtconnect" (the names the CLI and the comparison use).
std::string toString(PlannerKind kind);

/// \brief Parses the names toString gives; throws InvalidArgument naming the value.
PlannerKind plannerKindFromString(const std::string& name);

/// \brief Everything that defines a baseline query (fields: OptionTable<OmplOptions<D>>).
template <int D>
struct OmplOptions {
  double timeBudget = 1.0;
  long maxIterations = 0;
  double validThreshold = 0.5;
  double motionSpacing = 0.0;
  double range = 0.0;
  double clearanceWeight = 0.0;
  double costSpacing = 0.0;
  double goalBias = 0.05;
  double goalTolerance = 1e-6;
  bool simplify = false;
  std::uint32_t seed = 1;
  std::vector<Vec<D>> bodyPoints = {Vec<D>::Zero()};

  /// \brief Throws InvalidArgument naming the first option out of range.
  void validate() const;
};

/// \brief The options of coarsePath(): short RRT-Connect runs, simplified (fields:
/// OptionTable<CoarsePathOptions<D>>). SFGMP keeps the homotopy class of its initial path, so
/// more attempts make a detour (and a long SFGMP path) less likely, at the cost of one
/// RRT-Connect run each (bench/planning/README.md has the measurements behind the default).
/// The attempts end on an iteration cap, not on the clock (timeBudget 0 = none), so the path
/// depends on the seed only, never on the machine's speed or load.
template <int D>
struct CoarsePathOptions {
  int attempts = 16;
  double goodEnough = 1.1;
  long maxIterations = 10000;
  double timeBudget = 0.0;
  double validThreshold = 0.5;
  double motionSpacing = 0.0;
  double range = 0.0;
  int simplifyRounds = 3;
  std::uint32_t seed = 1;
  std::vector<Vec<D>> bodyPoints = {Vec<D>::Zero()};

  /// \brief Throws InvalidArgument naming the first option out of range.
  void validate() const;
};

}  // namespace sfgmp::ompl

namespace sfgmp {

/// \brief The fields of ompl::OmplOptions<D>.
template <int D>
struct OptionTable<ompl::OmplOptions<D>> {
  static constexpr const char* name = "OmplOptions";
  template <class V>
  static void visit(V&& v) {
    using O = ompl::OmplOptions<D>;
    v(field("timeBudget", &O::timeBudget, "s", "wall-clock budget of solve()").positive());
    v(field("maxIterations", &O::maxIterations, "",
            "also stop after this many evaluations of the termination condition (one per "
            "iteration for RRT* and RRT-Connect; PRM* checks it more often); 0: no cap")
          .nonNegative());
    v(field("validThreshold", &O::validThreshold, "",
            "P_valid: a state is valid when every body point's p < this")
          .inLeftOpenRange(0, 1));
    v(field("motionSpacing", &O::motionSpacing, "m",
            "spacing of motion checks; 0: min(0.02, resolution / 2) (the dense metric's "
            "spacing); values above resolution / 2 are rejected")
          .nonNegative());
    v(field("range", &O::range, "m",
            "max extension of one tree step; 0: OMPL's default (0.2 x the space's maximum "
            "extent)")
          .nonNegative());
    v(field("clearanceWeight", &O::clearanceWeight, "",
            "0: minimise path length; > 0: minimise the integral of (1 + clearanceWeight p(x)) "
            "ds, i.e. length plus clearanceWeight times the occupancy integral")
          .nonNegative());
    v(field("costSpacing", &O::costSpacing, "m",
            "sampling of the occupancy integral (trapezoid rule); 0: the field's resolution")
          .nonNegative());
    v(field("goalBias", &O::goalBias, "", "RRT*: probability of sampling the goal")
          .inRange(0, 1));
    v(field("goalTolerance", &O::goalTolerance, "m",
            "distance at which a state counts as the goal")
          .positive());
    v(field("simplify", &O::simplify, "", "post-process the solution with OMPL's PathSimplifier"));
    v(field("seed", &O::seed, "", "OMPL seed (ompl::RNG::setSeed); OMPL seeds are > 0")
          .atLeast(1));
    v(field("bodyPoints", &O::bodyPoints, "m",
            "robot body points u_k: offsets from the state (as SfgmpOptions::bodyPoints; see "
            "discFootprint / polygonFootprint); default a point robot {0}"));
  }
};

/// \brief The fields of ompl::CoarsePathOptions<D>.
template <int D>
struct OptionTable<ompl::CoarsePathOptions<D>> {
  static constexpr const char* name = "CoarsePathOptions";
  template <class V>
  static void visit(V&& v) {
    using O = ompl::CoarsePathOptions<D>;
    v(field("attempts", &O::attempts, "",
            "independent RRT-Connect runs (each to its first path, then simplified); the "
            "shortest is kept")
          .atLeast(1));
    v(field("goodEnough", &O::goodEnough, "",
            "stop the attempts early once a collision-free path is at most this times the "
            "straight-line distance; 0: always run every attempt")
          .nonNegative());
    v(field("maxIterations", &O::maxIterations, "",
            "each attempt stops after this many termination checks (one per RRT-Connect "
            "iteration) without a path, and an attempt that ends without reaching the goal "
            "ends the attempts; 0: no cap")
          .nonNegative());
    v(field("timeBudget", &O::timeBudget, "s",
            "wall-clock cap on all attempts together; 0: none (with a cap the path depends on "
            "the machine's speed and load, without one on the seed only)")
          .nonNegative());
    v(field("validThreshold", &O::validThreshold, "", "P_valid of the coarse planner")
          .inLeftOpenRange(0, 1));
    v(field("motionSpacing", &O::motionSpacing, "m",
            "motion-check spacing; 0: resolution / 2, the coarsest allowed (SFGMP refines the "
            "path)")
          .nonNegative());
    v(field("range", &O::range, "m", "as OmplOptions::range").nonNegative());
    v(field("simplifyRounds", &O::simplifyRounds, "",
            "rounds of reduceVertices + shortcutPath on the RRT-Connect path (deterministic "
            "step counts, no time limit); 0: unsimplified")
          .nonNegative());
    v(field("seed", &O::seed, "", "OMPL seed; OMPL seeds are > 0").atLeast(1));
    v(field("bodyPoints", &O::bodyPoints, "m", "robot body points, as OmplOptions::bodyPoints"));
  }
};

}  // namespace sfgmp

namespace sfgmp::ompl {

/// \brief RRT*, PRM* or RRT-Connect from OMPL on an occupancy field.
///
/// Each solve() builds a fresh OMPL problem (space, validity checker, objective, planner), so
/// queries are independent of each other. The field must outlive the planner.
template <int D>
class OmplPlanner {
 public:
  using Point = Vec<D>;

  /// \brief A planner of the given kind on `field`; throws InvalidArgument on bad options.
  OmplPlanner(const OccupancyField<D>& field, PlannerKind kind,
              const OmplOptions<D>& options = {});

  /// \brief Plans from start to goal.
  ///
  /// Throws InvalidArgument for a non-finite start/goal or one outside field.bounds(). An
  /// occupied start or goal gives InvalidStart / InvalidGoal. Otherwise: ExactSolution when
  /// OMPL found an exact solution and evaluatePath() calls it a success; ApproximateSolution
  /// for any other path (OMPL's approximate solutions end short of the goal); NoSolution when
  /// the budget ran out without a path. planSeconds includes setup and simplification;
  /// iterations is OMPL's iteration count (RRT*, PRM*) or the tree size (RRT-Connect).
  PlannerResult<D> solve(const Point& start, const Point& goal);

  /// \brief The validity checker's decision for a state: inside the bounds and
  /// bodyOccupancy(x) < validThreshold.
  bool isValid(const Point& x) const;

  /// \brief max_k p(x + u_k) over the body points (p(x) for a point robot).
  double bodyOccupancy(const Point& x) const;

  /// \brief The motion-check spacing in use (m).
  double motionSpacing() const;

  /// \brief The planner kind.
  PlannerKind kind() const { return kind_; }
  /// \brief The field planned on.
  const OccupancyField<D>& field() const { return *field_; }
  /// \brief The options.
  const OmplOptions<D>& options() const { return options_; }
  /// \brief Replaces the options (validated) — e.g. a new seed per repetition.
  void setOptions(const OmplOptions<D>& options);

 private:
  const OccupancyField<D>* field_;
  PlannerKind kind_;
  OmplOptions<D> options_;
};

/// \brief SFGMP's coarse initial path: up to `attempts` RRT-Connect runs, each until its first
/// solution (or the remaining budget), each simplified deterministically (reduceVertices +
/// shortcutPath rounds); the shortest is returned (the runs stop early at a `goodEnough` one).
/// The status follows OmplPlanner::solve; the path is the simplified polyline (start and goal
/// included); iterations sums the tree sizes.
/// Deterministic for a seed unless options.timeBudget (a wall-clock cap) is set and reached.
template <int D>
PlannerResult<D> coarsePath(const OccupancyField<D>& field, const Vec<D>& start,
                            const Vec<D>& goal, const CoarsePathOptions<D>& options = {});

/// \brief SFGMP started from coarsePath() (§III-C-2; `sfgmp plan --init coarse`).
template <int D>
struct SfgmpFromCoarse {
  PlannerResult<D> coarse;  ///< the coarse planner's outcome
  /// The coarse path was complete (both ends within the tolerance of start and goal) and is the
  /// prior mean; false: SFGMP started from the straight line.
  bool coarseUsed = false;
  SfgmpResult<D> result;    ///< SFGMP's result; its planSeconds exclude the coarse path's
};

/// \brief Runs coarsePath(planner.field(), start, goal, coarse), then `planner` from that path
/// when it is complete (ends within `endpointTolerance` m of start and goal), else from the
/// straight line.
template <int D>
SfgmpFromCoarse<D> solveFromCoarsePath(SfgmpPlanner<D>& planner, const Vec<D>& start,
                                       const Vec<D>& goal, const CoarsePathOptions<D>& coarse,
                                       double endpointTolerance = 1e-3);

extern template struct OmplOptions<2>;
extern template struct OmplOptions<3>;
extern template struct CoarsePathOptions<2>;
extern template struct CoarsePathOptions<3>;
extern template class OmplPlanner<2>;
extern template class OmplPlanner<3>;
extern template PlannerResult<2> coarsePath<2>(const OccupancyField<2>&, const Vec<2>&,
                                               const Vec<2>&, const CoarsePathOptions<2>&);
extern template PlannerResult<3> coarsePath<3>(const OccupancyField<3>&, const Vec<3>&,
                                               const Vec<3>&, const CoarsePathOptions<3>&);
extern template SfgmpFromCoarse<2> solveFromCoarsePath<2>(SfgmpPlanner<2>&, const Vec<2>&,
                                                          const Vec<2>&,
                                                          const CoarsePathOptions<2>&, double);
extern template SfgmpFromCoarse<3> solveFromCoarsePath<3>(SfgmpPlanner<3>&, const Vec<3>&,
                                                          const Vec<3>&,
                                                          const CoarsePathOptions<3>&, double);

}  // namespace sfgmp::ompl
