/// \file sfgmp_initialisation.cpp
/// \brief Where SFGMP's prior mean comes from: the straight line, the global stage's corridors
/// (refined in parallel, the best kept by the paper's objective), a coarse planner, a given
/// path, or the rest of a previous path (warm-start replanning).

#include "sfgmp/sfgmp_planner.hpp"

#include "planner_common.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <thread>
#include <utility>

namespace sfgmp {

std::string toString(Initialisation init) { return enumName(init); }

Initialisation initialisationFromString(const std::string& name) {
  const Initialisation init = enumFromName<Initialisation>(name, "initialisation");
  if (init == Initialisation::Given || init == Initialisation::Warm)
    throw InvalidArgument("initialisation = '" + name +
                          "': expected one of auto, straight, global, coarse (given and warm "
                          "only describe results)");
  return init;
}

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

template <int D>
PointSet<D> segment(const Vec<D>& a, const Vec<D>& b) {
  PointSet<D> p(2, D);
  p.row(0) = a.transpose();
  p.row(1) = b.transpose();
  return p;
}

/// Every body point below the success threshold along the densely sampled polyline.
template <int D>
bool footprintFree(const OccupancyField<D>& field, const SfgmpOptions<D>& o,
                   const PointSet<D>& polyline) {
  const double res = field.resolution();
  const double spacing = o.metrics.spacing > 0              ? o.metrics.spacing
                         : std::isfinite(res) && res > 0 ? std::min(0.02, 0.5 * res)
                                                         : 0.02;
  const PointSet<D> dense = densify<D>(polyline, spacing);
  PointSet<D> moved(dense.rows(), D);
  Eigen::VectorXd p(dense.rows());
  for (const Vec<D>& u : o.bodyPoints) {
    moved = dense.rowwise() + u.transpose();
    field.occupancyBatch(moved, p);
    if (!(p.maxCoeff() < o.metrics.successThreshold)) return false;
  }
  return true;
}

/// A prior mean that stays where its starting polyline is free: GPPath::fromPolyline smooths
/// the polyline at the kernel's length scale, which is a fraction of the path's duration, so on a
/// long corridor with sharp turns (20-30 m, doors 1 m wide) the prior cuts the corners through
/// walls, and SFGMP cannot bring back samples above P_safe. When the polyline is free but its
/// prior is not, the length scale is halved (at most three times, to 1/8) until the prior is
/// free too; the run then uses that kernel.
template <int D>
GPPath<D> followingPrior(const PointSet<D>& polyline, const OccupancyField<D>& field,
                         const SfgmpOptions<D>& options) {
  const auto free = [&](const PointSet<D>& p) { return footprintFree<D>(field, options, p); };
  GPPathOptions<D> o = options.path;
  GPPath<D> prior = GPPath<D>::fromPolyline(polyline, o);
  if (o.supportSize > 0 || o.maxTerms > 0) return prior;  // a fixed basis: the caller's choice
  // The prior sampled 5 cm apart (footprintFree densifies further).
  const int n = std::clamp(static_cast<int>(std::ceil(pathLength<D>(polyline) / 0.05)) + 2, 101,
                           4001);
  if (free(prior.polyline(n)) || !free(polyline)) return prior;
  for (int halving = 0; halving < 3; ++halving) {
    o.kernel.lengthScale *= 0.5;
    prior = GPPath<D>::fromPolyline(polyline, o);
    if (free(prior.polyline(n))) break;
  }
  return prior;
}

}  // namespace

template <int D>
std::shared_ptr<GlobalPlanner<D>> SfgmpPlanner<D>::globalPlanner() const {
  if (!global_) global_ = std::make_shared<GlobalPlanner<D>>(options_.globalStage, options_.bodyPoints);
  return global_;
}

template <int D>
bool SfgmpPlanner<D>::collisionFree(const PointSet<D>& polyline) const {
  return footprintFree<D>(field_, options_, polyline);
}

template <int D>
double SfgmpPlanner<D>::objective(const GPPath<D>& path, const Vec<D>& start,
                                  const Vec<D>& goal) const {
  // U = int c dt + lambda / 2 int ||xi'||^2 dt (Eqs. (4)-(6)) by the trapezoid rule, c the
  // mean occupancy over the body points (Eq. (5)); the normalised lambda uses one length for
  // every candidate, the start-goal distance, so that candidates of different lengths compare.
  const int q = std::max(201, options_.convergenceSamples);
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(q, 0.0, 1.0);
  PointSet<D> x(q, D), d1(q, D), d2(q, D), moved(q, D);
  path.evaluateBatch(t, x, d1, d2);
  Eigen::VectorXd c = Eigen::VectorXd::Zero(q), p(q);
  for (const Vec<D>& u : options_.bodyPoints) {
    moved = x.rowwise() + u.transpose();
    field_.occupancyBatch(moved, p);
    c += p;
  }
  c /= static_cast<double>(options_.bodyPoints.size());
  double lambda = options_.lambda;
  const double d = (goal - start).norm();
  if (options_.normalizeLambda && d > 0) lambda /= d * d;
  double uobs = 0, udyn = 0;
  for (int i = 0; i < q; ++i) {
    const double w = (i == 0 || i == q - 1) ? 0.5 : 1.0;
    uobs += w * c[i];
    udyn += w * d1.row(i).squaredNorm();
  }
  const double h = 1.0 / (q - 1);
  return uobs * h + lambda * 0.5 * udyn * h;
}

namespace {

/// The ranking of refined starts: a collision-free one first, then the lowest objective; among
/// failures the lowest max occupancy.
bool better(const RefinedStart& a, const RefinedStart& b) {
  if (a.success != b.success) return a.success;
  return a.success ? a.objective < b.objective : a.maxOccupancy < b.maxOccupancy;
}

}  // namespace

template <int D>
SfgmpResult<D> SfgmpPlanner<D>::refineBest(const Vec<D>& start, const Vec<D>& goal,
                                           std::vector<Start> starts, InitialisationReport report,
                                           Clock::time_point t0) const {
  const std::size_t k = starts.size();
  std::vector<SfgmpResult<D>> results(k);
  std::vector<RefinedStart> refined(k);
  const auto refine = [&](std::size_t i) {
    results[i] = run(start, goal, std::move(starts[i].prior), t0);
    RefinedStart& r = refined[i];
    const PathMetrics m0 =
        evaluatePath<D>(field_, starts[i].polyline, start, goal, options_.metrics);
    r.startLength = m0.length;
    r.startMaxOccupancy = m0.maxOccupancy;
    r.length = results[i].metrics.length;
    r.maxOccupancy = results[i].metrics.maxOccupancy;
    r.success = results[i].metrics.success;
    r.iterations = results[i].iterations;
    r.objective = k > 1 ? objective(results[i].gp, start, goal) : 0.0;
  };
  unsigned threads = options_.threads > 0 ? static_cast<unsigned>(options_.threads)
                                          : std::max(1u, std::thread::hardware_concurrency());
  threads = std::min<unsigned>(threads, static_cast<unsigned>(k));
  if (callback_ || threads <= 1) {
    for (std::size_t i = 0; i < k; ++i) refine(i);
  } else {
    // Refinements are independent (own path, own seeded sampler), so which thread runs which
    // does not change any result.
    std::atomic<std::size_t> next{0};
    std::vector<std::thread> pool;
    for (unsigned w = 0; w < threads; ++w)
      pool.emplace_back([&] {
        for (std::size_t i; (i = next.fetch_add(1)) < k;) refine(i);
      });
    for (auto& th : pool) th.join();
  }
  std::size_t best = 0;
  for (std::size_t i = 1; i < k; ++i)
    if (better(refined[i], refined[best])) best = i;
  SfgmpResult<D> out = std::move(results[best]);
  report.chosen = static_cast<int>(best);
  report.startLength = refined[best].startLength;
  report.startMaxOccupancy = refined[best].startMaxOccupancy;
  report.starts = std::move(refined);
  out.init = std::move(report);
  out.planSeconds = since(t0) - out.init.buildSeconds;
  return out;
}

template <int D>
SfgmpResult<D> SfgmpPlanner<D>::fromGlobalStage(const Vec<D>& start, const Vec<D>& goal,
                                                std::vector<Start> extra,
                                                InitialisationReport report,
                                                Clock::time_point t0) const {
  double w = options_.globalStage.occupancyWeight;
  if (w < 0) {
    // 1 / lambda: SFGMP's own trade-off between occupancy and length (global_planner.hpp),
    // the raw lambda scaled by the start-goal distance squared as a proxy for L0^2.
    double lambda = options_.lambda;
    const double d = (goal - start).norm();
    if (!options_.normalizeLambda) lambda *= d * d;
    w = lambda > 0 ? std::min(1.0 / lambda, 1e3) : 1e3;
  }
  const auto q0 = Clock::now();
  const GlobalPlan<D> plan = globalPlanner()->plan(field_, start, goal, w);
  report.buildSeconds += plan.buildSeconds;
  report.seconds += since(q0) - plan.buildSeconds;
  std::vector<Start> starts = std::move(extra);
  for (const Corridor<D>& c : plan.corridors)
    starts.push_back({followingPrior<D>(c.path, field_, options_), c.path});
  if (starts.empty()) {
    SfgmpResult<D> out;
    out.status = plan.status == PlannerStatus::ExactSolution ? PlannerStatus::NoSolution
                                                               : plan.status;
    out.gp = GPPath<D>(start, goal, options_.path);
    report.used = Initialisation::Global;
    report.message = plan.message;
    out.init = std::move(report);
    out.planSeconds = since(t0) - out.init.buildSeconds;
    return out;
  }
  if (plan.corridors.empty()) report.message = plan.message;
  const bool warmFirst = report.used == Initialisation::Warm;
  SfgmpResult<D> out = refineBest(start, goal, std::move(starts), std::move(report), t0);
  if (!(warmFirst && out.init.chosen == 0)) out.init.used = Initialisation::Global;
  return out;
}

template <int D>
SfgmpResult<D> SfgmpPlanner<D>::solve(const Vec<D>& start, const Vec<D>& goal) {
  const auto t0 = Clock::now();
  detail::checkEndpoint<D>(field_, start, "start");
  detail::checkEndpoint<D>(field_, goal, "goal");
  InitialisationReport report;
  report.requested = options_.init;
  const auto straight = [&]() {
    report.used = Initialisation::Straight;
    std::vector<Start> one;
    one.push_back({GPPath<D>(start, goal, options_.path), segment<D>(start, goal)});
    return refineBest(start, goal, std::move(one), report, t0);
  };
  // An occupied end: no path, whatever the initialisation (run() reports it).
  const double thr = options_.metrics.successThreshold;
  if (field_.occupancy(start) >= thr || field_.occupancy(goal) >= thr) return straight();
  switch (options_.init) {
    case Initialisation::Straight: return straight();
    case Initialisation::Auto:
      if (collisionFree(segment<D>(start, goal))) return straight();
      return fromGlobalStage(start, goal, {}, report, t0);
    case Initialisation::Global: return fromGlobalStage(start, goal, {}, report, t0);
    case Initialisation::Coarse: {
      if (!coarse_)
        throw InvalidArgument(
            "SfgmpOptions::init = coarse needs a coarse planner (SfgmpPlanner::setCoarsePlanner; "
            "the OMPL plugin's ompl::coarsePlanner)");
      const auto c0 = Clock::now();
      const PlannerResult<D> coarse = coarse_(start, goal);
      report.seconds = since(c0);
      const double tol = options_.metrics.endpointTolerance;
      const bool complete = coarse.path.rows() >= 2 &&
                            (coarse.path.row(0).transpose() - start).norm() <= tol &&
                            (coarse.path.row(coarse.path.rows() - 1).transpose() - goal).norm() <=
                                tol;
      if (!complete) {
        // Without a complete coarse path SFGMP starts from the straight line.
        report.message = "the coarse planner ended with " + toString(coarse.status) +
                         " and no complete path; started from the straight line";
        return straight();
      }
      report.used = Initialisation::Coarse;
      std::vector<Start> one;
      one.push_back({followingPrior<D>(coarse.path, field_, options_),
                     coarse.path});
      return refineBest(start, goal, std::move(one), report, t0);
    }
    default: break;
  }
  throw InvalidArgument("SfgmpOptions::init = " + toString(options_.init) +
                        " cannot start a query");
}

template <int D>
SfgmpResult<D> SfgmpPlanner<D>::solve(const Vec<D>& start, const Vec<D>& goal,
                                      const PointSet<D>& initial) {
  return fromGiven(start, goal, [&] {
    return Start{followingPrior<D>(initial, field_, options_),
                 initial};
  });
}

template <int D>
SfgmpResult<D> SfgmpPlanner<D>::solve(const Vec<D>& start, const Vec<D>& goal,
                                      const GPPath<D>& initial) {
  return fromGiven(start, goal, [&] {
    return Start{GPPath<D>::withPriorMean(initial, options_.path),
                 initial.polyline(std::max(2, options_.convergenceSamples))};
  });
}

template <int D>
SfgmpResult<D> SfgmpPlanner<D>::fromGiven(const Vec<D>& start, const Vec<D>& goal,
                                          const std::function<Start()>& make) const {
  const auto t0 = Clock::now();
  detail::checkEndpoint<D>(field_, start, "start");
  detail::checkEndpoint<D>(field_, goal, "goal");
  InitialisationReport report;
  report.requested = report.used = Initialisation::Given;
  std::vector<Start> one;
  one.push_back(make());
  return refineBest(start, goal, std::move(one), report, t0);
}

template <int D>
SfgmpResult<D> SfgmpPlanner<D>::replan(const SfgmpResult<D>& previous, const Vec<D>& start,
                                       const Vec<D>& goal, const std::optional<Box<D>>& changed) {
  const auto t0 = Clock::now();
  detail::checkEndpoint<D>(field_, start, "start");
  detail::checkEndpoint<D>(field_, goal, "goal");
  if (previous.path.rows() < 2)
    throw InvalidArgument("SfgmpPlanner::replan: the previous result has no path (status " +
                          toString(previous.status) + ")");
  InitialisationReport report;
  report.requested = Initialisation::Warm;
  report.used = Initialisation::Warm;
  // The rest of the previous path: from its point nearest the new start to its end.
  const PointSet<D>& old = previous.path;
  Eigen::Index nearest = 0;
  double best = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < old.rows(); ++i) {
    const double d = (old.row(i).transpose() - start).squaredNorm();
    if (d <= best) {  // ties: the later point, so a robot on a loop keeps going forward
      best = d;
      nearest = i;
    }
  }
  // Its vertices after the nearest one, between the new start and the (new) goal.
  const Eigen::Index interior = std::max<Eigen::Index>(0, old.rows() - nearest - 2);
  PointSet<D> rest(interior + 2, D);
  rest.row(0) = start.transpose();
  if (interior > 0) rest.block(1, 0, interior, D) = old.block(nearest + 1, 0, interior, D);
  rest.row(rest.rows() - 1) = goal.transpose();
  std::vector<Start> starts;
  if (pathLength<D>(rest) > 0)
    starts.push_back({followingPrior<D>(rest, field_, options_),
                      rest});
  else
    starts.push_back({GPPath<D>(start, goal, options_.path), segment<D>(start, goal)});
  const double thr = options_.metrics.successThreshold;
  const bool endsFree = field_.occupancy(start) < thr && field_.occupancy(goal) < thr;
  const bool global =
      options_.init == Initialisation::Auto || options_.init == Initialisation::Global;
  if (!endsFree || !global) return refineBest(start, goal, std::move(starts), report, t0);
  if (changed) {
    const auto r0 = Clock::now();
    globalPlanner()->refresh(field_, *changed);
    report.buildSeconds += since(r0);
  }
  if (!collisionFree(starts.front().polyline))  // blocked: the corridors beside it
    return fromGlobalStage(start, goal, std::move(starts), report, t0);
  SfgmpResult<D> warm = refineBest(start, goal, std::move(starts), report, t0);
  if (warm.metrics.success) return warm;
  // The warm start ended in collision: the global stage's corridors, and the better of both.
  InitialisationReport again = warm.init;
  again.used = Initialisation::Global;
  again.starts.clear();
  again.chosen = -1;
  SfgmpResult<D> fresh = fromGlobalStage(start, goal, {}, again, t0);
  if (fresh.init.starts.empty() || fresh.path.rows() == 0) return warm;
  const RefinedStart& w = warm.init.starts.front();
  const RefinedStart& f = fresh.init.starts[static_cast<std::size_t>(fresh.init.chosen)];
  RefinedStart wr = w, fr = f;
  if (!(wr.success || fr.success)) {
    wr.objective = fr.objective = 0;
  } else {
    wr.objective = objective(warm.gp, start, goal);
    fr.objective = objective(fresh.gp, start, goal);
  }
  if (better(wr, fr)) return warm;
  // Report every start tried: the warm one first.
  std::vector<RefinedStart> all = {w};
  all.insert(all.end(), fresh.init.starts.begin(), fresh.init.starts.end());
  fresh.init.chosen += 1;
  fresh.init.starts = std::move(all);
  fresh.init.requested = Initialisation::Warm;
  fresh.planSeconds = since(t0) - fresh.init.buildSeconds;
  return fresh;
}

// Out of line: GCC 12 reports a spurious -Wmaybe-uninitialized where an inlined
// value-initialised temporary is move-assigned (`*result = SfgmpResult<2>{}`).
template <int D>
SfgmpResult<D>::SfgmpResult() = default;

template struct SfgmpResult<2>;
template struct SfgmpResult<3>;
template class SfgmpPlanner<2>;
template class SfgmpPlanner<3>;

}  // namespace sfgmp
