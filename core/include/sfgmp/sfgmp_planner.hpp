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

/// \brief The names of Initialisation (options, CLI, Python, `.ini`, JSON): Given and Warm only
/// appear in reports.
template <>
struct EnumNames<Initialisation> {
  static constexpr std::array<std::pair<Initialisation, const char*>, 6> values{{
      {Initialisation::Auto, "auto"},
      {Initialisation::Straight, "straight"},
      {Initialisation::Global, "global"},
      {Initialisation::Coarse, "coarse"},
      {Initialisation::Given, "given"},
      {Initialisation::Warm, "warm"},
  }};
};

/// \brief Everything that configures SfgmpPlanner; every field's meaning, unit and range is in
/// OptionTable<SfgmpOptions<D>> below, from which the CLI options, the Python attributes, the
/// MRPT `.ini` keys and the JSON are generated.
///
/// Objective: U(xi) = U_obs(xi) + lambda U_dyn(xi) (Eq. (4)) with c(x) = the field's occupancy
/// (§III-C-1) and U_dyn = 1/2 int ||xi'||^2 dt (Eq. (6)); with normalizeLambda (the default)
/// U_dyn is that of the path rescaled to unit length, U_dyn / L0^2. How the defaults were
/// chosen, and what the alternatives measured, is in bench/planning/README.md.
///
/// SFGMP is a local optimiser: from a straight line that crosses an obstacle nearly through its
/// centre, the boundary gradients push along the path rather than sideways. Initialisation::Auto
/// (the default) therefore starts from the straight line only when it is collision-free, and
/// otherwise from the corridors of the global stage (global_planner.hpp).
template <int D>
struct SfgmpOptions {
  int batchSize = 20;
  bool sequential = true;
  double stepSize = 0.05;
  double stepDecay = 50;
  double stepDecayPower = 1.0;
  double lambda = 0.25;
  bool normalizeLambda = true;
  double maxStep = 0.1;
  Eigen::Matrix<double, D, D> preconditioner = Eigen::Matrix<double, D, D>::Identity();
  double safeThreshold = 0.6;
  int maxIterations = 300;
  double tolerance = 0.005;
  int toleranceIterations = 10;
  double timeBudget = 0;
  std::uint64_t seed = 0;
  std::vector<Vec<D>> bodyPoints = {Vec<D>::Zero()};
  double observationNoise = 1e-4;
  double boundaryNoise = 1e-12;
  std::optional<Vec<D>> startHeading;
  std::optional<Vec<D>> goalHeading;
  double headingNoise = 1e-6;
  GPPathOptions<D> path;
  int convergenceSamples = 101;
  bool keepBest = true;
  bool recordTrace = true;
  PathMetricsOptions metrics;
  int outputSamples = 0;
  Initialisation init = Initialisation::Auto;
  GlobalPlannerOptions globalStage;
  int threads = 0;

  /// \brief Throws InvalidArgument naming the first option out of range.
  void validate() const;
};

/// \brief The fields of SfgmpOptions: meaning, unit and range.
template <int D>
struct OptionTable<SfgmpOptions<D>> {
  static constexpr const char* name = "SfgmpOptions";
  template <class V>
  static void visit(V&& v) {
    using O = SfgmpOptions<D>;
    v(field("batchSize", &O::batchSize, "", "(t*, u*) samples per iteration (mini-batch)")
          .atLeast(1));
    v(field("sequential", &O::sequential, "",
            "true (Algorithm 1): the GP is conditioned on each moved point before the next "
            "sample is evaluated; false: one joint conditioning on the whole mini-batch"));
    v(field("stepSize", &O::stepSize, "m^2", "eta_0 of Eq. (14), per unit of occupancy gradient")
          .positive());
    v(field("stepDecay", &O::stepDecay, "",
            "eta_n = eta_0 / (1 + n / stepDecay)^stepDecayPower; 0: constant")
          .nonNegative());
    v(field("stepDecayPower", &O::stepDecayPower, "", "exponent of the step-size decay")
          .positive());
    v(field("lambda", &O::lambda, "",
            "weight of U_dyn (Eq. (4)); the update uses +lambda xi'' (see normalizeLambda)")
          .nonNegative());
    v(field("normalizeLambda", &O::normalizeLambda, "",
            "true: lambda weights the U_dyn of the path rescaled to unit length (the update "
            "uses +(lambda / L0^2) xi'', L0 the initial path's length), so one lambda fits "
            "paths of any length; false: the paper's raw lambda"));
    v(field("maxStep", &O::maxStep, "m",
            "largest move of one sample at the initial step size, scaled by eta_n / eta_0 "
            "(gradient clipping, not in the paper); 0: no clipping")
          .nonNegative());
    v(field("preconditioner", &O::preconditioner, "",
            "preconditioner A of Eq. (14) (D x D, symmetric positive definite)"));
    v(field("safeThreshold", &O::safeThreshold, "",
            "P_safe: only samples with occupancy <= P_safe update")
          .inRange(0, 1));
    v(field("maxIterations", &O::maxIterations, "", "upper bound on iterations").nonNegative());
    v(field("tolerance", &O::tolerance, "m",
            "converged when the path moves less than this over the convergence grid ...")
          .nonNegative());
    v(field("toleranceIterations", &O::toleranceIterations, "",
            "... for this many consecutive iterations")
          .atLeast(1));
    v(field("timeBudget", &O::timeBudget, "s", "wall-time budget; 0: none").nonNegative());
    v(field("seed", &O::seed, "", "seeds the mini-batch sampler (same seed, same path)"));
    v(field("bodyPoints", &O::bodyPoints, "m",
            "robot body points u: offsets from the reference point, x(xi, u) = xi + u; "
            "default a point robot {0}"));
    v(field("observationNoise", &O::observationNoise, "m^2",
            "noise variance of the moved-point observations")
          .positive());
    v(field("boundaryNoise", &O::boundaryNoise, "m^2",
            "noise variance of the start and goal observations")
          .positive());
    v(field("startHeading", &O::startHeading, "m per unit t",
            "optional xi'(0), held at every step; none: free"));
    v(field("goalHeading", &O::goalHeading, "m per unit t",
            "optional xi'(1), held at every step; none: free"));
    v(field("headingNoise", &O::headingNoise, "(m per unit t)^2",
            "noise variance of the heading observations")
          .positive());
    v(field("path", &O::path, "", "the GP path: kernel K = k B and the compaction scheme"));
    v(field("convergenceSamples", &O::convergenceSamples, "",
            "uniform t grid for the convergence test and the trace")
          .atLeast(2));
    v(field("keepBest", &O::keepBest, "",
            "return xi_min (Algorithm 1's output): of the iterates, the initial path included, "
            "the one with the lowest objective among those whose convergence grid stays below "
            "metrics.successThreshold (else the lowest max occupancy), when it beats the last "
            "iterate under the dense metrics; needs recordTrace; false: the last iterate"));
    v(field("recordTrace", &O::recordTrace, "",
            "fill the per-iteration trace (its max occupancy costs queries)"));
    v(field("metrics", &O::metrics, "", "the success check of the final path"));
    v(field("outputSamples", &O::outputSamples, "",
            "rows of the output polyline; 0: a spacing of at most min(0.02 m, resolution / 2)")
          .atLeast(2)
          .orZero());
    v(field("init", &O::init, "",
            "initial path of solve(start, goal): auto (the straight line when it is "
            "collision-free, else global), straight, global (the global stage's corridors, "
            "each refined, the best kept) or coarse (needs a coarse planner, e.g. OMPL's)"));
    v(field("globalStage", &O::globalStage, "",
            "the global stage of auto, global and replan (lattice, footprint, k corridors); its "
            "body points are bodyPoints, a negative occupancyWeight becomes 1 / lambda"));
    v(field("threads", &O::threads, "",
            "threads refining the corridors in parallel; 0: one per hardware thread (at most one "
            "per corridor); results do not depend on it")
          .nonNegative());
  }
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
/// Priors from polylines (corridors, coarse paths, given polylines, the rest of a previous path)
/// are GPPath::fromPolyline fits; when the polyline is collision-free for the footprint but its
/// fit is not (a long path with sharp turns: the kernel's length scale is a fraction of the
/// path's duration, so the fit cuts corners through walls, where samples above P_safe never
/// move), the fit's length scale is halved, at most three times, until it is free too, and that
/// run uses the shorter kernel (unless path.supportSize or path.maxTerms fix the basis).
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
