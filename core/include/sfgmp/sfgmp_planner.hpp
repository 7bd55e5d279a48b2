#pragma once
/// \file sfgmp_planner.hpp
/// \brief SFGMP: stochastic functional gradient motion planning with a GP path on an occupancy
/// field (Francis, Ott & Ramos, ICRA 2017, §III-C, Algorithm 1).

#include "sfgmp/gp_path.hpp"
#include "sfgmp/occupancy_field.hpp"
#include "sfgmp/path_metrics.hpp"
#include "sfgmp/planner_status.hpp"

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

namespace sfgmp {

/// \brief Everything that configures SfgmpPlanner; every field's meaning, unit and range is in
/// OptionTable<SfgmpOptions<D>> below, from which the CLI options, the Python attributes, the
/// MRPT `.ini` keys and the JSON are generated.
///
/// Objective: U(xi) = U_obs(xi) + lambda U_dyn(xi) (Eq. (4)) with c(x) = the field's occupancy
/// (§III-C-1) and U_dyn = 1/2 int ||xi'||^2 dt (Eq. (6)); with normalizeLambda (the default)
/// U_dyn is that of the path rescaled to unit length, U_dyn / L0^2. How the defaults were
/// chosen, and what the alternatives measured, is in bench/planning/README.md.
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
  }
};

/// \brief Result of SfgmpPlanner::solve: the common result plus the GP path itself.
template <int D>
struct SfgmpResult : PlannerResult<D> {
  GPPath<D> gp;            ///< the optimised path, queryable at any t in [0, 1]
  bool converged = false;  ///< the tolerance test was met (not just max iterations / budget)
  double meanQuerySeconds = 0;   ///< mean per-iteration time in field queries (s)
  double meanUpdateSeconds = 0;  ///< mean per-iteration time in the GP update (s)
};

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
/// Status: InvalidStart / InvalidGoal when p(start) / p(goal) >= 0.5 (no path); otherwise
/// ExactSolution when the final path passes evaluatePath's success test, Timeout when the time
/// budget ended the run and it does not, ApproximateSolution otherwise.
template <int D>
class SfgmpPlanner {
 public:
  /// \brief A planner on `field` (kept by reference: it must outlive the planner).
  explicit SfgmpPlanner(const OccupancyField<D>& field, const SfgmpOptions<D>& options = {});

  /// \brief Plans from start to goal; the prior mean is the straight line.
  /// Throws InvalidArgument when start or goal is not finite or outside field.bounds().
  SfgmpResult<D> solve(const Vec<D>& start, const Vec<D>& goal);
  /// \brief Plans with an initial polyline (N x D; smoothed by GPPath::fromPolyline, then its
  /// ends are moved to start and goal by the boundary conditions).
  SfgmpResult<D> solve(const Vec<D>& start, const Vec<D>& goal, const PointSet<D>& initial);
  /// \brief Plans with an initial GP path as prior mean.
  SfgmpResult<D> solve(const Vec<D>& start, const Vec<D>& goal, const GPPath<D>& initial);

  /// \brief Installs a per-iteration callback (empty: none).
  void setCallback(SfgmpCallback<D> callback) { callback_ = std::move(callback); }
  /// \brief The options (validated at construction).
  const SfgmpOptions<D>& options() const { return options_; }
  /// \brief The field planned on.
  const OccupancyField<D>& field() const { return field_; }

 private:
  SfgmpResult<D> run(const Vec<D>& start, const Vec<D>& goal, GPPath<D> path);

  const OccupancyField<D>& field_;
  SfgmpOptions<D> options_;
  SfgmpCallback<D> callback_;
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
extern template class SfgmpPlanner<2>;
extern template class SfgmpPlanner<3>;

}  // namespace sfgmp
