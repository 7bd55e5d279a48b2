/// \file rkhs_planner.cpp
/// \brief Functional gradient motion planning in an RKHS with a fixed support (Marinho et al.
/// 2016), the baseline of §IV-A.

#include "sfgmp/rkhs_planner.hpp"

#include "planner_common.hpp"

#include <Eigen/LU>

#include <chrono>
#include <cmath>

namespace sfgmp {

template <int D>
void RkhsOptions<D>::validate() const {
  validateFields(*this);
  detail::checkBodyPoints<D>(bodyPoints, "RkhsOptions::bodyPoints");
}

template <int D>
RkhsPlanner<D>::RkhsPlanner(const OccupancyField<D>& field, const RkhsOptions<D>& options)
    : field_(field), options_(options) {
  options_.validate();
}

namespace {

// K0(t, s) = k(t, s) - k(t, E) k(E, E)^{-1} k(E, s), E = {0, 1}: the kernel of the subspace of
// H that vanishes at both ends.
struct EndpointKernel {
  PathKernel k;
  Eigen::Matrix2d eInv;
  explicit EndpointKernel(const PathKernel& kernel) : k(kernel) {
    Eigen::Matrix2d e;
    e << k(0, 0), k(0, 1), k(1, 0), k(1, 1);
    eInv = e.inverse();
  }
  double operator()(double t, double s) const {
    const Eigen::Vector2d a(k(t, 0), k(t, 1));
    const Eigen::Vector2d b(k(0, s), k(1, s));
    return k(t, s) - a.dot(eInv * b);
  }
  Eigen::MatrixXd matrix(const Eigen::VectorXd& t, const Eigen::VectorXd& s) const {
    Eigen::MatrixXd m(t.size(), s.size());
    for (Eigen::Index i = 0; i < t.size(); ++i)
      for (Eigen::Index j = 0; j < s.size(); ++j) m(i, j) = (*this)(t[i], s[j]);
    return m;
  }
};

template <int D>
void linePoints(const Eigen::VectorXd& t, const Vec<D>& a, const Vec<D>& b, PointSet<D>& out) {
  out.resize(t.size(), D);
  for (Eigen::Index i = 0; i < t.size(); ++i) out.row(i) = (a + t[i] * (b - a)).transpose();
}

}  // namespace

template <int D>
RkhsResult<D> RkhsPlanner<D>::solve(const Vec<D>& start, const Vec<D>& goal) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto seconds = [](Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
  };
  detail::checkEndpoint<D>(field_, start, "start");
  detail::checkEndpoint<D>(field_, goal, "goal");
  const RkhsOptions<D>& o = options_;
  RkhsResult<D> result;
  const int n = o.supportPoints;
  result.supportTimes.resize(n);
  for (int i = 0; i < n; ++i) result.supportTimes[i] = static_cast<double>(i + 1) / (n + 1);
  result.coefficients = PointSet<D>::Zero(n, D);
  const double threshold = o.metrics.successThreshold;
  // An occupied end: no path, and the metrics say how occupied (every path would touch it).
  if (const double p = field_.occupancy(start); p >= threshold) {
    result.metrics.maxOccupancy = p;
    result.status = PlannerStatus::InvalidStart;
    result.planSeconds = seconds(t0, Clock::now());
    return result;
  }
  if (const double p = field_.occupancy(goal); p >= threshold) {
    result.metrics.maxOccupancy = p;
    result.status = PlannerStatus::InvalidGoal;
    result.planSeconds = seconds(t0, Clock::now());
    return result;
  }

  const EndpointKernel k0(o.kernel);
  const Eigen::VectorXd& ts = result.supportTimes;
  const int q = o.convergenceSamples;
  const Eigen::VectorXd grid = Eigen::VectorXd::LinSpaced(q, 0.0, 1.0);
  const Eigen::MatrixXd kss = k0.matrix(ts, ts);    // N x N
  const Eigen::MatrixXd kgs = k0.matrix(grid, ts);  // Q x N
  PointSet<D> lineS, lineG;
  linePoints<D>(ts, start, goal, lineS);
  linePoints<D>(grid, start, goal, lineG);

  PointSet<D>& a = result.coefficients;
  PointSet<D> xs(n, D), grad(n, D), gridValue = lineG, previous(q, D), x(n, D),
      g(n, D);
  Eigen::VectorXd p(n), pSum(n), gridOcc(q);
  const int bodies = static_cast<int>(o.bodyPoints.size());
  detail::StopRule stop(o.tolerance, o.toleranceIterations, o.timeBudget);
  int iteration = 0;
  if (o.recordTrace) result.trace.reserve(static_cast<std::size_t>(o.maxIterations));
  for (; iteration < o.maxIterations; ++iteration) {
    IterationRecord rec;
    rec.iteration = iteration;
    const auto q0 = Clock::now();
    xs.noalias() = lineS + kss * a;
    // J^T grad c at every support point, averaged over the body points; points whose
    // occupancy exceeds safeThreshold contribute nothing.
    g.setZero();
    pSum.setZero();
    int accepted = 0;
    for (const auto& u : o.bodyPoints) {
      x = xs.rowwise() + u.transpose();
      field_.occupancyBatch(x, p, grad);
      for (int i = 0; i < n; ++i) {
        pSum[i] += p[i];
        if (p[i] <= o.safeThreshold && grad.row(i).allFinite()) {
          g.row(i) += grad.row(i);
          ++accepted;
        }
      }
    }
    g /= static_cast<double>(bodies);
    double queryTime = seconds(q0, Clock::now());
    rec.accepted = accepted;

    // Functional gradient step in the RKHS: xi <- xi - eta (grad U_obs + lambda (xi - line)),
    // i.e. a <- (1 - eta lambda) a - eta / N g.
    const auto u0 = Clock::now();
    a = (1.0 - o.stepSize * o.lambda) * a - (o.stepSize / n) * g;
    previous = gridValue;
    gridValue.noalias() = lineG + kgs * a;
    rec.change = (gridValue - previous).rowwise().norm().maxCoeff();
    const double updateTime = seconds(u0, Clock::now());
    rec.terms = n;
    if (o.recordTrace) {
      const auto q1 = Clock::now();
      field_.occupancyBatch(gridValue, gridOcc);
      queryTime += seconds(q1, Clock::now());
      rec.maxOccupancy = gridOcc.maxCoeff();
      double len = 0;
      for (int i = 1; i < q; ++i) len += (gridValue.row(i) - gridValue.row(i - 1)).norm();
      rec.length = len;
      const double norm2 = (a.transpose() * kss * a).trace();  // ||xi - line||_H^2
      rec.objective = pSum.sum() / (static_cast<double>(n) * bodies) + 0.5 * o.lambda * norm2;
    }
    rec.querySeconds = queryTime;
    rec.updateSeconds = updateTime;
    rec.elapsedSeconds = seconds(t0, Clock::now());
    if (o.recordTrace) result.trace.push_back(rec);
    if (callback_) callback_(rec, gridValue);
    if (stop.update(rec.change, rec.elapsedSeconds)) {
      ++iteration;
      break;
    }
  }
  result.converged = stop.converged();
  result.iterations = iteration;
  const int rows = detail::outputRows<D>(field_, o.outputSamples, gridValue);
  const Eigen::VectorXd tout = Eigen::VectorXd::LinSpaced(rows, 0.0, 1.0);
  PointSet<D> lineO;
  linePoints<D>(tout, start, goal, lineO);
  result.path = lineO + k0.matrix(tout, ts) * a;
  result.path.row(0) = start.transpose();  // K0 vanishes at the ends up to rounding
  result.path.row(rows - 1) = goal.transpose();
  result.metrics = evaluatePath<D>(field_, result.path, start, goal, o.metrics);
  result.status = detail::finalStatus(result.metrics.success, stop.timedOut());
  result.planSeconds = seconds(t0, Clock::now());
  return result;
}

template struct RkhsOptions<2>;
template struct RkhsOptions<3>;
template class RkhsPlanner<2>;
template class RkhsPlanner<3>;

}  // namespace sfgmp
