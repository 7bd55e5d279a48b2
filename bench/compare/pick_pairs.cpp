/// \file pick_pairs.cpp
/// \brief Picks the start-goal pairs of datasets/intel_pairs.csv from the robot poses of the
/// Intel-Lab log, deterministically (the procedure is documented in datasets/pairs.md).
///
///   sfgmp_pick_pairs --map intel.hmap [--log LOG] [--out pairs.csv] [--per-bin 8]   (--help)
///
/// 1. Candidates: the laser poses of the log's FLASER scans, in log order, that are clear on
///    the map — occupancy below --clear-threshold (0.3) at the pose and at 16 points on a
///    circle of --clear-radius (0.3 m) around it — thinned so that no two are closer than
///    --spacing (2 m) (a pose is kept when it is that far from every pose kept before it).
/// 2. Distances: the shortest 8-connected path between candidates on a --cell (0.1 m) grid
///    over the map's bounds whose free cells have occupancy < 0.5 at their centre (Dijkstra):
///    a proxy for the length of a collision-free path, and a proof of connectivity.
/// 3. Selection, in three bins of that grid-path length, long first: [20, 35) m (cross-building,
///    like the paper's 21 m path), [12, 20) m, [5, 12) m; straight-line distance >= 4 m. Per
///    bin, --per-bin pairs chosen greedily for spread: the first is the pair whose length is
///    closest to 21 m (long bin) or the bin's longest pair (other bins); each next one
///    maximises the smaller of its endpoints' distances to all endpoints chosen so far (ties:
///    the longer pair, then log order); an endpoint is used at most once.
/// Prints one markdown row per pair (for datasets/pairs.md) and writes the CSV atomically.

#include "bench_common.hpp"

#include "sfgmp/io/carmen.hpp"
#include "sfgmp/io/csv.hpp"
#include "sfgmp/io/map_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

namespace {

namespace bench = sfgmp::bench;
using sfgmp::Vec;

struct Args {
  std::string map;
  std::string log;
  std::string out = "intel_pairs.csv";
  double clearRadius = 0.3;
  double clearThreshold = 0.3;
  double spacing = 2.0;
  double cell = 0.1;
  int perBin = 8;
};

struct Candidate {
  int scan;          // index of the scan in the log
  long line;         // its line in the log
  Vec<2> pose;       // laser position (m)
  double clearance;  // max occupancy on the clearance circle
};

/// Occupancy grid of the map's bounds for the distance transform: cells free when the
/// occupancy at their centre is below 0.5.
struct Grid : sfgmp::bench::Grid {
  Vec<2> origin = Vec<2>::Zero();
  int index(const Vec<2>& p) const {
    const int ix = static_cast<int>(std::floor((p.x() - origin.x()) / cell));
    const int iy = static_cast<int>(std::floor((p.y() - origin.y()) / cell));
    if (ix < 0 || iy < 0 || ix >= nx || iy >= ny) return -1;
    return iy * nx + ix;
  }
};

using sfgmp::bench::PairChoice;

void pick(const Args& args) {
  {
    const sfgmp::HilbertMap<2> map = sfgmp::io::loadMapAs<2>(args.map);
    const sfgmp::io::CarmenLog log = sfgmp::io::readCarmenLog(args.log);
    const sfgmp::Box<2> bounds = map.bounds();

    // 1. Clear, thinned candidate poses.
    std::vector<Candidate> candidates;
    for (std::size_t i = 0; i < log.scans.size(); ++i) {
      const Vec<2> p(log.scans[i].x, log.scans[i].y);
      if (!bounds.contains(p)) continue;
      double worst = map.occupancy(p);
      for (int k = 0; k < 16; ++k) {
        const double t = 2 * M_PI * k / 16;
        worst = std::max(worst, map.occupancy(Vec<2>(
                                    p + args.clearRadius * Vec<2>(std::cos(t), std::sin(t)))));
      }
      if (worst >= args.clearThreshold) continue;
      bool farEnough = true;
      for (const auto& c : candidates)
        if ((c.pose - p).norm() < args.spacing) {
          farEnough = false;
          break;
        }
      if (farEnough)
        candidates.push_back({static_cast<int>(i), log.scanLines[i], p, worst});
    }
    std::fprintf(stderr, "pick_pairs: %zu scans, %zu clear thinned candidates\n",
                 log.scans.size(), candidates.size());

    // 2. Grid distances between candidates.
    Grid g;
    g.cell = args.cell;
    g.origin = bounds.lo;
    g.nx = static_cast<int>(std::ceil((bounds.hi.x() - bounds.lo.x()) / g.cell));
    g.ny = static_cast<int>(std::ceil((bounds.hi.y() - bounds.lo.y()) / g.cell));
    g.free.assign(static_cast<std::size_t>(g.nx) * static_cast<std::size_t>(g.ny), 0);
    for (int y = 0; y < g.ny; ++y)
      for (int x = 0; x < g.nx; ++x) {
        const Vec<2> c = g.origin + g.cell * Vec<2>(x + 0.5, y + 0.5);
        g.free[static_cast<std::size_t>(y * g.nx + x)] = map.occupancy(c) < 0.5;
      }
    const std::size_t n = candidates.size();
    std::vector<int> cellOf(n);
    for (std::size_t i = 0; i < n; ++i) cellOf[i] = g.index(candidates[i].pose);
    std::vector<std::vector<double>> geo(n, std::vector<double>(n, INFINITY));
    for (std::size_t i = 0; i < n; ++i) {
      if (cellOf[i] < 0 || !g.free[static_cast<std::size_t>(cellOf[i])]) continue;
      const auto dist = sfgmp::bench::gridDistances(g, cellOf[i], /*cornerCutting=*/false);
      for (std::size_t j = 0; j < n; ++j)
        if (cellOf[j] >= 0) geo[i][j] = dist[static_cast<std::size_t>(cellOf[j])];
    }

    // 3. Binned, spread-out selection.
    struct Bin {
      double lo, hi;
      bool aimAt21;
    };
    const Bin bins[3] = {{20, 35, true}, {12, 20, false}, {5, 12, false}};
    std::vector<PairChoice> chosen;
    std::vector<char> used(n, 0);
    for (const Bin& bin : bins) {
      std::vector<PairChoice> pool;
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j) {
          const double L = geo[i][j];
          const double S = (candidates[i].pose - candidates[j].pose).norm();
          if (std::isfinite(L) && L >= bin.lo && L < bin.hi && S >= 4.0)
            pool.push_back({static_cast<int>(i), static_cast<int>(j), L, S});
        }
      const int picked = bench::pickSpread(
          pool,
          [&](const PairChoice& c) { return bin.aimAt21 ? -std::abs(c.geodesic - 21.0) : c.geodesic; },
          [&](int i, int j) {
            return (candidates[static_cast<std::size_t>(i)].pose -
                    candidates[static_cast<std::size_t>(j)].pose)
                .norm();
          },
          args.perBin, used, chosen);
      if (picked < args.perBin)
        std::fprintf(stderr, "pick_pairs: only %d pair(s) in the [%g, %g) m bin\n", picked,
                     bin.lo, bin.hi);
    }

    std::vector<sfgmp::StartGoal<2>> pairs;
    std::printf("| pair | start (m) | goal (m) | start scan (log line) | goal scan (log line) | "
                "straight (m) | grid path (m) | max p on clearance circles |\n"
                "| ---: | --- | --- | ---: | ---: | ---: | ---: | ---: |\n");
    for (std::size_t k = 0; k < chosen.size(); ++k) {
      const Candidate& a = candidates[static_cast<std::size_t>(chosen[k].a)];
      const Candidate& b = candidates[static_cast<std::size_t>(chosen[k].b)];
      pairs.push_back({a.pose, b.pose});
      std::printf("| %zu | (%.3f, %.3f) | (%.3f, %.3f) | %d (%ld) | %d (%ld) | %.2f | %.2f | "
                  "%.3f |\n",
                  k, a.pose.x(), a.pose.y(), b.pose.x(), b.pose.y(), a.scan, a.line, b.scan,
                  b.line, chosen[k].straight, chosen[k].geodesic,
                  std::max(a.clearance, b.clearance));
    }
    sfgmp::io::writePairs<2>(pairs, args.out);
    std::fprintf(stderr, "pick_pairs: wrote %zu pairs to %s\n", pairs.size(), args.out.c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  std::string dataDir;
  CLI::App app{"Picks the start-goal pairs of datasets/intel_pairs.csv from the robot poses of "
               "the Intel-Lab log, deterministically (datasets/pairs.md).",
               "sfgmp_pick_pairs"};
  bench::addDataDir(app, dataDir);
  app.add_option("--map", args.map, "Hilbert map (.hmap) the pairs are picked on")->required();
  app.add_option("--log", args.log, "CARMEN log (default: DATA_DIR/intel/intel.gfs.log)");
  app.add_option("--out", args.out, "Pairs CSV to write")->capture_default_str();
  app.add_option("--per-bin", args.perBin, "Pairs per length bin")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--clear-radius", args.clearRadius, "Radius of the clearance circle (m)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--clear-threshold", args.clearThreshold,
                 "Occupancy below which a pose and its circle are clear")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--spacing", args.spacing, "Minimum distance between candidates (m)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--cell", args.cell, "Grid cell of the shortest paths (m)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  return bench::run(app, argc, argv, [&] {
    if (args.log.empty()) args.log = dataDir + "/intel/intel.gfs.log";
    pick(args);
  });
}
