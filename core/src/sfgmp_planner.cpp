/// \file sfgmp_planner.cpp
/// \brief Algorithm 1: stochastic functional gradient motion planning with a GP path (one run
/// from a prior mean); the options and the robot footprints. Where the prior mean comes from:
/// sfgmp_initialisation.cpp.

#include "sfgmp/sfgmp_planner.hpp"

#include <optional>

#include "sfgmp/random.hpp"

#include "planner_common.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <utility>

namespace sfgmp {

template <int D>
void SfgmpOptions<D>::validate() const {
  validateFields(*this);
  detail::checkSpd<D>(preconditioner, "SfgmpOptions::preconditioner");
  detail::checkBodyPoints<D>(bodyPoints, "SfgmpOptions::bodyPoints");
  path.validate();
  // The table accepts every Initialisation name; Given and Warm only describe results.
  if (init != Initialisation::Auto && init != Initialisation::Straight &&
      init != Initialisation::Global && init != Initialisation::Coarse)
    throw InvalidArgument("SfgmpOptions::init must be auto, straight, global or coarse, got " +
                          toString(init));
}

namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

/// One run of Algorithm 1 from a prior mean: the state its iterations share, and its seams
/// (boundary conditions, the convergence grid, one iteration, xi_min, the output).
template <int D>
class Optimisation {
 public:
  Optimisation(const OccupancyField<D>& field, const SfgmpOptions<D>& options,
               const SfgmpCallback<D>& callback, const Vec<D>& start, const Vec<D>& goal,
               GPPath<D> path, Clock::time_point t0)
      : field_(field),
        o_(options),
        callback_(callback),
        start_(start),
        goal_(goal),
        path_(std::move(path)),
        t0_(t0),
        threshold_(options.metrics.successThreshold),
        rng_(Rng::unmixed(options.seed)),
        stop_(options.tolerance, options.toleranceIterations, options.timeBudget) {}

  SfgmpResult<D> run() {
    if (const auto status = occupiedEndpoint()) {
      result_.status = *status;
      result_.gp = std::move(path_);
      result_.planSeconds = seconds(t0_, Clock::now());
      return std::move(result_);
    }
    holdBoundary();
    initialiseGrid();
    int iteration = 0;
    for (; iteration < o_.maxIterations; ++iteration) {
      const IterationRecord rec = iterate(iteration);
      if (stop_.update(rec.change, rec.elapsedSeconds)) {
        ++iteration;
        break;
      }
    }
    return finish(iteration);
  }

 private:
  using Key = std::pair<int, double>;

  /// InvalidStart / InvalidGoal when an end is occupied (no path).
  /// An occupied end: no path, and the metrics say how occupied (every path would touch it).
  std::optional<PlannerStatus> occupiedEndpoint() {
    if (const double p = field_.occupancy(start_); p >= threshold_) {
      result_.metrics.maxOccupancy = p;
      return PlannerStatus::InvalidStart;
    }
    if (const double p = field_.occupancy(goal_); p >= threshold_) {
      result_.metrics.maxOccupancy = p;
      return PlannerStatus::InvalidGoal;
    }
    return std::nullopt;
  }

  /// Boundary conditions (start, goal and the optional headings), held at every iteration, and
  /// the weight of the smoothness step (SfgmpOptions::normalizeLambda): lambda / L0^2.
  void holdBoundary() {
    boundary_.push_back({0.0, start_, o_.boundaryNoise, false});
    boundary_.push_back({1.0, goal_, o_.boundaryNoise, false});
    if (o_.startHeading) boundary_.push_back({0.0, *o_.startHeading, o_.headingNoise, true});
    if (o_.goalHeading) boundary_.push_back({1.0, *o_.goalHeading, o_.headingNoise, true});
    path_.condition(boundary_);
    lambda_ = o_.lambda;
    if (o_.normalizeLambda) {
      const double l0 = path_.length(std::max(201, o_.convergenceSamples));
      if (l0 > 0) lambda_ /= l0 * l0;
    }
    aInv_ = o_.preconditioner.inverse();
  }

  /// The convergence / trace grid (kept up to date incrementally) and xi_min's first
  /// candidate: the initial path itself.
  void initialiseGrid() {
    const int q = o_.convergenceSamples;
    grid_ = Eigen::VectorXd::LinSpaced(q, 0.0, 1.0);
    gridValue_.resize(q, D);
    gridD1_.resize(q, D);
    gridD2_.resize(q, D);
    previous_.resize(q, D);
    path_.evaluateBatch(grid_, gridValue_, gridD1_, gridD2_);
    gridOcc_.resize(q);
    obs_.reserve(static_cast<std::size_t>(o_.batchSize) + boundary_.size());
    priors_.reserve(obs_.capacity());
    single_.resize(1);
    singlePrior_.resize(1);
    if (o_.recordTrace) result_.trace.reserve(static_cast<std::size_t>(o_.maxIterations));
    field_.occupancyBatch(gridValue_, gridOcc_);
    bestKey_ = key(gridOcc_.maxCoeff(), gridObjective(nullptr));
    if (o_.keepBest) best_ = path_;
  }

  /// Objective estimate on the grid (Eqs. (4)-(6)): trapezoid rule of c and lambda ||xi'||^2 / 2.
  double gridObjective(double* length) const {
    const int q = o_.convergenceSamples;
    double uobs = 0, udyn = 0, len = 0;
    for (int i = 0; i < q; ++i) {
      const double w = (i == 0 || i == q - 1) ? 0.5 : 1.0;
      uobs += w * gridOcc_[i];
      udyn += w * gridD1_.row(i).squaredNorm();
      if (i > 0) len += (gridValue_.row(i) - gridValue_.row(i - 1)).norm();
    }
    if (length) *length = len;
    const double h = 1.0 / (q - 1);
    return uobs * h + lambda_ * 0.5 * udyn * h;
  }

  // Algorithm 1 outputs xi_min: of the iterates, the initial path included, the one with the
  // lowest objective among those whose grid is below the success threshold (when none is, the
  // lowest maximum occupancy), so a collision-free initial path (e.g. a corridor of the global
  // stage) is never returned in collision, and a late stochastic step that worsens the path is
  // not returned either. Ranking key: (invalid, objective if valid else max occupancy).
  Key key(double maxOcc, double objective) const {
    return maxOcc < threshold_ ? std::make_pair(0, objective) : std::make_pair(1, maxOcc);
  }

  /// Stochastic sampling of (t*, u*) and the functional gradient step (Eqs. (14), (16)-(18));
  /// returns the time spent in field queries.
  double sampleAndStep(double eta, double maxStep, IterationRecord& rec) {
    const int bodies = static_cast<int>(o_.bodyPoints.size());
    obs_.clear();
    priors_.clear();
    double queryTime = 0;
    for (int b = 0; b < o_.batchSize; ++b) {
      const double t = rng_.uniform();
      const Vec<D>& u =
          o_.bodyPoints[static_cast<std::size_t>(bodies == 1 ? 0 : rng_.index(bodies))];
      Vec<D> xi, d2;
      path_.evaluate(t, &xi, nullptr, &d2);
      const Vec<D> x = xi + u;  // x(xi, u) = xi + u, so J = I
      Vec<D> grad;
      const auto q0 = Clock::now();
      const double p = field_.occupancy(x, grad);
      queryTime += seconds(q0, Clock::now());
      if (!(p <= o_.safeThreshold) || !grad.allFinite()) continue;
      // grad U_obs = J^T grad c (Eq. (16)); grad U_dyn = -xi'' (Eq. (17)). Descent therefore
      // adds +eta lambda xi''. Eq. (18) prints "+lambda xi''" inside the bracket: that sign
      // would ascend U_dyn, so it is not used.
      Vec<D> step = eta * (aInv_ * (grad - lambda_ * d2));
      const double len = step.norm();
      if (maxStep > 0 && len > maxStep) step *= maxStep / len;
      ++rec.accepted;
      if (o_.sequential) {
        // Algorithm 1: the GP is updated with each moved point before the next is drawn.
        single_[0] = {t, xi - step, o_.observationNoise, false};
        singlePrior_[0] = xi;
        path_.condition(single_, singlePrior_);
      } else {
        obs_.push_back({t, xi - step, o_.observationNoise, false});
        priors_.push_back(xi);
      }
    }
    return queryTime;
  }

  /// Conditions on the (remaining) moved points and the boundary conditions (start and goal at
  /// t = 0, 1); the posterior mean is xi_{n+1}. Then brings the grid up to date; returns the
  /// path's largest move on it.
  double conditionAndUpdateGrid(int termsBefore, int compactionsBefore) {
    obs_.insert(obs_.end(), boundary_.begin(), boundary_.end());
    for (const auto& b : boundary_) {
      Vec<D> mu;
      if (b.derivative)
        path_.evaluate(b.t, nullptr, &mu);
      else
        path_.evaluate(b.t, &mu);
      priors_.push_back(mu);
    }
    path_.condition(obs_, priors_);
    previous_ = gridValue_;
    // xi'' on the grid is never read (the objective needs xi and xi' only): not accumulated.
    if (path_.compactions() != compactionsBefore) {
      path_.evaluateBatch(grid_, gridValue_, gridD1_, gridD2_);
    } else {
      path_.accumulateTerms(grid_, termsBefore, gridValue_, &gridD1_, nullptr);
    }
    return (gridValue_ - previous_).rowwise().norm().maxCoeff();
  }

  /// xi_min so far (see key()).
  void keepIfBest(const IterationRecord& rec) {
    if (!o_.keepBest || !o_.recordTrace) return;
    const Key k = key(rec.maxOccupancy, rec.objective);
    bestIsLast_ = k < bestKey_;
    if (bestIsLast_) {
      bestKey_ = k;
      best_ = path_;
    }
  }

  /// One iteration of Algorithm 1 with its record (traced, passed to the callback).
  IterationRecord iterate(int iteration) {
    const auto i0 = Clock::now();
    const double eta = o_.stepDecay > 0
                           ? o_.stepSize / std::pow(1.0 + iteration / o_.stepDecay, o_.stepDecayPower)
                           : o_.stepSize;
    const double maxStep = o_.maxStep * (eta / o_.stepSize);  // the cap decays with eta
    IterationRecord rec;
    rec.iteration = iteration;
    const int termsBefore = path_.numTerms();
    const int compactionsBefore = path_.compactions();
    double queryTime = sampleAndStep(eta, maxStep, rec);
    rec.change = conditionAndUpdateGrid(termsBefore, compactionsBefore);
    rec.terms = path_.numTerms();
    if (o_.recordTrace) {
      const auto q0 = Clock::now();
      field_.occupancyBatch(gridValue_, gridOcc_);
      queryTime += seconds(q0, Clock::now());
      rec.maxOccupancy = gridOcc_.maxCoeff();
      rec.objective = gridObjective(&rec.length);
    }
    const double updateTime = seconds(i0, Clock::now()) - queryTime;
    rec.querySeconds = queryTime;
    rec.updateSeconds = updateTime;
    querySum_ += queryTime;
    updateSum_ += updateTime;
    rec.elapsedSeconds = seconds(t0_, Clock::now());
    if (o_.recordTrace) result_.trace.push_back(rec);
    if (callback_) callback_(rec, path_);
    keepIfBest(rec);
    return rec;
  }

  /// The output: the final iterate or xi_min, measured densely; status and timings.
  SfgmpResult<D> finish(int iteration) {
    result_.converged = stop_.converged();
    result_.iterations = iteration;
    result_.meanQuerySeconds = iteration > 0 ? querySum_ / iteration : 0.0;
    result_.meanUpdateSeconds = iteration > 0 ? updateSum_ / iteration : 0.0;
    const int n = detail::outputRows<D>(field_, o_.outputSamples, gridValue_);
    result_.path = path_.polyline(n);
    result_.metrics = evaluatePath<D>(field_, result_.path, start_, goal_, o_.metrics);
    if (best_ && !bestIsLast_) {
      // The final iterate against xi_min, both measured densely: success first, then the lower
      // objective (both succeed) or the lower maximum occupancy (both fail).
      PointSet<D> bestPath = best_->polyline(n);
      const PathMetrics bestMetrics = evaluatePath<D>(field_, bestPath, start_, goal_, o_.metrics);
      const double lastObjective =
          result_.trace.empty() ? bestKey_.second : result_.trace.back().objective;
      bool better;
      if (bestMetrics.success != result_.metrics.success)
        better = bestMetrics.success;
      else if (bestMetrics.success)
        better = bestKey_.first == 0 && bestKey_.second < lastObjective;
      else
        better = bestMetrics.maxOccupancy < result_.metrics.maxOccupancy;
      if (better) {
        result_.path = std::move(bestPath);
        result_.metrics = bestMetrics;
        path_ = std::move(*best_);
      }
    }
    result_.gp = std::move(path_);
    result_.status = detail::finalStatus(result_.metrics.success, stop_.timedOut());
    result_.planSeconds = seconds(t0_, Clock::now());
    return std::move(result_);
  }

  const OccupancyField<D>& field_;
  const SfgmpOptions<D>& o_;
  const SfgmpCallback<D>& callback_;
  const Vec<D> start_, goal_;
  GPPath<D> path_;
  const Clock::time_point t0_;
  const double threshold_;
  Rng rng_;
  detail::StopRule stop_;
  std::vector<PathObservation<D>> boundary_;
  double lambda_ = 0;
  Eigen::Matrix<double, D, D> aInv_;
  // Convergence / trace grid.
  Eigen::VectorXd grid_;
  PointSet<D> gridValue_, gridD1_, gridD2_, previous_;
  Eigen::VectorXd gridOcc_;
  // Grow-only scratch of an iteration.
  std::vector<PathObservation<D>> obs_;
  std::vector<Vec<D>> priors_;  // xi_n at each observation (already evaluated for the step)
  std::vector<PathObservation<D>> single_;
  std::vector<Vec<D>> singlePrior_;
  // xi_min.
  std::optional<GPPath<D>> best_;
  Key bestKey_{1, 0.0};
  bool bestIsLast_ = false;  // xi_min is the latest iterate: nothing to compare at the end
  double querySum_ = 0, updateSum_ = 0;
  SfgmpResult<D> result_;
};

}  // namespace

template <int D>
SfgmpPlanner<D>::SfgmpPlanner(const OccupancyField<D>& field, const SfgmpOptions<D>& options)
    : field_(field), options_(options) {
  options_.validate();
}

template <int D>
SfgmpResult<D> SfgmpPlanner<D>::run(const Vec<D>& start, const Vec<D>& goal, GPPath<D> path,
                                    Clock::time_point t0) const {
  return Optimisation<D>(field_, options_, callback_, start, goal, std::move(path), t0).run();
}

template <int D>
std::vector<Vec<D>> discFootprint(double radius, int n, bool withCentre) {
  if (!(radius > 0) || !std::isfinite(radius))
    throw InvalidArgument("discFootprint: radius must be positive, got " + std::to_string(radius));
  if (n < 1) throw InvalidArgument("discFootprint: n must be >= 1, got " + std::to_string(n));
  std::vector<Vec<D>> out;
  if (withCentre) out.push_back(Vec<D>::Zero());
  const double pi = 3.14159265358979323846;
  for (int i = 0; i < n; ++i) {
    Vec<D> u = Vec<D>::Zero();
    if constexpr (D == 2) {
      const double a = 2.0 * pi * i / n;
      u << std::cos(a), std::sin(a);
    } else {
      // Fibonacci lattice on the sphere.
      const double z = n == 1 ? 0.0 : 1.0 - 2.0 * (i + 0.5) / n;
      const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
      const double a = pi * (3.0 - std::sqrt(5.0)) * i;
      u << r * std::cos(a), r * std::sin(a), z;
    }
    out.push_back(radius * u);
  }
  return out;
}

std::vector<Vec<2>> polygonFootprint(const PointSet<2>& vertices, double spacing,
                                     bool withCentre) {
  if (vertices.rows() < 3)
    throw InvalidArgument("polygonFootprint: a polygon needs at least 3 vertices, got " +
                          std::to_string(vertices.rows()));
  if (!vertices.allFinite()) throw InvalidArgument("polygonFootprint: non-finite vertex");
  if (!(spacing > 0) || !std::isfinite(spacing))
    throw InvalidArgument("polygonFootprint: spacing must be positive, got " +
                          std::to_string(spacing));
  std::vector<Vec<2>> out;
  if (withCentre) out.push_back(Vec<2>::Zero());
  const Eigen::Index m = vertices.rows();
  for (Eigen::Index i = 0; i < m; ++i) {
    const Vec<2> a = vertices.row(i).transpose();
    const Vec<2> b = vertices.row((i + 1) % m).transpose();
    const int pieces = std::max(1, static_cast<int>(std::ceil((b - a).norm() / spacing)));
    for (int k = 0; k < pieces; ++k) out.push_back(a + (b - a) * (static_cast<double>(k) / pieces));
  }
  return out;
}

template struct SfgmpOptions<2>;
template struct SfgmpOptions<3>;
// The class itself is instantiated in sfgmp_initialisation.cpp; the members defined here:
template SfgmpPlanner<2>::SfgmpPlanner(const OccupancyField<2>&, const SfgmpOptions<2>&);
template SfgmpPlanner<3>::SfgmpPlanner(const OccupancyField<3>&, const SfgmpOptions<3>&);
template SfgmpResult<2> SfgmpPlanner<2>::run(const Vec<2>&, const Vec<2>&, GPPath<2>,
                                             Clock::time_point) const;
template SfgmpResult<3> SfgmpPlanner<3>::run(const Vec<3>&, const Vec<3>&, GPPath<3>,
                                             Clock::time_point) const;
template std::vector<Vec<2>> discFootprint<2>(double, int, bool);
template std::vector<Vec<3>> discFootprint<3>(double, int, bool);

}  // namespace sfgmp
