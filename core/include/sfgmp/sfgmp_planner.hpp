#pragma once
/// \file sfgmp_planner.hpp
/// \brief SFGMP: stochastic functional gradient motion planning with a GP path on an occupancy
/// field (Francis, Ott & Ramos, ICRA 2017, §III-C, Algorithm 1).

#include "sfgmp/global_planner.hpp"
#include "sfgmp/gp_path.hpp"
#include "sfgmp/occupancy_field.hpp"
#include "sfgmp/path_metrics.hpp"
#include "sfgmp/planner_status.hpp"

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace sfgmp {

/// \brief Where SFGMP's initial path (the prior mean of Algorithm 1) comes from.
enum class Initialisation : int {
  Auto = 0,      ///< the straight line when it is collision-free, else Global
  Straight = 1,  ///< the straight line (Algorithm 1 without an initial path)
  Global = 2,    ///< the global stage's corridors (GlobalPlanner), each refined, the best kept
  Coarse = 3,    ///< a coarse sampling-based path (§III-C-2; needs setCoarsePlanner, e.g. OMPL)
  Given = 4,     ///< (reports only) the caller passed the initial path
  Warm = 5,      ///< (reports only) replan(): the rest of the previous GP path
};

/// \brief "auto", "straight", "global", "coarse", "given", "warm".
std::string toString(Initialisation init);
/// \brief Parses "auto", "straight", "global" or "coarse"; throws InvalidArgument naming the
/// value.
Initialisation initialisationFromString(const std::string& name);

/// \brief Everything that configures SfgmpPlanner (one struct; the CLI and the Python bindings
/// expose the same fields under the same names).
///
/// Objective: U(xi) = U_obs(xi) + lambda U_dyn(xi) (Eq. (4)) with c(x) = the field's occupancy
/// (§III-C-1) and U_dyn = 1/2 int ||xi'||^2 dt (Eq. (6)); with normalizeLambda (the default)
/// U_dyn is that of the path rescaled to unit length, U_dyn / L0^2.
///
/// The defaults were tuned (bench/compare, bench/planning) on the Intel-Lab map (sparse
/// features, gamma 60; 24 start-goal pairs of 5-35 m) and on the simulated worlds of
/// simulation.hpp: 20 samples per iteration conditioned one by one (Algorithm 1), eta_0 = 0.05
/// halving by iteration 50, lambda = 0.25 per unit length, steps clipped to 0.1 m, P_safe = 0.6,
/// converged when the path moves less than 5 mm for 10 iterations, at most 300 iterations.
/// On Intel, lambda 0.15 leaves paths 2-3 % longer than RRT*'s, 0.5 pulls some through door
/// frames; the raw lambda (normalizeLambda false) that works on a 6 m path pulls a 20-30 m one
/// through walls. P_safe close to 1 lets samples inside obstacles follow the gradient into their
/// unobserved (p ~ 0.5) interiors; a constant step keeps the path jittering at sharp walls.
/// SFGMP is a local optimiser: from a straight line that crosses an obstacle nearly through its
/// centre, the boundary gradients push along the path rather than sideways. Initialisation::Auto
/// (the default) therefore starts from the straight line only when it is collision-free, and
/// otherwise from the corridors of the global stage (global_planner.hpp).
template <int D>
struct SfgmpOptions {
  int batchSize = 20;               ///< (t*, u*) samples per iteration (mini-batch)
  /// true (Algorithm 1): the GP is conditioned on each moved point before the next sample is
  /// evaluated; false: one joint conditioning on the whole mini-batch (with the boundary).
  bool sequential = true;
  double stepSize = 0.05;           ///< eta_0 of Eq. (14) (m^2 per unit of occupancy gradient)
  double stepDecay = 50;            ///< eta_n = eta_0 / (1 + n / stepDecay)^power; 0: constant
  double stepDecayPower = 1.0;      ///< exponent of the step-size decay
  double lambda = 0.25;             ///< weight of U_dyn (Eq. (4)); the update uses +lambda xi''
  /// true: lambda weights the U_dyn of the path rescaled to unit length, i.e. the update uses
  /// +(lambda / L0^2) xi'' with L0 the length of the initial path (after the boundary
  /// conditions). xi'' of a path traversed at constant speed over t in [0, 1] is L^2 times its
  /// curvature, so with the raw lambda (false, the paper's Eq. (4)) the smoothness pull on a
  /// 30 m path is 25 times that on a 6 m one; normalised, one lambda fits paths of any length.
  bool normalizeLambda = true;
  /// Largest move of one sample at the initial step size (m), scaled by eta_n / eta_0 as the
  /// step decays; longer steps are shortened to it (gradient clipping, not in the paper:
  /// occupancy gradients at sharp walls are large). 0: no clipping.
  double maxStep = 0.1;
  /// Preconditioner A of Eq. (14) (symmetric positive definite, D x D); identity by default.
  Eigen::Matrix<double, D, D> preconditioner = Eigen::Matrix<double, D, D>::Identity();
  double safeThreshold = 0.6;       ///< P_safe: only samples with P_occ <= P_safe update
  int maxIterations = 300;          ///< upper bound on iterations
  double tolerance = 0.005;         ///< converged when the path moves less than this (m) ...
  int toleranceIterations = 10;     ///< ... over the convergence grid for this many iterations
  double timeBudget = 0;            ///< wall-time budget (s); 0: none
  std::uint64_t seed = 0;           ///< seeds the mini-batch sampler (same seed, same path)
  /// Robot body points u (offsets from the reference point, m); x(xi, u) = xi + u, J = I.
  /// Default: a point robot {0}.
  std::vector<Vec<D>> bodyPoints = {Vec<D>::Zero()};
  double observationNoise = 1e-4;   ///< noise variance of the moved-point observations (m^2)
  double boundaryNoise = 1e-12;     ///< noise variance of the start / goal observations (m^2)
  std::optional<Vec<D>> startHeading;  ///< optional xi'(0) (m per unit t) held at every step
  std::optional<Vec<D>> goalHeading;   ///< optional xi'(1) (m per unit t) held at every step
  double headingNoise = 1e-6;       ///< noise variance of the heading observations
  GPPathOptions<D> path;            ///< kernel K = k B and the compaction scheme
  int convergenceSamples = 101;     ///< uniform t grid for the convergence test and the trace
  /// Return xi_min (Algorithm 1's output): of the iterates, the initial path included, the one
  /// with the lowest objective estimate among those whose convergence grid stays below
  /// metrics.successThreshold (if none does: the lowest maximum occupancy on the grid), when it
  /// beats the final iterate under the dense path metrics (success first, then the objective).
  /// Needs recordTrace; false: the last iterate.
  bool keepBest = true;
  bool recordTrace = true;          ///< fill the per-iteration trace (max occupancy costs queries)
  PathMetricsOptions metrics;       ///< the success check of the final path
  /// Rows of the output polyline; 0 picks enough for a spacing of at most
  /// min(0.02 m, resolution / 2) along the path.
  int outputSamples = 0;
  /// Initial path of solve(start, goal): Auto, Straight, Global or Coarse.
  Initialisation init = Initialisation::Auto;
  /// The global stage (Auto, Global, replan): lattice, footprint, k corridors. Its body points
  /// are bodyPoints; a negative occupancyWeight becomes 1 / lambda (see global_planner.hpp).
  GlobalPlannerOptions globalStage;
  /// Threads refining the corridors in parallel; 0: one per hardware thread (at most one per
  /// corridor). Results do not depend on it.
  int threads = 0;

  /// \brief Throws InvalidArgument naming the first option out of range.
  void validate() const;
};

/// \brief One refined starting path (a corridor of the global stage, the straight line, ...).
struct RefinedStart {
  double startLength = 0;        ///< length of the starting polyline (m)
  double startMaxOccupancy = 0;  ///< its max occupancy (evaluatePath)
  double length = 0;             ///< length of SFGMP's path from it (m)
  double maxOccupancy = 0;       ///< its max occupancy
  double objective = 0;          ///< the paper's U (Eq. (4)) of that path, by which it is ranked
  bool success = false;          ///< that path passed evaluatePath's success test
  int iterations = 0;            ///< SFGMP iterations
};

/// \brief How the initial path was chosen and what it cost (SfgmpResult::init).
struct InitialisationReport {
  Initialisation requested = Initialisation::Straight;  ///< options.init (Given / Warm: caller)
  Initialisation used = Initialisation::Straight;       ///< where the returned path started
  double seconds = 0;       ///< time to obtain the starting path(s), lattice build excluded (s)
  double buildSeconds = 0;  ///< lattice build this call waited for (s; 0: reused); not in planSeconds
  /// Starting paths refined (the global stage's corridors, with replan() the previous path's
  /// rest first), in the order tried; `chosen` indexes the one returned (-1: none).
  std::vector<RefinedStart> starts;
  int chosen = -1;
  double startLength = 0;        ///< length of the returned path's starting polyline (m)
  double startMaxOccupancy = 0;  ///< its max occupancy (before SFGMP)
  std::string message;      ///< why a stage found nothing (e.g. the global stage's "no path")
};

/// \brief Result of SfgmpPlanner::solve: the common result plus the GP path itself.
///
/// planSeconds is the query's wall time without a lattice build it triggered
/// (init.buildSeconds), so it measures what a query on a known map costs.
template <int D>
struct SfgmpResult : PlannerResult<D> {
  SfgmpResult();           ///< no path yet (status NoSolution)
  GPPath<D> gp;            ///< the optimised path, queryable at any t in [0, 1]
  bool converged = false;  ///< the tolerance test was met (not just max iterations / budget)
  double meanQuerySeconds = 0;   ///< mean per-iteration time in field queries (s)
  double meanUpdateSeconds = 0;  ///< mean per-iteration time in the GP update (s)
  InitialisationReport init;     ///< where the initial path came from, and its cost
};

/// \brief A coarse planner for Initialisation::Coarse: a path from start to goal (a status and a
/// polyline), e.g. the OMPL plugin's ompl::coarsePlanner.
template <int D>
using CoarsePlanner = std::function<PlannerResult<D>(const Vec<D>&, const Vec<D>&)>;

/// \brief Called after every iteration with its record and the current path.
template <int D>
using SfgmpCallback = std::function<void(const IterationRecord&, const GPPath<D>&)>;

/// \brief Algorithm 1: the stochastic functional gradient planner on an occupancy field.
///
/// Each iteration draws a mini-batch (t*, u*) (t* ~ U(0, 1), u* uniform over the body points),
/// queries P_occ at x = xi_n(t*) + u*, and where P_occ <= P_safe moves the point by the
/// stochastic functional gradient (Eqs. (14), (16)-(18)):
///   xi_{n+1}(t*) = xi_n(t*) - eta_n A^{-1} (J^T grad c(x) - lambda xi_n''(t*)),
/// the step shortened to maxStep (eta_n / eta_0) when longer. Note the sign of the smoothness
/// term: grad U_dyn = -xi'' (Eq. (17)), so descent moves the point along +lambda xi''; Eq. (18)
/// as printed has "+lambda xi''" inside the bracket, which would ascend U_dyn. As in
/// Algorithm 1 the GP (prior mean: the current path) is conditioned on each moved point before
/// the next sample is drawn (SfgmpOptions::sequential), then on start and goal at t = 0, 1 (and
/// the optional headings); the posterior mean is xi_{n+1}. Converged when the path moves less
/// than `tolerance` over the convergence grid for `toleranceIterations` consecutive iterations.
///
/// Trace: IterationRecord::maxOccupancy is the max over the convergenceSamples grid (coarser
/// than the dense check of the final path, PlannerResult::metrics); querySeconds counts the
/// mini-batch and trace queries, updateSeconds the rest of the iteration (path evaluation, GP
/// conditioning, compaction, convergence grid).
///
/// Initial path (SfgmpOptions::init) when solve() gets none: Auto (the default) takes the straight
/// line when it is collision-free for the footprint, else Global: the global stage's corridors
/// (up to global.corridors, in distinct homotopy classes) are each refined, in parallel threads,
/// and the best is returned: a collision-free one first, then the lowest U = U_obs + lambda
/// U_dyn (Eq. (4), c averaged over the body points, lambda normalised by the start-goal
/// distance squared so that paths of different lengths compare). Each refinement uses the same
/// seed, so the result does not depend on the number of threads.
///
/// Status: InvalidStart / InvalidGoal when p(start) / p(goal) >= 0.5 (no path); NoSolution when
/// the global stage finds no corridor (init.message says why, the path is empty); otherwise
/// ExactSolution when the final path passes evaluatePath's success test, Timeout when the time
/// budget ended the run and it does not, ApproximateSolution otherwise.
template <int D>
class SfgmpPlanner {
 public:
  /// \brief A planner on `field` (kept by reference: it must outlive the planner).
  explicit SfgmpPlanner(const OccupancyField<D>& field, const SfgmpOptions<D>& options = {});

  /// \brief Plans from start to goal from the initial path options().init selects.
  /// Throws InvalidArgument when start or goal is not finite or outside field.bounds(), or when
  /// init is Coarse and no coarse planner is installed.
  SfgmpResult<D> solve(const Vec<D>& start, const Vec<D>& goal);
  /// \brief Plans with an initial polyline (N x D; smoothed by GPPath::fromPolyline, then its
  /// ends are moved to start and goal by the boundary conditions).
  SfgmpResult<D> solve(const Vec<D>& start, const Vec<D>& goal, const PointSet<D>& initial);
  /// \brief Plans with an initial GP path as prior mean.
  SfgmpResult<D> solve(const Vec<D>& start, const Vec<D>& goal, const GPPath<D>& initial);

  /// \brief Warm start (replanning): plans from `start` to `goal` on the field as it is now (e.g.
  /// after new scans were inserted), with the rest of `previous`'s GP path as prior mean: from
  /// its point nearest `start` to its end, re-timed to [0, 1], its ends moved to start and goal.
  /// When that prior is collision-free for the footprint it is refined alone; with init Auto or
  /// Global, when it is blocked (the global stage's corridors are then refined beside it) or its
  /// refinement ends in collision (then the corridors alone), the best is kept as in solve(). `changed`, when given, bounds where the field changed since the
  /// lattice was built: the lattice is then updated there only (GlobalPlanner::refresh) instead
  /// of rebuilt. Throws as solve(), and when `previous` has no path.
  SfgmpResult<D> replan(const SfgmpResult<D>& previous, const Vec<D>& start, const Vec<D>& goal,
                        const std::optional<Box<D>>& changed = std::nullopt);

  /// \brief Installs a per-iteration callback (empty: none). With a callback, corridors are
  /// refined one after the other (the callback sees each refinement's iterations in turn).
  void setCallback(SfgmpCallback<D> callback) { callback_ = std::move(callback); }
  /// \brief Installs the coarse planner of Initialisation::Coarse (empty: none).
  void setCoarsePlanner(CoarsePlanner<D> coarse) { coarse_ = std::move(coarse); }
  /// \brief The global stage (created on first use from options().globalStage and bodyPoints; its
  /// lattice is shared through the process-wide cache).
  std::shared_ptr<GlobalPlanner<D>> globalPlanner() const;
  /// \brief Shares a global stage between planners (its options must suit this planner's).
  void setGlobalPlanner(std::shared_ptr<GlobalPlanner<D>> global) { global_ = std::move(global); }
  /// \brief The options (validated at construction).
  const SfgmpOptions<D>& options() const { return options_; }
  /// \brief The field planned on.
  const OccupancyField<D>& field() const { return field_; }

 private:
  struct Start {
    GPPath<D> prior;       // the prior mean SFGMP starts from
    PointSet<D> polyline;  // the starting polyline it was made from (measured in the report)
  };
  SfgmpResult<D> run(const Vec<D>& start, const Vec<D>& goal, GPPath<D> path,
                     std::chrono::steady_clock::time_point t0) const;
  SfgmpResult<D> refineBest(const Vec<D>& start, const Vec<D>& goal, std::vector<Start> starts,
                            InitialisationReport report,
                            std::chrono::steady_clock::time_point t0) const;
  SfgmpResult<D> fromGlobalStage(const Vec<D>& start, const Vec<D>& goal,
                                 std::vector<Start> extra, InitialisationReport report,
                                 std::chrono::steady_clock::time_point t0) const;
  SfgmpResult<D> fromGiven(const Vec<D>& start, const Vec<D>& goal,
                           const std::function<Start()>& make) const;
  bool collisionFree(const PointSet<D>& polyline) const;
  double objective(const GPPath<D>& path, const Vec<D>& start, const Vec<D>& goal) const;

  const OccupancyField<D>& field_;
  SfgmpOptions<D> options_;
  SfgmpCallback<D> callback_;
  CoarsePlanner<D> coarse_;
  mutable std::shared_ptr<GlobalPlanner<D>> global_;
};

/// \brief n body points evenly on a circle (D = 2) or a sphere (D = 3, Fibonacci lattice) of
/// radius r (m), plus the centre when `withCentre`.
template <int D>
std::vector<Vec<D>> discFootprint(double radius, int n = 8, bool withCentre = true);

/// \brief Body points on the boundary of a 2D polygon (vertices M x 2, m, in order) at most
/// `spacing` apart (vertices included), plus the origin when `withCentre`.
std::vector<Vec<2>> polygonFootprint(const PointSet<2>& vertices, double spacing,
                                     bool withCentre = true);

extern template struct SfgmpOptions<2>;
extern template struct SfgmpOptions<3>;
extern template struct SfgmpResult<2>;
extern template struct SfgmpResult<3>;
extern template class SfgmpPlanner<2>;
extern template class SfgmpPlanner<3>;

}  // namespace sfgmp
