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

/// \brief Everything that configures SfgmpPlanner (one struct; the Python bindings expose the
/// same fields under the same names).
///
/// Objective: U(xi) = U_obs(xi) + lambda U_dyn(xi) (Eq. (4)) with c(x) = the field's occupancy
/// (§III-C-1) and U_dyn = 1/2 int ||xi'||^2 dt (Eq. (6)); with normalizeLambda (the default)
/// U_dyn is that of the path rescaled to unit length, U_dyn / L0^2.
///
/// The defaults suit building-sized maps and paths of 5-35 m (how they were chosen, and what
/// other values do: bench/README.md).
/// Known limitation (shared with the RKHS baseline and any local optimiser): when the initial
/// path crosses an obstacle nearly through its centre, or a block of rooms whose inside is
/// above P_safe, the boundary gradients push along the path rather than sideways and the run
/// can end in collision (ApproximateSolution); give it a coarse initial path (§III-C-2; the OMPL
/// plugin's coarsePath, `sfgmp plan --init coarse`).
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

  /// \brief Throws InvalidArgument naming the first option out of range.
  void validate() const;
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
