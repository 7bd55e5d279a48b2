/// \file sfgmp_planner.cpp
/// \brief Algorithm 1: stochastic functional gradient motion planning with a GP path.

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
}

template <int D>
SfgmpPlanner<D>::SfgmpPlanner(const OccupancyField<D>& field, const SfgmpOptions<D>& options)
    : field_(field), options_(options) {
  options_.validate();
}

template <int D>
SfgmpResult<D> SfgmpPlanner<D>::solve(const Vec<D>& start, const Vec<D>& goal) {
  detail::checkEndpoint<D>(field_, start, "start");
  detail::checkEndpoint<D>(field_, goal, "goal");
  return run(start, goal, GPPath<D>(start, goal, options_.path));
}

template <int D>
SfgmpResult<D> SfgmpPlanner<D>::solve(const Vec<D>& start, const Vec<D>& goal,
                                      const PointSet<D>& initial) {
  detail::checkEndpoint<D>(field_, start, "start");
  detail::checkEndpoint<D>(field_, goal, "goal");
  return run(start, goal, GPPath<D>::fromPolyline(initial, options_.path));
}

template <int D>
SfgmpResult<D> SfgmpPlanner<D>::solve(const Vec<D>& start, const Vec<D>& goal,
                                      const GPPath<D>& initial) {
  detail::checkEndpoint<D>(field_, start, "start");
  detail::checkEndpoint<D>(field_, goal, "goal");
  return run(start, goal, GPPath<D>::withPriorMean(initial, options_.path));
}

template <int D>
SfgmpResult<D> SfgmpPlanner<D>::run(const Vec<D>& start, const Vec<D>& goal, GPPath<D> path) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto seconds = [](Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
  };
  const SfgmpOptions<D>& o = options_;
  SfgmpResult<D> result;

  const double threshold = o.metrics.successThreshold;
  // An occupied end: no path, and the metrics say how occupied (every path would touch it).
  if (const double p = field_.occupancy(start); p >= threshold) {
    result.metrics.maxOccupancy = p;
    result.status = PlannerStatus::InvalidStart;
    result.gp = std::move(path);
    result.planSeconds = seconds(t0, Clock::now());
    return result;
  }
  if (const double p = field_.occupancy(goal); p >= threshold) {
    result.metrics.maxOccupancy = p;
    result.status = PlannerStatus::InvalidGoal;
    result.gp = std::move(path);
    result.planSeconds = seconds(t0, Clock::now());
    return result;
  }

  // Boundary conditions (start, goal and the optional headings), held at every iteration.
  std::vector<PathObservation<D>> boundary;
  boundary.push_back({0.0, start, o.boundaryNoise, false});
  boundary.push_back({1.0, goal, o.boundaryNoise, false});
  if (o.startHeading) boundary.push_back({0.0, *o.startHeading, o.headingNoise, true});
  if (o.goalHeading) boundary.push_back({1.0, *o.goalHeading, o.headingNoise, true});
  path.condition(boundary);

  // Weight of the smoothness step (SfgmpOptions::normalizeLambda): lambda / L0^2.
  double lambda = o.lambda;
  if (o.normalizeLambda) {
    const double l0 = path.length(std::max(201, o.convergenceSamples));
    if (l0 > 0) lambda /= l0 * l0;
  }

  const Eigen::Matrix<double, D, D> aInv = o.preconditioner.inverse();
  Rng rng = Rng::unmixed(o.seed);
  const int bodies = static_cast<int>(o.bodyPoints.size());

  // Convergence / trace grid, kept up to date incrementally.
  const int q = o.convergenceSamples;
  const Eigen::VectorXd grid = Eigen::VectorXd::LinSpaced(q, 0.0, 1.0);
  PointSet<D> gridValue(q, D), gridD1(q, D), gridD2(q, D), previous(q, D);
  path.evaluateBatch(grid, gridValue, gridD1, gridD2);
  Eigen::VectorXd gridOcc(q);

  std::vector<PathObservation<D>> obs;
  std::vector<Vec<D>> priors;  // xi_n at each observation (already evaluated for the step)
  obs.reserve(static_cast<std::size_t>(o.batchSize) + boundary.size());
  priors.reserve(obs.capacity());
  std::vector<PathObservation<D>> single(1);
  std::vector<Vec<D>> singlePrior(1);
  if (o.recordTrace) result.trace.reserve(static_cast<std::size_t>(o.maxIterations));

  // Objective estimate on the grid (Eqs. (4)-(6)): trapezoid rule of c and lambda ||xi'||^2 / 2.
  const auto gridObjective = [&](double* length) {
    double uobs = 0, udyn = 0, len = 0;
    for (int i = 0; i < q; ++i) {
      const double w = (i == 0 || i == q - 1) ? 0.5 : 1.0;
      uobs += w * gridOcc[i];
      udyn += w * gridD1.row(i).squaredNorm();
      if (i > 0) len += (gridValue.row(i) - gridValue.row(i - 1)).norm();
    }
    if (length) *length = len;
    const double h = 1.0 / (q - 1);
    return uobs * h + lambda * 0.5 * udyn * h;
  };

  // Algorithm 1 outputs xi_min: of the iterates, the initial path included, the one with the
  // lowest objective among those whose grid is below the success threshold (when none is, the
  // lowest maximum occupancy), so a collision-free initial path (e.g. a coarse sampling-based
  // one) is never returned in collision, and a late stochastic step that worsens the path is
  // not returned either. Ranking key: (invalid, objective if valid else max occupancy).
  const auto key = [&](double maxOcc, double objective) {
    return maxOcc < threshold ? std::make_pair(0, objective) : std::make_pair(1, maxOcc);
  };
  field_.occupancyBatch(gridValue, gridOcc);
  std::optional<GPPath<D>> best;
  auto bestKey = key(gridOcc.maxCoeff(), gridObjective(nullptr));
  bool bestIsLast = false;  // xi_min is the latest iterate: nothing to compare at the end
  if (o.keepBest) best = path;

  detail::StopRule stop(o.tolerance, o.toleranceIterations, o.timeBudget);
  double querySum = 0, updateSum = 0;
  int iteration = 0;
  for (; iteration < o.maxIterations; ++iteration) {
    const auto i0 = Clock::now();
    const double eta =
        o.stepDecay > 0 ? o.stepSize / std::pow(1.0 + iteration / o.stepDecay, o.stepDecayPower)
                        : o.stepSize;
    const double maxStep = o.maxStep * (eta / o.stepSize);  // the cap decays with eta
    IterationRecord rec;
    rec.iteration = iteration;
    const int termsBefore = path.numTerms();
    const int compactionsBefore = path.compactions();

    // Stochastic sampling of (t*, u*) and the functional gradient step (Eqs. (14), (16)-(18)).
    obs.clear();
    priors.clear();
    double queryTime = 0;
    for (int b = 0; b < o.batchSize; ++b) {
      const double t = rng.uniform();
      const Vec<D>& u = o.bodyPoints[static_cast<std::size_t>(bodies == 1 ? 0 : rng.index(bodies))];
      Vec<D> xi, d2;
      path.evaluate(t, &xi, nullptr, &d2);
      const Vec<D> x = xi + u;  // x(xi, u) = xi + u, so J = I
      Vec<D> grad;
      const auto q0 = Clock::now();
      const double p = field_.occupancy(x, grad);
      queryTime += seconds(q0, Clock::now());
      if (!(p <= o.safeThreshold) || !grad.allFinite()) continue;
      // grad U_obs = J^T grad c (Eq. (16)); grad U_dyn = -xi'' (Eq. (17)). Descent therefore
      // adds +eta lambda xi''. Eq. (18) prints "+lambda xi''" inside the bracket: that sign
      // would ascend U_dyn, so it is not used.
      Vec<D> step = eta * (aInv * (grad - lambda * d2));
      const double len = step.norm();
      if (maxStep > 0 && len > maxStep) step *= maxStep / len;
      ++rec.accepted;
      if (o.sequential) {
        // Algorithm 1: the GP is updated with each moved point before the next is drawn.
        single[0] = {t, xi - step, o.observationNoise, false};
        singlePrior[0] = xi;
        path.condition(single, singlePrior);
      } else {
        obs.push_back({t, xi - step, o.observationNoise, false});
        priors.push_back(xi);
      }
    }

    // Condition on the (remaining) moved points and the boundary conditions (start and goal
    // at t = 0, 1); the posterior mean is xi_{n+1}.
    obs.insert(obs.end(), boundary.begin(), boundary.end());
    for (const auto& b : boundary) {
      Vec<D> mu;
      if (b.derivative)
        path.evaluate(b.t, nullptr, &mu);
      else
        path.evaluate(b.t, &mu);
      priors.push_back(mu);
    }
    path.condition(obs, priors);
    previous = gridValue;
    if (path.compactions() != compactionsBefore) {
      path.evaluateBatch(grid, gridValue, gridD1, gridD2);
    } else {
      path.accumulateTerms(grid, termsBefore, gridValue, &gridD1, &gridD2);
    }
    rec.change = (gridValue - previous).rowwise().norm().maxCoeff();

    rec.terms = path.numTerms();
    if (o.recordTrace) {
      const auto q0 = Clock::now();
      field_.occupancyBatch(gridValue, gridOcc);
      queryTime += seconds(q0, Clock::now());
      rec.maxOccupancy = gridOcc.maxCoeff();
      rec.objective = gridObjective(&rec.length);
    }
    const double updateTime = seconds(i0, Clock::now()) - queryTime;
    rec.querySeconds = queryTime;
    rec.updateSeconds = updateTime;
    querySum += queryTime;
    updateSum += updateTime;
    rec.elapsedSeconds = seconds(t0, Clock::now());
    if (o.recordTrace) result.trace.push_back(rec);
    if (callback_) callback_(rec, path);
    if (o.keepBest && o.recordTrace) {
      const auto k = key(rec.maxOccupancy, rec.objective);
      bestIsLast = k < bestKey;
      if (bestIsLast) {
        bestKey = k;
        best = path;
      }
    }

    if (stop.update(rec.change, rec.elapsedSeconds)) {
      ++iteration;
      break;
    }
  }
  result.converged = stop.converged();

  result.iterations = iteration;
  result.meanQuerySeconds = iteration > 0 ? querySum / iteration : 0.0;
  result.meanUpdateSeconds = iteration > 0 ? updateSum / iteration : 0.0;
  const int n = detail::outputRows<D>(field_, o.outputSamples, gridValue);
  result.path = path.polyline(n);
  result.metrics = evaluatePath<D>(field_, result.path, start, goal, o.metrics);
  if (best && !bestIsLast) {
    // The final iterate against xi_min, both measured densely: success first, then the lower
    // objective (both succeed) or the lower maximum occupancy (both fail).
    PointSet<D> bestPath = best->polyline(n);
    const PathMetrics bestMetrics = evaluatePath<D>(field_, bestPath, start, goal, o.metrics);
    const double lastObjective =
        result.trace.empty() ? bestKey.second : result.trace.back().objective;
    bool better;
    if (bestMetrics.success != result.metrics.success)
      better = bestMetrics.success;
    else if (bestMetrics.success)
      better = bestKey.first == 0 && bestKey.second < lastObjective;
    else
      better = bestMetrics.maxOccupancy < result.metrics.maxOccupancy;
    if (better) {
      result.path = std::move(bestPath);
      result.metrics = bestMetrics;
      path = std::move(*best);
    }
  }
  result.gp = std::move(path);
  result.status = detail::finalStatus(result.metrics.success, stop.timedOut());
  result.planSeconds = seconds(t0, Clock::now());
  return result;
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
template class SfgmpPlanner<2>;
template class SfgmpPlanner<3>;
template std::vector<Vec<2>> discFootprint<2>(double, int, bool);
template std::vector<Vec<3>> discFootprint<3>(double, int, bool);

}  // namespace sfgmp
