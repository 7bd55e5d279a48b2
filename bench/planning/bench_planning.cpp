/// \file bench_planning.cpp
/// \brief Issue 3's figures in one run, each beside its baseline:
///  1. the simulation study (§IV-A): SFGMP success over 10 seeds, RKHS on the Hilbert map for
///     N = 5, 50, 100, 200 and RKHS on the precomputed cost field; plus the same comparison over
///     10 random worlds (robustness beyond the study's world), where SFGMP's default call
///     (init auto: the straight line when free, else the global stage's corridors) is measured
///     beside SFGMP from the straight line and, with the OMPL plugin, from a coarse RRT-Connect
///     path, on the same maps and seeds, with the global stage's lattice build time and memory;
///  2. the Intel-Lab map: start-goal pairs 15-25 m apart along corridors, SFGMP success, median
///     plan time (target <= 50 ms), time per iteration and its breakdown (map queries vs GP
///     update); baselines: the straight line and RKHS (N = 50) on the same pairs. SFGMP starts
///     from the straight line (Algorithm 1 without an initial path, init straight); when the OMPL
///     plugin is built it also runs from a coarse RRT-Connect path (§III-C-2, `sfgmp plan --init
///     coarse`), timed with the coarse path included.
///
///   bench_planning [--data-dir DIR] [--map intel.hmap] [--reps N] [--worlds N] [--json FILE]
///                  (--help)
///
/// Intel pairs (deterministic): laser poses of the log that are clear on the map (p < 0.3 at
/// the pose and p < 0.5 on a 0.3 m circle around it), thinned to >= 2 m apart; pairs 15-25 m
/// apart whose straight segment is at most 10 % blocked (p >= 0.5 at 5 cm steps) and whose
/// shortest 8-connected path on a 0.1 m grid of cells with p < 0.4 is at most 15 % longer than
/// the straight line ("along corridors"); 10 pairs chosen greedily for spread (each next pair
/// maximises the smallest distance of its endpoints to the endpoints chosen so far).
/// Without --map, the Intel map is fitted here as scripts/reproduce.sh does (convert with the
/// default sampling and the 10 x 10 block hold-out, fit with the sparse defaults).

#include "bench_common.hpp"

#include "sfgmp/dataset.hpp"
#include "sfgmp/experiments/simulation.hpp"
#include "sfgmp/global_planner.hpp"
#include "sfgmp/hilbert_map.hpp"
#include "sfgmp/io/carmen.hpp"
#include "sfgmp/io/map_file.hpp"
#include "sfgmp/rkhs_planner.hpp"
#include "sfgmp/sfgmp_planner.hpp"
#include "sfgmp/statistics.hpp"
#if SFGMP_BENCH_WITH_OMPL
#include "sfgmp/ompl/baselines.hpp"
#endif

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

using namespace sfgmp;
using experiments::runSimulationStudy;
using experiments::SimulationOptions;
using experiments::SimulationReport;

namespace {

struct Pair {
  Vec<2> start, goal;
  double blocked = 0;  // fraction of the straight segment with p >= 0.5
};

std::vector<Pair> pickPairs(const HilbertMap<2>& map, const std::vector<LaserScan>& scans) {
  std::vector<Vec<2>> cand;
  const double pi = 3.14159265358979323846;
  for (const auto& s : scans) {
    const Vec<2> x(s.x, s.y);
    if (!map.bounds().contains(x)) continue;
    bool ok = map.occupancy(x) < 0.3;
    for (int k = 0; k < 8 && ok; ++k)
      ok = map.occupancy(Vec<2>(x + 0.3 * Vec<2>(std::cos(k * pi / 4), std::sin(k * pi / 4)))) <
           0.5;
    if (!ok) continue;
    bool far = true;
    for (const auto& c : cand) far = far && (c - x).norm() >= 2.0;
    if (far) cand.push_back(x);
  }
  // Grid shortest paths (8-connected, cells with p < 0.4).
  const double cell = 0.1;
  const Box<2> b = map.bounds();
  const int nx = static_cast<int>((b.hi[0] - b.lo[0]) / cell) + 1;
  const int ny = static_cast<int>((b.hi[1] - b.lo[1]) / cell) + 1;
  bench::Grid grid;
  grid.nx = nx;
  grid.ny = ny;
  grid.cell = cell;
  grid.free.resize(static_cast<std::size_t>(nx) * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      grid.free[static_cast<std::size_t>(j) * nx + i] =
          map.occupancy(Vec<2>(b.lo[0] + i * cell, b.lo[1] + j * cell)) < 0.4;
  auto index = [&](const Vec<2>& x) {
    const int i = std::clamp(static_cast<int>(std::lround((x[0] - b.lo[0]) / cell)), 0, nx - 1);
    const int j = std::clamp(static_cast<int>(std::lround((x[1] - b.lo[1]) / cell)), 0, ny - 1);
    return j * nx + i;
  };
  std::vector<std::vector<double>> dist;
  for (const auto& c : cand) dist.push_back(bench::gridDistances(grid, index(c), true));
  std::vector<Pair> pairs;
  for (std::size_t i = 0; i < cand.size(); ++i)
    for (std::size_t j = i + 1; j < cand.size(); ++j) {
      const double d = (cand[i] - cand[j]).norm();
      if (d < 15 || d > 25) continue;
      const int n = static_cast<int>(std::ceil(d / 0.05));
      int blocked = 0;
      for (int k = 0; k <= n; ++k)
        blocked += map.occupancy(Vec<2>(cand[i] + (cand[j] - cand[i]) * (double(k) / n))) >= 0.5;
      const double f = static_cast<double>(blocked) / (n + 1);
      if (f <= 0.1 && dist[i][static_cast<std::size_t>(index(cand[j]))] <= 1.15 * d)
        pairs.push_back({cand[i], cand[j], f});
    }
  std::vector<Pair> chosen;
  std::vector<Vec<2>> ends;
  while (chosen.size() < 10 && chosen.size() < pairs.size()) {
    double best = -1;
    std::size_t bi = 0;
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      double m = std::numeric_limits<double>::infinity();
      for (const auto& e : ends)
        m = std::min({m, (pairs[k].start - e).norm(), (pairs[k].goal - e).norm()});
      if (ends.empty()) m = (pairs[k].start - pairs[k].goal).norm();
      if (m > best) {
        best = m;
        bi = k;
      }
    }
    chosen.push_back(pairs[bi]);
    ends.push_back(pairs[bi].start);
    ends.push_back(pairs[bi].goal);
  }
  return chosen;
}

struct Args {
  std::string dataDir, mapPath, jsonPath;
  int reps = 5;
  int worlds = 10;
};

void benchmark(const Args& args) {
  const int reps = args.reps;
  const int worlds = args.worlds;
  const std::string& jsonPath = args.jsonPath;
  nlohmann::json j;
  const std::vector<double> loadBefore = bench::loadAverage();

  // --- 1. Simulation study -------------------------------------------------------------------
  std::fprintf(stderr, "simulation study...\n");
  SimulationOptions so;
  const SimulationReport study = runSimulationStudy(so);
  int rkhsMapOk = 0;
  for (const auto& r : study.rkhsMap) rkhsMapOk += r.success() ? 1 : 0;
  j["study"] = {{"world_seed", so.world.seed},
                {"sfgmp_successes", study.sfgmpSuccesses},
                {"sfgmp_seeds", so.seeds},
                {"rkhs_cost_field_collision_free", study.rkhsCost.result.metrics.success},
                {"rkhs_cost_field_success_on_map", study.rkhsCost.success()},
                {"rkhs_hilbert_map_successes", rkhsMapOk}};
  for (const auto& r : study.rkhsMap)
    j["study"]["rkhs_hilbert_map"].push_back(
        {{"support", r.support},
         {"success", r.success()},
         {"max_occupancy", r.onMap.maxOccupancy}});

  // Robustness: the same comparison on `worlds` random worlds (5 SFGMP seeds each).
  std::fprintf(stderr, "%d random worlds...\n", worlds);
  int sfgmpRuns = 0, sfgmpOk = 0, worldsAllOk = 0, rkhsMapWorldOk = 0, rkhsCostWorldOk = 0,
      rkhsCostOnMapOk = 0, straightOk = 0, coarseWorldOk = 0, coarseWorldRuns = 0, autoGlobal = 0;
  std::vector<double> buildMs, latticeMb, autoMs, straightMs;
  for (int w = 0; w < worlds; ++w) {
    SimulationOptions o;
    o.world.seed = static_cast<std::uint64_t>(100 + w);
    o.sampling.seed = static_cast<std::uint64_t>(100 + w);
    o.seeds = 5;
    o.rkhsSupport = {50};
    const SimulationReport r = runSimulationStudy(o);  // SFGMP with the default options: auto
    sfgmpRuns += o.seeds;
    sfgmpOk += r.sfgmpSuccesses;
    // The same maps and seeds from the straight line and from a coarse path.
    const SignedDistance<2> truth = r.world.signedDistanceFunction();
    int worldStraight = 0, worldCoarse = 0;
    for (const experiments::SimulationRun& run : r.sfgmp) {
      autoMs.push_back(run.result.planSeconds * 1e3);
      SfgmpOptions<2> so = o.sfgmp;
      so.seed = run.seed;
      so.init = Initialisation::Straight;
      const SfgmpResult<2> line = SfgmpPlanner<2>(*r.map, so).solve(r.world.start, r.world.goal);
      straightMs.push_back(line.planSeconds * 1e3);
      worldStraight += evaluatePath<2>(*r.map, line.path, r.world.start, r.world.goal,
                                       so.metrics, truth)
                           .success;
#if SFGMP_BENCH_WITH_OMPL
      so.init = Initialisation::Coarse;
      SfgmpPlanner<2> coarse(*r.map, so);
      ompl::CoarsePathOptions<2> co;
      co.seed = ompl::omplSeed(run.seed + 1);
      coarse.setCoarsePlanner(ompl::coarsePlanner<2>(*r.map, co));
      const SfgmpResult<2> fromCoarse = coarse.solve(r.world.start, r.world.goal);
      ++coarseWorldRuns;
      worldCoarse += hasPath(fromCoarse.status) &&
                     evaluatePath<2>(*r.map, fromCoarse.path, r.world.start, r.world.goal,
                                     so.metrics, truth)
                         .success;
#endif
    }
    straightOk += worldStraight;
    coarseWorldOk += worldCoarse;
    {
      // auto's own test (a point robot): the straight line is collision-free on the map.
      PointSet<2> line(2, 2);
      line.row(0) = r.world.start.transpose();
      line.row(1) = r.world.goal.transpose();
      if (!evaluatePath<2>(*r.map, line, r.world.start, r.world.goal, o.sfgmp.metrics).success)
        autoGlobal += o.seeds;
    }
    {
      // The global stage on this map: its lattice (built once, shared by the five runs).
      GlobalPlanner<2> gp(o.sfgmp.globalStage, o.sfgmp.bodyPoints);
      const LatticeInfo li = gp.build(*r.map);
      buildMs.push_back(li.buildSeconds * 1e3);
      latticeMb.push_back(li.bytes / 1e6);
    }
    worldsAllOk += r.sfgmpSuccesses == o.seeds ? 1 : 0;
    rkhsMapWorldOk += r.rkhsMap[0].success() ? 1 : 0;
    rkhsCostWorldOk += r.rkhsCost.result.metrics.success ? 1 : 0;
    rkhsCostOnMapOk += r.rkhsCost.success() ? 1 : 0;
    j["worlds"]["per_world"].push_back({{"world_seed", o.world.seed},
                                        {"sfgmp_successes", r.sfgmpSuccesses},
                                        {"sfgmp_straight_successes", worldStraight},
                                        {"sfgmp_coarse_successes", worldCoarse},
                                        {"rkhs_map_success", r.rkhsMap[0].success()},
                                        {"rkhs_cost_collision_free",
                                         r.rkhsCost.result.metrics.success}});
  }
  j["worlds"]["count"] = worlds;
  j["worlds"]["sfgmp_successes"] = sfgmpOk;
  j["worlds"]["sfgmp_runs"] = sfgmpRuns;
  j["worlds"]["sfgmp_worlds_all_seeds"] = worldsAllOk;
  j["worlds"]["sfgmp_straight_successes"] = straightOk;
  j["worlds"]["sfgmp_auto_runs_from_the_global_stage"] = autoGlobal;
  j["worlds"]["sfgmp_coarse_successes"] = coarseWorldOk;
  j["worlds"]["sfgmp_coarse_runs"] = coarseWorldRuns;
  j["worlds"]["sfgmp_median_ms"] = median(autoMs);
  j["worlds"]["sfgmp_straight_median_ms"] = median(straightMs);
  j["worlds"]["lattice_build_ms_median"] = median(buildMs);
  j["worlds"]["lattice_megabytes_median"] = median(latticeMb);
  j["worlds"]["rkhs50_hilbert_map_successes"] = rkhsMapWorldOk;
  j["worlds"]["rkhs50_cost_field_collision_free"] = rkhsCostWorldOk;
  j["worlds"]["rkhs50_cost_field_success_on_map"] = rkhsCostOnMapOk;

  // --- 2. Intel-Lab -------------------------------------------------------------------------
  const std::string log = args.dataDir + "/intel/intel.gfs.log";
  const io::CarmenLog carmen = io::readCarmenLog(log);
  const std::string& mapPath = args.mapPath;
  std::unique_ptr<HilbertMap<2>> map;
  if (!mapPath.empty()) {
    map = std::make_unique<HilbertMap<2>>(io::loadMapAs<2>(mapPath));
  } else {
    std::fprintf(stderr, "fitting the Intel map...\n");
    const LabelledPoints<2> all = scansToPoints(carmen.scans, ScanSamplingOptions{});
    LabelledPoints<2> train, test;
    splitByScanBlocks(all, 10, 10, train, test);
    map = std::make_unique<HilbertMap<2>>(
        HilbertMap<2>::fit(train, HilbertMapOptions::defaultsFor(FeatureKind::Sparse)));
  }
  const std::vector<Pair> pairs = pickPairs(*map, carmen.scans);
  std::fprintf(stderr, "intel: %zu pairs x %d reps...\n", pairs.size(), reps);
  std::vector<double> planMs, iterMs, queryUs, updateUs, rkhsMs;
  int ok = 0, runs = 0, lineOk = 0, rkhsOk = 0;
  int coarseOk = 0, coarseRuns = 0;  // SFGMP from a coarse path (OMPL plugin)
  std::vector<double> coarseMs;
  std::vector<int> iterations;
  std::string rows;
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const Pair& pr = pairs[p];
    PointSet<2> line(2, 2);
    line.row(0) = pr.start.transpose();
    line.row(1) = pr.goal.transpose();
    const PathMetrics lm = evaluatePath<2>(*map, line, pr.start, pr.goal);
    lineOk += lm.success ? 1 : 0;
    RkhsOptions<2> ro;
    RkhsPlanner<2> rkhs(*map, ro);
    const RkhsResult<2> rr = rkhs.solve(pr.start, pr.goal);
    rkhsOk += rr.metrics.success ? 1 : 0;
    rkhsMs.push_back(rr.planSeconds * 1e3);
    int pairOk = 0, pairCoarseOk = 0;
    std::vector<double> pairMs, pairOcc;
    for (int s = 0; s < reps; ++s) {
      SfgmpOptions<2> o;
      o.seed = static_cast<std::uint64_t>(s);
      o.init = Initialisation::Straight;  // Algorithm 1 without an initial path
      SfgmpPlanner<2> planner(*map, o);
      const SfgmpResult<2> r = planner.solve(pr.start, pr.goal);
      ++runs;
      ok += r.metrics.success ? 1 : 0;
      pairOk += r.metrics.success ? 1 : 0;
      planMs.push_back(r.planSeconds * 1e3);
      pairMs.push_back(r.planSeconds * 1e3);
      pairOcc.push_back(r.metrics.maxOccupancy);
      iterations.push_back(r.iterations);
      if (r.iterations > 0) {
        iterMs.push_back(r.planSeconds * 1e3 / r.iterations);
        queryUs.push_back(r.meanQuerySeconds * 1e6);
        updateUs.push_back(r.meanUpdateSeconds * 1e6);
      }
#if SFGMP_BENCH_WITH_OMPL
      {
        ompl::CoarsePathOptions<2> co;
        co.seed = ompl::omplSeed(1000 * p + static_cast<std::uint64_t>(s));
        SfgmpPlanner<2> fromCoarse(*map, o);  // falls back to the straight line
        const ompl::SfgmpFromCoarse<2> fc =
            ompl::solveFromCoarsePath<2>(fromCoarse, pr.start, pr.goal, co);
        const bool success = fc.result.metrics.success;
        ++coarseRuns;
        coarseOk += success ? 1 : 0;
        pairCoarseOk += success ? 1 : 0;
        coarseMs.push_back((fc.coarse.planSeconds + fc.result.planSeconds) * 1e3);
      }
#endif
      j["intel"]["runs"].push_back({{"pair", p},
                                    {"seed", s},
                                    {"success", r.metrics.success},
                                    {"max_occupancy", r.metrics.maxOccupancy},
                                    {"length", r.metrics.length},
                                    {"iterations", r.iterations},
                                    {"converged", r.converged},
                                    {"plan_ms", r.planSeconds * 1e3},
                                    {"query_us_per_iteration", r.meanQuerySeconds * 1e6},
                                    {"update_us_per_iteration", r.meanUpdateSeconds * 1e6}});
    }
    char row[512];
    std::snprintf(row, sizeof row,
                  "| %zu | (%.1f, %.1f) -> (%.1f, %.1f) | %.1f | %.3f (%s) | %s %.3f %.0f ms | "
                  "%d/%d | %.3f | %.1f | %s |\n",
                  p, pr.start[0], pr.start[1], pr.goal[0], pr.goal[1],
                  (pr.goal - pr.start).norm(), lm.maxOccupancy, lm.success ? "ok" : "blocked",
                  rr.metrics.success ? "ok" : "fail", rr.metrics.maxOccupancy,
                  rr.planSeconds * 1e3, pairOk, reps, median(pairOcc), median(pairMs),
                  coarseRuns > 0
                      ? (std::to_string(pairCoarseOk) + "/" + std::to_string(reps)).c_str()
                      : "-");
    rows += row;
    j["intel"]["pairs"].push_back({{"start", {pr.start[0], pr.start[1]}},
                                   {"goal", {pr.goal[0], pr.goal[1]}},
                                   {"straight_line_max_occupancy", lm.maxOccupancy},
                                   {"straight_line_success", lm.success},
                                   {"rkhs50_success", rr.metrics.success},
                                   {"rkhs50_max_occupancy", rr.metrics.maxOccupancy},
                                   {"rkhs50_ms", rr.planSeconds * 1e3},
                                   {"sfgmp_successes", pairOk},
                                   {"sfgmp_coarse_successes", pairCoarseOk}});
  }
  const double medianPlan = median(planMs);
  std::vector<double> its(iterations.begin(), iterations.end());
  j["intel"]["summary"] = {{"pairs", pairs.size()},
                           {"reps", reps},
                           {"sfgmp_successes", ok},
                           {"sfgmp_runs", runs},
                           {"sfgmp_median_plan_ms", medianPlan},
                           {"sfgmp_median_iterations", median(its)},
                           {"sfgmp_median_ms_per_iteration", median(iterMs)},
                           {"sfgmp_median_query_us_per_iteration", median(queryUs)},
                           {"sfgmp_median_update_us_per_iteration", median(updateUs)},
                           {"straight_line_successes", lineOk},
                           {"rkhs50_successes", rkhsOk},
                           {"rkhs50_median_ms", median(rkhsMs)},
                           {"target_median_le_50ms", medianPlan <= 50.0},
                           {"sfgmp_coarse_runs", coarseRuns},
                           {"sfgmp_coarse_successes", coarseOk},
                           {"sfgmp_coarse_median_ms", coarseRuns > 0 ? median(coarseMs) : 0.0}};

  // --- Report -------------------------------------------------------------------------------
  std::printf("# Planning benchmark (issue 3)\n\n## Simulation study (§IV-A), world seed %llu\n\n",
              static_cast<unsigned long long>(so.world.seed));
  std::printf("| figure | SFGMP | baseline |\n|---|---|---|\n");
  std::printf("| success on the Hilbert map (10 seeds; target 10/10) | %d/%d | RKHS on the map: ",
              study.sfgmpSuccesses, so.seeds);
  for (const auto& r : study.rkhsMap)
    std::printf("N=%d %s (%.2f); ", r.support, r.success() ? "ok" : "fails", r.onMap.maxOccupancy);
  std::printf(" RKHS on the cost field: %s |\n",
              study.rkhsCost.result.metrics.success ? "collision-free" : "in collision");
  std::printf("| mean path max occupancy | %.3f | — |\n",
              study.sfgmpMeanPathMetrics.maxOccupancy);
  std::printf("\n## %d random worlds (seeds 100..%d), 5 SFGMP seeds each\n\n", worlds, 99 + worlds);
  std::printf("| figure | SFGMP (default call: init auto) | SFGMP from the straight line | "
              "SFGMP from a coarse RRT-Connect path | RKHS N=50 on the map | RKHS N=50 on the cost "
              "field |\n|---|---|---|---|---|---|\n");
  std::printf("| success | %d/%d runs; %d/%d worlds on every seed | %d/%d | %s | %d/%d | %d/%d "
              "collision-free (%d/%d succeed on the map) |\n",
              sfgmpOk, sfgmpRuns, worldsAllOk, worlds, straightOk, sfgmpRuns,
              coarseWorldRuns > 0
                  ? (std::to_string(coarseWorldOk) + "/" + std::to_string(coarseWorldRuns)).c_str()
                  : "—",
              rkhsMapWorldOk, worlds, rkhsCostWorldOk, worlds, rkhsCostOnMapOk, worlds);
  std::printf("| median plan time (ms; lattice build excluded) | %.1f (%d/%d runs from the "
              "global stage) | %.1f | — | — | — |\n",
              median(autoMs), autoGlobal, sfgmpRuns, median(straightMs));
  std::printf("| global stage per map: lattice build (median ms), memory (median MB) | %.1f, "
              "%.2f | — | — | — | — |\n",
              median(buildMs), median(latticeMb));
  std::printf("\n## Intel-Lab, %zu start-goal pairs along corridors x %d seeds\n\n", pairs.size(),
              reps);
  std::printf("| pair | start -> goal | dist (m) | straight line max p | RKHS N=50 | SFGMP ok | "
              "SFGMP median max p | SFGMP median ms | SFGMP from a coarse path ok |\n"
              "|---|---|---:|---|---|---:|---:|---:|---:|\n%s",
              rows.c_str());
  std::printf("\n| figure | SFGMP | baseline |\n|---|---|---|\n");
  std::printf("| success | %d/%d | straight line %d/%zu; RKHS N=50 %d/%zu |\n", ok, runs, lineOk,
              pairs.size(), rkhsOk, pairs.size());
  std::printf("| median plan time (target <= 50 ms) | %.1f ms %s | RKHS N=50 %.1f ms |\n",
              medianPlan, medianPlan <= 50.0 ? "PASS" : "FAIL", median(rkhsMs));
  if (coarseRuns > 0)
    std::printf("| SFGMP from a coarse RRT-Connect path (§III-C-2): success, median time incl. "
                "the coarse path | %d/%d, %.1f ms | — |\n",
                coarseOk, coarseRuns, median(coarseMs));
  std::printf("| median iterations | %.0f | — |\n", median(its));
  std::printf("| time per iteration (plan time / iterations, incl. set-up and the final "
              "dense check) | %.3f ms | — |\n",
              median(iterMs));
  std::printf("| breakdown per iteration: map queries / GP update (medians; queries include the "
              "trace's %d grid points) | %.1f us / %.1f us | — |\n",
              SfgmpOptions<2>{}.convergenceSamples, median(queryUs), median(updateUs));
  const std::vector<double> loadAfter = bench::loadAverage();
  j["load_average_before"] = loadBefore;
  j["load_average_after"] = loadAfter;
  if (loadBefore.size() == 3 && loadAfter.size() == 3)
    std::printf("\nLoad average (1, 5, 15 min): %.1f, %.1f, %.1f before, %.1f, %.1f, %.1f after; "
                "times are wall times on this shared machine.\n",
                loadBefore[0], loadBefore[1], loadBefore[2], loadAfter[0], loadAfter[1],
                loadAfter[2]);
  if (!jsonPath.empty()) {
    bench::writeJson(jsonPath, j);
  } else {
    std::printf("\n```json\n%s\n```\n", j["intel"]["summary"].dump().c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  CLI::App app{"The planning figures in one run, each beside its baseline: the simulation study "
               "(SFGMP vs RKHS) on its world and on random worlds, and SFGMP on the Intel-Lab "
               "map against the straight line and RKHS.",
               "bench_planning"};
  bench::addDataDir(app, args.dataDir);
  app.add_option("--map", args.mapPath,
                 "Intel-Lab Hilbert map (.hmap); default: fitted as scripts/reproduce.sh does");
  app.add_option("--reps", args.reps, "SFGMP seeds per Intel pair")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--worlds", args.worlds, "Random worlds of the robustness study")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--json", args.jsonPath, "Write every figure as JSON to this file");
  return bench::run(app, argc, argv, [&] { benchmark(args); });
}
