/// \file bench_replan.cpp
/// \brief Warm-start replanning (issue 9 item 6) beside planning from scratch, on the Intel-Lab
/// map: after new scans that block the current path are inserted into the map, the time and
/// success of SfgmpPlanner::replan (the rest of the previous GP path as prior, the lattice
/// updated where the scans changed the map) against a new SfgmpPlanner::solve from the robot's
/// position (whose lattice is rebuilt: the map's revision changed).
///
///   bench_replan [--map intel.hmap] [--pairs datasets/intel_pairs.csv] [--reps N] [--json FILE]
///                [--quick]
///
/// Per pair and repetition r (SFGMP seed r): plan (default options) from start to goal; the robot
/// is at 25 % of the path's length; a 2 m wall perpendicular to the path appears at 55 %, seen by
/// 5 laser scans from the path point at 45 % (beams every 0.5 degree that hit the wall; each beam
/// gives free points along it and an occupied point at the hit, as `sfgmp convert` samples logs),
/// inserted with HilbertMap::partialFit. Then, on the updated map:
///  - warm: planner.replan(previous, robot, goal, changed box), the box bounding the new points
///    grown by the features' support (so the lattice is refreshed there only);
///  - warm, no box: planner.replan(previous, robot, goal) (the lattice is rebuilt);
///  - scratch: SfgmpPlanner(map).solve(robot, goal) with default options (lattice rebuilt).
/// Success: evaluatePath on the updated map. Times are wall-clock medians (state the load).

#include "bench_common.hpp"

#include "sfgmp/dataset.hpp"
#include "sfgmp/hilbert_map.hpp"
#include "sfgmp/io/carmen.hpp"
#include "sfgmp/io/csv.hpp"
#include "sfgmp/io/map_file.hpp"
#include "sfgmp/sfgmp_planner.hpp"
#include "sfgmp/statistics.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#ifndef SFGMP_SOURCE_DIR
#define SFGMP_SOURCE_DIR "."
#endif

namespace {

using namespace sfgmp;

struct Args {
  std::string dataDir, map, json;
  std::string pairs = SFGMP_SOURCE_DIR "/datasets/intel_pairs.csv";
  int reps = 3;
  bool quick = false;
};

/// The point at a fraction of a polyline's arc length, and the unit tangent there.
std::pair<Vec<2>, Vec<2>> along(const PointSet<2>& path, double fraction) {
  const double total = pathLength<2>(path);
  double s = 0;
  for (Eigen::Index i = 0; i + 1 < path.rows(); ++i) {
    const Vec<2> a = path.row(i).transpose(), b = path.row(i + 1).transpose();
    const double len = (b - a).norm();
    if (s + len >= fraction * total && len > 0) {
      const double f = (fraction * total - s) / len;
      return {a + f * (b - a), (b - a) / len};
    }
    s += len;
  }
  const Vec<2> end = path.row(path.rows() - 1).transpose();
  return {end, Vec<2>(1, 0)};
}

/// Laser scans from `sensor` of the wall segment [a, b]: only the beams that hit it.
std::vector<LaserScan> scansOfWall(const Vec<2>& sensor, const Vec<2>& a, const Vec<2>& b,
                                   int count) {
  LaserScan scan;
  scan.x = sensor[0];
  scan.y = sensor[1];
  scan.theta = 0;
  scan.maxRange = 40;
  const double pi = 3.14159265358979323846;
  for (int k = 0; k < 720; ++k) {
    const double angle = -pi + k * (pi / 360);
    const Vec<2> d(std::cos(angle), std::sin(angle));
    // sensor + r d = a + u (b - a), u in [0, 1], r > 0.
    const Vec<2> e = b - a;
    const double det = d[0] * (-e[1]) - d[1] * (-e[0]);
    if (std::abs(det) < 1e-12) continue;
    const Vec<2> rhs = a - sensor;
    const double r = (rhs[0] * (-e[1]) - rhs[1] * (-e[0])) / det;
    const double u = (d[0] * rhs[1] - d[1] * rhs[0]) / det;
    if (r > 0.05 && u >= 0 && u <= 1) {
      scan.angles.push_back(angle);
      scan.ranges.push_back(r);
    }
  }
  return std::vector<LaserScan>(static_cast<std::size_t>(count), scan);
}

struct Variant {
  const char* name;
  std::vector<double> ms, buildMs;
  int ok = 0, runs = 0, kept = 0;  // kept: the returned path started from the previous one
};

void benchmark(const Args& args) {
  const HilbertMap<2> base = [&] {
    if (!args.map.empty()) return io::loadMapAs<2>(args.map);
    const std::string log = args.dataDir + "/intel/intel.gfs.log";
    std::fprintf(stderr, "bench_replan: fitting the Intel map from %s (sfgmp fit defaults)\n",
                 log.c_str());
    return HilbertMap<2>::fit(scansToPoints(io::readCarmenLog(log).scans, ScanSamplingOptions{}),
                              HilbertMapOptions::defaultsFor(FeatureKind::Sparse));
  }();
  std::vector<StartGoal<2>> pairs = io::readPairs<2>(args.pairs);
  if (args.quick) {
    decltype(pairs) some;
    for (std::size_t i = 0; i < pairs.size(); i += 4) some.push_back(pairs[i]);
    pairs = some;
  }
  // Where a sparse feature's weight change is felt: its support radius (kernel above cutoff).
  const HilbertMapOptions& mo = base.options();
  const double support = mo.features == FeatureKind::Sparse
                             ? std::sqrt(-std::log(mo.cutoff) / mo.gamma) + mo.spacing
                             : std::numeric_limits<double>::infinity();

  Variant warm{"warm start, lattice refreshed in the changed box", {}, {}, 0, 0, 0};
  Variant warmFull{"warm start, lattice rebuilt", {}, {}, 0, 0, 0};
  Variant scratch{"from scratch (auto), lattice rebuilt", {}, {}, 0, 0, 0};
  int blocked = 0, cases = 0, firstFailed = 0;
  const std::vector<double> loadBefore = bench::loadAverage();
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t p = 0; p < pairs.size(); ++p)
    for (int r = 0; r < args.reps; ++r) {
      HilbertMap<2> map = base;
      SfgmpOptions<2> so;
      so.seed = static_cast<std::uint64_t>(r);
      SfgmpPlanner<2> planner(map, so);
      const Vec<2> start = pairs[p].start, goal = pairs[p].goal;
      const SfgmpResult<2> first = planner.solve(start, goal);
      if (!first.metrics.success) {
        ++firstFailed;
        continue;
      }
      const Vec<2> robot = along(first.path, 0.25).first;
      const auto [centre, tangent] = along(first.path, 0.55);
      const Vec<2> normal(-tangent[1], tangent[0]);
      const Vec<2> sensor = along(first.path, 0.45).first;
      LabelledPoints<2> inserted;
      ScanSamplingOptions ss;
      ss.seed = 100 * p + static_cast<std::uint64_t>(r);
      const auto scans = scansOfWall(sensor, centre - normal, centre + normal, 5);
      for (const LaserScan& scan : scans) {
        ++ss.seed;
        const LabelledPoints<2> pts = scansToPoints(std::vector<LaserScan>{scan}, ss);
        map.partialFit(pts);
        inserted.append(pts);
      }
      ++cases;
      const bool isBlocked = !evaluatePath<2>(map, first.path, start, goal).success;
      blocked += isBlocked ? 1 : 0;
      Box<2> changed = inserted.bounds();
      changed.lo.array() -= support;
      changed.hi.array() += support;

      nlohmann::json row = {{"pair", p}, {"rep", r}, {"blocked", isBlocked}};
      const auto record = [&](Variant& v, const SfgmpResult<2>& res, const char* key) {
        const bool ok = evaluatePath<2>(map, res.path.rows() >= 2 ? res.path : first.path, robot,
                                        goal)
                            .success &&
                        res.path.rows() >= 2;
        ++v.runs;
        v.ok += ok ? 1 : 0;
        v.kept += res.init.used == Initialisation::Warm ? 1 : 0;
        v.ms.push_back(res.planSeconds * 1e3);
        v.buildMs.push_back(res.init.buildSeconds * 1e3);
        row[key] = {{"success", ok},
                    {"ms", res.planSeconds * 1e3},
                    {"build_ms", res.init.buildSeconds * 1e3},
                    {"used", toString(res.init.used)},
                    {"length", res.metrics.length},
                    {"max_occupancy", res.metrics.maxOccupancy}};
      };
      {
        SfgmpPlanner<2> again(map, so);  // its lattice: built for the changed map
        record(warmFull, again.replan(first, robot, goal), "warm_rebuilt");
      }
      GlobalPlanner<2>::clearCache();  // the rebuilt lattice must not serve the next variants
      {
        SfgmpPlanner<2> fresh(map, so);
        record(scratch, fresh.solve(robot, goal), "scratch");
      }
      GlobalPlanner<2>::clearCache();
      {
        // The first planner's lattice (pre-change); refresh it where the scans changed the map.
        record(warm, planner.replan(first, robot, goal, changed), "warm");
      }
      rows.push_back(row);
      std::fprintf(stderr, "bench_replan: pair %zu rep %d done\n", p, r);
    }

  std::printf("# Replanning after new scans block the path (Intel map, %zu pairs x %d reps)\n\n",
              pairs.size(), args.reps);
  std::printf("%d cases (%d first plans failed and were skipped); the new wall blocked the previous "
              "path in %d\n\n",
              cases, firstFailed, blocked);
  std::printf("| variant | success | median time (ms, lattice work excluded) | median lattice "
              "refresh / rebuild (ms) | kept the previous corridor |\n|---|---:|---:|---:|---:|\n");
  nlohmann::json summary;
  for (const Variant* v : {&warm, &warmFull, &scratch}) {
    std::printf("| %s | %d/%d | %.1f | %.1f | %d |\n", v->name, v->ok, v->runs, median(v->ms),
                median(v->buildMs), v->kept);
    summary.push_back({{"variant", v->name},
                       {"successes", v->ok},
                       {"runs", v->runs},
                       {"median_ms", median(v->ms)},
                       {"median_lattice_ms", median(v->buildMs)},
                       {"kept_previous", v->kept}});
  }
  const std::vector<double> loadAfter = bench::loadAverage();
  if (loadBefore.size() == 3 && loadAfter.size() == 3)
    std::printf("\nLoad average (1, 5, 15 min): %.1f, %.1f, %.1f before, %.1f, %.1f, %.1f after "
                "(wall times on a shared machine).\n",
                loadBefore[0], loadBefore[1], loadBefore[2], loadAfter[0], loadAfter[1],
                loadAfter[2]);
  nlohmann::json j = {{"summary", summary},
                      {"cases", rows},
                      {"blocked", blocked},
                      {"load_average_before", loadBefore},
                      {"load_average_after", loadAfter}};
  if (!args.json.empty())
    bench::writeJson(args.json, j);
  else
    std::printf("\n%s\n", summary.dump().c_str());
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  CLI::App app{"Warm-start replanning after new scans block the path, beside planning from "
               "scratch, on the Intel map: time and success.",
               "bench_replan"};
  bench::addDataDir(app, args.dataDir);
  app.add_option("--map", args.map, "Hilbert map (.hmap); default: fitted from the Intel log");
  app.add_option("--pairs", args.pairs, "Pairs CSV")->capture_default_str();
  app.add_option("--reps", args.reps, "Repetitions (SFGMP seeds) per pair (--quick: 1)")
      ->check(CLI::PositiveNumber);
  app.add_option("--json", args.json, "Write the figures as JSON");
  app.add_flag("--quick", args.quick, "Every 4th pair, 1 repetition");
  return bench::run(app, argc, argv, [&] {
    if (args.quick && app.count("--reps") == 0) args.reps = 1;
    benchmark(args);
  });
}
