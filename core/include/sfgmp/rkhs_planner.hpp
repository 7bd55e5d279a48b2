#pragma once
/// \file rkhs_planner.hpp
/// \brief The RKHS functional-gradient planner of Marinho, Boots, Dragan, Byravan, Gordon &
/// Srinivasa, "Functional gradient motion planning in reproducing kernel Hilbert spaces"
/// (RSS 2016): the baseline of the SFGMP paper's §IV-A (Figs. 1 and 3).

#include "sfgmp/gp_path.hpp"
#include "sfgmp/occupancy_field.hpp"
#include "sfgmp/path_metrics.hpp"
#include "sfgmp/planner_status.hpp"

#include <functional>
#include <vector>

namespace sfgmp {

/// \brief Options of RkhsPlanner.
///
/// Path: xi(t) = start + t (goal - start) + sum_{i=1..N} K0(t, t_i) a_i with N support times
/// t_i = i / (N + 1) fixed a priori, a_i in R^D. K0(t, s) = k(t, s) - k(t, E) k(E, E)^{-1}
/// k(E, s), E = {0, 1}, is the kernel of the subspace of functions vanishing at t = 0, 1: it
/// is the projection of the functional gradient onto the endpoint constraints, so start and
/// goal are held exactly.
/// Objective: U(xi) = U_obs(xi) + lambda / 2 ||xi - line||_H^2 with
/// U_obs = 1/N sum_i sum_u c(xi(t_i) + u) / |u| (the integral reduce on the support times).
/// Update (functional gradient descent in the RKHS):
///   xi_{n+1} = xi_n - eta (grad U_obs(xi_n) + lambda (xi_n - line)),
///   grad U_obs(xi_n)(.) = 1/N sum_i K0(., t_i) J^T grad c(x(xi_n(t_i), u)),
/// i.e. a_i <- (1 - eta lambda) a_i - eta / N sum_u grad c(xi_n(t_i) + u) / |u|.
template <int D>
struct RkhsOptions {
  int supportPoints = 50;
  PathKernel kernel;
  double stepSize = 2.0;
  double lambda = 0.05;
  int maxIterations = 500;
  double tolerance = 1e-4;
  int toleranceIterations = 5;
  double safeThreshold = 1.0;
  double timeBudget = 0;
  std::vector<Vec<D>> bodyPoints = {Vec<D>::Zero()};
  int convergenceSamples = 101;
  bool recordTrace = true;
  PathMetricsOptions metrics;
  int outputSamples = 0;

  /// \brief Throws InvalidArgument naming the first option out of range.
  void validate() const;
};

/// \brief The fields of RkhsOptions: meaning, unit and range.
template <int D>
struct OptionTable<RkhsOptions<D>> {
  static constexpr const char* name = "RkhsOptions";
  template <class V>
  static void visit(V&& v) {
    using O = RkhsOptions<D>;
    v(field("supportPoints", &O::supportPoints, "", "N fixed support times (the paper: 5 to 200)")
          .atLeast(1));
    v(field("kernel", &O::kernel, "", "the RKHS kernel k over path time"));
    v(field("stepSize", &O::stepSize, "m^2", "eta of the update, per unit of cost gradient")
          .positive());
    v(field("lambda", &O::lambda, "", "weight of the RKHS-norm regulariser towards the line")
          .nonNegative());
    v(field("maxIterations", &O::maxIterations, "", "upper bound on iterations").nonNegative());
    v(field("tolerance", &O::tolerance, "m",
            "converged when the path moves less than this over the convergence grid ...")
          .nonNegative());
    v(field("toleranceIterations", &O::toleranceIterations, "",
            "... for this many consecutive iterations")
          .atLeast(1));
    v(field("safeThreshold", &O::safeThreshold, "",
            "support points whose occupancy exceeds this give no update (1: every point updates)")
          .inRange(0, 1));
    v(field("timeBudget", &O::timeBudget, "s", "wall-time budget; 0: none").nonNegative());
    v(field("bodyPoints", &O::bodyPoints, "m", "robot body points u (offsets, m)"));
    v(field("convergenceSamples", &O::convergenceSamples, "",
            "uniform t grid for the convergence test and the trace")
          .atLeast(2));
    v(field("recordTrace", &O::recordTrace, "", "fill the per-iteration trace"));
    v(field("metrics", &O::metrics, "", "the success check of the final path"));
    v(field("outputSamples", &O::outputSamples, "",
            "rows of the output polyline; 0: a spacing of at most min(0.02 m, resolution / 2)")
          .atLeast(2)
          .orZero());
  }
};

/// \brief Result of RkhsPlanner::solve.
template <int D>
struct RkhsResult : PlannerResult<D> {
  Eigen::VectorXd supportTimes;  ///< t_i (N)
  PointSet<D> coefficients;      ///< a_i (N x D)
  bool converged = false;        ///< the tolerance test was met
};

/// \brief Called after every iteration with its record and the path on the convergence grid.
template <int D>
using RkhsCallback = std::function<void(const IterationRecord&, const PointSet<D>&)>;

/// \brief Functional gradient descent in an RKHS with a fixed support (Marinho et al. 2016).
///
/// Deterministic (no random choices). Status as SfgmpPlanner: InvalidStart / InvalidGoal when
/// p(start) / p(goal) >= 0.5; else ExactSolution when the final path passes evaluatePath's
/// success test, Timeout when the budget ended the run and it does not, ApproximateSolution
/// otherwise.
template <int D>
class RkhsPlanner {
 public:
  /// \brief A planner on `field` (kept by reference: it must outlive the planner).
  explicit RkhsPlanner(const OccupancyField<D>& field, const RkhsOptions<D>& options = {});

  /// \brief Plans from start to goal. Throws InvalidArgument when start or goal is not finite
  /// or outside field.bounds().
  RkhsResult<D> solve(const Vec<D>& start, const Vec<D>& goal);

  /// \brief Installs a per-iteration callback (empty: none).
  void setCallback(RkhsCallback<D> callback) { callback_ = std::move(callback); }
  /// \brief The options (validated at construction).
  const RkhsOptions<D>& options() const { return options_; }
  /// \brief The field planned on.
  const OccupancyField<D>& field() const { return field_; }

 private:
  const OccupancyField<D>& field_;
  RkhsOptions<D> options_;
  RkhsCallback<D> callback_;
};

extern template struct RkhsOptions<2>;
extern template struct RkhsOptions<3>;
extern template class RkhsPlanner<2>;
extern template class RkhsPlanner<3>;

}  // namespace sfgmp
