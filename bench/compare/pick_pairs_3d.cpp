/// \file pick_pairs_3d.cpp
/// \brief Picks start-goal pairs for a ball robot in a 3D Hilbert map (e.g. an OctoMap fitted
/// with `sfgmp fit`), deterministically from the map's free space; the procedure behind
/// datasets/geb079_pairs.csv (documented in datasets/pairs.md).
///
///   sfgmp_pick_pairs_3d --map geb079.hmap [--out pairs.csv] [--radius 0.2] ...   (--help)
///
/// 1. Candidates: the nodes of a --lattice (1 m) lattice over the map's bounds (first node half
///    a step inside the low corner; x fastest, then y, then z) whose ball of --clear-radius
///    (0.4 m) is clear: occupancy below --clear-threshold (0.3) at the node and at its body
///    points (discBody: the ball's boundary at most the map's resolution apart). With sparse
///    features unobserved space keeps the prior p = 0.5, so candidates lie in observed free
///    space.
/// 2. Distances: the shortest 26-connected path (no corner cutting) between candidates on a
///    --cell (0.2 m) grid over the bounds whose cells are free for the robot: the largest
///    occupancy under a ball of --radius (0.2 m) centred on the cell (discBody at the map's
///    resolution) is below 0.5 (Dijkstra): a proxy for the length of a collision-free path and
///    a proof that the pair is connected for the robot.
/// 3. Selection: bins of that length given by --bins (edges, m; default 20,40 / 10,20 / 4,10,
///    long first), straight-line distance at least --min-straight (3 m), --per-bin pairs per
///    bin: the first the bin's longest pair, each next one maximising the smaller of its two
///    endpoints' distances to the endpoints chosen so far (ties: the longer pair, then lattice
///    order); a candidate is used at most once.
/// Prints one markdown row per pair (for datasets/pairs.md) and writes the CSV atomically.

#include "bench_common.hpp"

#include "sfgmp/footprint_field.hpp"
#include "sfgmp/io/csv.hpp"
#include "sfgmp/io/map_file.hpp"
#include "sfgmp/memory_budget.hpp"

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
  std::string out = "pairs_3d.csv";
  double radius = 0.2;
  double clearRadius = 0.4;
  double clearThreshold = 0.3;
  double lattice = 1.0;
  double cell = 0.2;
  double minStraight = 3.0;
  std::vector<double> bins = {20, 40, 10, 20, 4, 10};
  int perBin = 4;
};

struct Candidate {
  int node;          // lattice index (x fastest)
  Vec<3> p;          // position (m)
  double clearance;  // max occupancy on the clearance ball
};

using sfgmp::bench::PairChoice;

void pick(const Args& args) {
  if (args.bins.size() % 2 != 0 || args.bins.empty())
    throw std::runtime_error("--bins needs pairs of edges lo,hi");
  const sfgmp::HilbertMap<3> map = sfgmp::io::loadMapAs<3>(args.map);
  const sfgmp::Box<3> bounds = map.bounds();
  const double res = map.resolution();

  // 1. Clear lattice nodes.
  const sfgmp::FootprintField<3> clearBall(map, sfgmp::discBody<3>(args.clearRadius, res));
  int n[3];
  for (int a = 0; a < 3; ++a)
    n[a] = std::max(1, static_cast<int>(std::floor((bounds.hi[a] - bounds.lo[a]) / args.lattice)));
  sfgmp::checkMemory(static_cast<double>(n[0]) * n[1] * n[2], sizeof(Vec<3>), "--lattice nodes");
  sfgmp::PointSet<3> nodes(static_cast<Eigen::Index>(n[0]) * n[1] * n[2], 3);
  for (int k = 0, i = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int l = 0; l < n[0]; ++l, ++i)
        nodes.row(i) = (bounds.lo + args.lattice * Vec<3>(l + 0.5, j + 0.5, k + 0.5)).transpose();
  Eigen::VectorXd clear(nodes.rows());
  clearBall.occupancyBatch(nodes, clear);
  std::vector<Candidate> candidates;
  for (Eigen::Index i = 0; i < nodes.rows(); ++i)
    if (clear[i] < args.clearThreshold)
      candidates.push_back({static_cast<int>(i), nodes.row(i).transpose(), clear[i]});
  std::fprintf(stderr, "pick_pairs_3d: %ld lattice nodes, %zu clear candidates\n",
               static_cast<long>(nodes.rows()), candidates.size());

  // 2. Grid distances for the robot's ball.
  const sfgmp::FootprintField<3> robot(map, sfgmp::discBody<3>(args.radius, res));
  bench::Grid g;
  g.cell = args.cell;
  g.nx = static_cast<int>(std::ceil((bounds.hi.x() - bounds.lo.x()) / g.cell));
  g.ny = static_cast<int>(std::ceil((bounds.hi.y() - bounds.lo.y()) / g.cell));
  g.nz = static_cast<int>(std::ceil((bounds.hi.z() - bounds.lo.z()) / g.cell));
  const double cells = static_cast<double>(g.nx) * g.ny * g.nz;
  sfgmp::checkMemory(cells, 3 * sizeof(double) + 1, "--cell grid");
  sfgmp::PointSet<3> centres(static_cast<Eigen::Index>(cells), 3);
  for (int k = 0, i = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int l = 0; l < g.nx; ++l, ++i)
        centres.row(i) = (bounds.lo + g.cell * Vec<3>(l + 0.5, j + 0.5, k + 0.5)).transpose();
  Eigen::VectorXd q(centres.rows());
  robot.occupancyBatch(centres, q);
  g.free.resize(static_cast<std::size_t>(centres.rows()));
  for (Eigen::Index i = 0; i < centres.rows(); ++i) g.free[static_cast<std::size_t>(i)] = q[i] < 0.5;
  auto cellOf = [&](const Vec<3>& p) {
    const Vec<3> r = (p - bounds.lo) / g.cell;
    const int x = static_cast<int>(r.x()), y = static_cast<int>(r.y()), z = static_cast<int>(r.z());
    if (x < 0 || y < 0 || z < 0 || x >= g.nx || y >= g.ny || z >= g.nz) return -1;
    return (z * g.ny + y) * g.nx + x;
  };
  const std::size_t nc = candidates.size();
  std::vector<std::vector<double>> geo(nc, std::vector<double>(nc, INFINITY));
  for (std::size_t i = 0; i < nc; ++i) {
    const int c = cellOf(candidates[i].p);
    if (c < 0 || !g.free[static_cast<std::size_t>(c)]) continue;
    const auto dist = bench::gridDistances(g, c, /*cornerCutting=*/false);
    for (std::size_t j = 0; j < nc; ++j) {
      const int d = cellOf(candidates[j].p);
      if (d >= 0) geo[i][j] = dist[static_cast<std::size_t>(d)];
    }
  }

  // 3. Binned, spread-out selection.
  std::vector<PairChoice> chosen;
  std::vector<char> used(nc, 0);
  for (std::size_t b = 0; b < args.bins.size(); b += 2) {
    const double lo = args.bins[b], hi = args.bins[b + 1];
    std::vector<PairChoice> pool;
    for (std::size_t i = 0; i < nc; ++i)
      for (std::size_t j = i + 1; j < nc; ++j) {
        const double L = geo[i][j];
        const double S = (candidates[i].p - candidates[j].p).norm();
        if (std::isfinite(L) && L >= lo && L < hi && S >= args.minStraight)
          pool.push_back({static_cast<int>(i), static_cast<int>(j), L, S});
      }
    const int picked = bench::pickSpread(
        pool, [](const PairChoice& c) { return c.geodesic; },
        [&](int i, int j) {
          return (candidates[static_cast<std::size_t>(i)].p - candidates[static_cast<std::size_t>(j)].p)
              .norm();
        },
        args.perBin, used, chosen);
    if (picked < args.perBin)
      std::fprintf(stderr, "pick_pairs_3d: only %d pair(s) in the [%g, %g) m bin\n", picked, lo,
                   hi);
  }

  std::vector<sfgmp::StartGoal<3>> pairs;
  std::printf("| pair | start (m) | goal (m) | straight (m) | grid path (m) | max p on clearance "
              "balls |\n| ---: | --- | --- | ---: | ---: | ---: |\n");
  for (std::size_t k = 0; k < chosen.size(); ++k) {
    const Candidate& a = candidates[static_cast<std::size_t>(chosen[k].a)];
    const Candidate& b = candidates[static_cast<std::size_t>(chosen[k].b)];
    pairs.push_back({a.p, b.p});
    std::printf("| %zu | (%.3f, %.3f, %.3f) | (%.3f, %.3f, %.3f) | %.2f | %.2f | %.3f |\n", k,
                a.p.x(), a.p.y(), a.p.z(), b.p.x(), b.p.y(), b.p.z(), chosen[k].straight,
                chosen[k].geodesic, std::max(a.clearance, b.clearance));
  }
  sfgmp::io::writePairs<3>(pairs, args.out);
  std::fprintf(stderr, "pick_pairs_3d: wrote %zu pairs to %s\n", pairs.size(), args.out.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  CLI::App app{"Picks start-goal pairs for a ball robot from the free space of a 3D Hilbert map, "
               "deterministically (datasets/pairs.md).",
               "sfgmp_pick_pairs_3d"};
  app.add_option("--map", args.map, "3D Hilbert map (.hmap) the pairs are picked on")->required();
  app.add_option("--out", args.out, "Pairs CSV to write")->capture_default_str();
  app.add_option("--radius", args.radius, "Robot ball radius for the connectivity grid (m)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--clear-radius", args.clearRadius, "Radius of the clearance ball (m)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--clear-threshold", args.clearThreshold,
                 "Occupancy below which a node and its ball are clear")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--lattice", args.lattice, "Spacing of the candidate lattice (m)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--cell", args.cell, "Grid cell of the shortest paths (m)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--min-straight", args.minStraight, "Minimum straight-line distance (m)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--bins", args.bins, "Length bins lo,hi,lo,hi,... (m), in selection order")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--per-bin", args.perBin, "Pairs per length bin")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  return bench::run(app, argc, argv, [&] { pick(args); });
}
