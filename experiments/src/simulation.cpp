/// \file simulation.cpp
/// \brief The simulation study of §IV-A.

#include "sfgmp/experiments/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace sfgmp::experiments {

WorldOptions<2> SimulationOptions::defaultWorld() {
  WorldOptions<2> w;
  w.seed = 3;
  return w;
}

HilbertMapOptions SimulationOptions::defaultMap() {
  HilbertMapOptions m;
  m.features = FeatureKind::Sparse;
  m.gamma = 10.0;
  m.spacing = 0.2;
  m.margin = 0.5;
  m.epochs = 5;
  m.seed = 0;
  return m;
}

void SimulationOptions::validate() const {
  validateFields(*this);
  world.validate();
  map.validate();
  rkhs.validate();
  sfgmp.validate();
}

namespace {

double agreement(const World<2>& world, const HilbertMap<2>& map) {
  long agree = 0, total = 0;
  const Box<2>& b = world.bounds;
  for (double x = b.lo[0] + 0.05; x < b.hi[0]; x += 0.1)
    for (double y = b.lo[1] + 0.05; y < b.hi[1]; y += 0.1) {
      const Vec<2> p(x, y);
      const double d = world.signedDistance(p);
      if (std::abs(d) <= 0.2) continue;
      ++total;
      if ((map.occupancy(p) >= 0.5) == (d < 0)) ++agree;
    }
  return total > 0 ? static_cast<double>(agree) / total : 0.0;
}

}  // namespace

SimulationReport runSimulationStudy(const SimulationOptions& o, const ProgressCallback& progress) {
  o.validate();
  auto report = [&](double f, const char* msg) {
    if (progress) progress(f, msg);
  };
  SimulationReport r;
  r.options = o;
  r.world = randomWorld(o.world);
  r.data = sampleTrainingData(r.world, o.sampling);
  report(0.0, "fitting the Hilbert map");
  const auto t0 = std::chrono::steady_clock::now();
  r.map = std::make_shared<const HilbertMap<2>>(HilbertMap<2>::fit(r.data, o.map));
  r.fitSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.mapAgreement = agreement(r.world, *r.map);
  const HilbertMap<2>& map = *r.map;
  const SignedDistance<2> truth = r.world.signedDistanceFunction();
  const int totalRuns = 1 + static_cast<int>(o.rkhsSupport.size()) + o.seeds;
  int done = 0;
  auto measure = [&](const PointSet<2>& path) {
    return evaluatePath<2>(map, path, r.world.start, r.world.goal, o.sfgmp.metrics, truth);
  };

  // Fig. 1: RKHS on the precomputed cost field. Its own success test is "never inside an
  // obstacle": c = epsilon / 2 at the boundary (Eq. (19)).
  {
    report(0.05, "RKHS on the cost field");
    const DistanceCostField<2> cost(r.world, o.cost);
    RkhsOptions<2> ro = o.rkhs;
    ro.supportPoints = o.rkhsCostSupport;
    ro.metrics.successThreshold = 0.5 * o.cost.epsilon;
    RkhsPlanner<2> planner(cost, ro);
    planner.setCallback([&](const IterationRecord& rec, const PointSet<2>& path) {
      if (rec.iteration % o.snapshotEvery == 0) r.rkhsCostSnapshots.push_back(path);
    });
    const RkhsResult<2> res = planner.solve(r.world.start, r.world.goal);
    r.rkhsCost.planner = "rkhs";
    r.rkhsCost.field = "cost_field";
    r.rkhsCost.support = ro.supportPoints;
    r.rkhsCost.result = res;
    if (hasPath(res.status)) r.rkhsCost.onMap = measure(res.path);
    report(static_cast<double>(++done) / totalRuns, "RKHS on the cost field done");
  }
  // Fig. 3: RKHS on the Hilbert map for each support size.
  for (int n : o.rkhsSupport) {
    RkhsOptions<2> ro = o.rkhs;
    ro.supportPoints = n;
    RkhsPlanner<2> planner(map, ro);
    const RkhsResult<2> res = planner.solve(r.world.start, r.world.goal);
    SimulationRun run;
    run.planner = "rkhs";
    run.field = "hilbert_map";
    run.support = n;
    run.result = res;
    if (hasPath(res.status)) run.onMap = measure(res.path);
    r.rkhsMapSuccesses += run.onMap.success ? 1 : 0;
    r.rkhsMap.push_back(std::move(run));
    report(static_cast<double>(++done) / totalRuns, "RKHS on the Hilbert map");
  }
  // Fig. 4: SFGMP on the Hilbert map over several seeds; mean path and mean convergence curve.
  const int m = o.meanPathSamples;
  r.sfgmpMeanPath = PointSet<2>::Zero(m, 2);
  int withPath = 0;
  std::size_t longest = 0;
  for (int s = 0; s < o.seeds; ++s) {
    SfgmpOptions<2> so = o.sfgmp;
    so.seed = o.firstSeed + static_cast<std::uint64_t>(s);
    SfgmpPlanner<2> planner(map, so);
    const SfgmpResult<2> res = planner.solve(r.world.start, r.world.goal);
    SimulationRun run;
    run.planner = "sfgmp";
    run.field = "hilbert_map";
    run.seed = so.seed;
    run.result = res;
    if (hasPath(res.status)) {
      run.onMap = measure(res.path);
      r.sfgmpMeanPath += res.gp.polyline(m);
      ++withPath;
    }
    r.sfgmpSuccesses += run.onMap.success ? 1 : 0;
    longest = std::max(longest, res.trace.size());
    r.sfgmp.push_back(std::move(run));
    report(static_cast<double>(++done) / totalRuns, "SFGMP on the Hilbert map");
  }
  if (withPath > 0) {
    r.sfgmpMeanPath /= withPath;
    r.sfgmpMeanPathMetrics = measure(r.sfgmpMeanPath);
  }
  // Mean convergence curve; a run that stopped early keeps its last value.
  r.sfgmpMeanMaxOccupancy.assign(longest, 0.0);
  int curves = 0;
  for (const auto& run : r.sfgmp) {
    const auto& tr = run.result.trace;
    if (tr.empty()) continue;
    ++curves;
    for (std::size_t i = 0; i < longest; ++i)
      r.sfgmpMeanMaxOccupancy[i] += tr[std::min(i, tr.size() - 1)].maxOccupancy;
  }
  if (curves > 0)
    for (double& v : r.sfgmpMeanMaxOccupancy) v /= curves;
  report(1.0, "done");
  return r;
}

}  // namespace sfgmp::experiments
