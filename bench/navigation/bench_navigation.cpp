/// \file bench_navigation.cpp
/// \brief Navigation in MRPT on the Intel-Lab map, every figure beside its baseline in the same
/// run:
///  0. The widest passage of every pair on both maps: the largest disc joining start and goal
///     in the free space (and the clearance of the ends), the ceiling of any planner at a radius.
///  1. CSfgmpPathPlanner on the Hilbert map beside mrpt::nav::PlannerSimple2D on MRPT's grid
///     built from the same scans, both with PlannerSimple2D's defaults (robot radius 0.35 m,
///     threshold 0.5, 0.4 m steps), on every pair of datasets/intel_pairs.csv: found, and
///     whether the returned path (origin, then its points joined by straight steps) keeps the
///     robot's disc below p = 0.5 on the Hilbert map and on the grid, checked every centimetre;
///     length and time.
///  2. `navigate` (sfgmp::mrpt::SfgmpNavigation, MRPT's reactive navigator driving a simulated
///     differential-drive robot along CSfgmpPathPlanner's waypoints) on the medium and short
///     pairs (8-23): reached, collisions, max occupancy under the footprint, simulated time,
///     length driven, replans; beside the same navigation following PlannerSimple2D's path on
///     the grid (SfgmpNavigation::setPathSource).
/// The map is the one the pairs were picked on (datasets/pairs.md: `sfgmp convert` and
/// `sfgmp fit` defaults on all 910 scans), unless --map is given.

#include "bench_common.hpp"

#include "sfgmp/footprint_field.hpp"
#include "sfgmp/io/atomic_file.hpp"
#include "sfgmp/io/carmen.hpp"
#include "sfgmp/io/csv.hpp"
#include "sfgmp/io/map_file.hpp"
#include "sfgmp/mrpt/CSfgmpPathPlanner.h"
#include "sfgmp/mrpt/grid_baseline.hpp"
#include "sfgmp/mrpt/navigation.hpp"

#include <CLI/CLI.hpp>
#include <mrpt/config/CConfigFile.h>
#include <mrpt/config/CConfigFileMemory.h>
#include <mrpt/nav/planners/PlannerSimple2D.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <memory>
#include <queue>
#include <string>
#include <utility>
#include <vector>

namespace {

using sfgmp::Vec;
using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point a) {
  return std::chrono::duration<double>(Clock::now() - a).count();
}

// Max occupancy under `body` along origin -> path[0] -> ... sampled every centimetre.
double maxAlong(const sfgmp::OccupancyField<2>& field, const std::vector<Vec<2>>& body,
                const Vec<2>& origin, const std::deque<mrpt::math::TPoint2D>& path,
                double* length) {
  const sfgmp::FootprintField<2> f(field, body);
  double q = f.occupancy(origin), len = 0;
  Vec<2> a = origin;
  for (const auto& p : path) {
    const Vec<2> b(p.x, p.y);
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.01)));
    for (int k = 1; k <= n; ++k)
      q = std::max(q, f.occupancy(Vec<2>(a + (b - a) * (static_cast<double>(k) / n))));
    len += (b - a).norm();
    a = b;
  }
  if (length) *length = len;
  return q;
}

// `field`'s occupancy on a lattice of spacing h (m) over its bounds: nx x ny nodes, row-major,
// node (x, y) at bounds.lo + h (x, y).
Eigen::VectorXd sampleLattice(const sfgmp::OccupancyField<2>& field, double h, int& nx, int& ny) {
  const sfgmp::Box<2> b = field.bounds();
  nx = static_cast<int>((b.hi.x() - b.lo.x()) / h) + 1;
  ny = static_cast<int>((b.hi.y() - b.lo.y()) / h) + 1;
  sfgmp::PointSet<2> nodes(static_cast<Eigen::Index>(nx) * ny, 2);
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) nodes.row(y * nx + x) << b.lo.x() + x * h, b.lo.y() + y * h;
  Eigen::VectorXd p(nodes.rows());
  field.occupancyBatch(nodes, p);
  return p;
}

// Which pairs are connected in the free space of `field` seen through `body`: 8-connected
// components of a lattice of `h` (m) whose nodes have footprint occupancy < 0.5. The ceiling of
// what any planner can reach at that footprint (up to the lattice's resolution).
std::vector<bool> connectedPairs(const sfgmp::OccupancyField<2>& field,
                                 const std::vector<Vec<2>>& body,
                                 const std::vector<sfgmp::StartGoal<2>>& pairs, double h) {
  const sfgmp::FootprintField<2> f(field, body);
  const sfgmp::Box<2> b = field.bounds();
  int nx = 0, ny = 0;
  const Eigen::VectorXd p = sampleLattice(f, h, nx, ny);
  std::vector<int> label(static_cast<std::size_t>(p.size()), -1);
  int components = 0;
  for (Eigen::Index k = 0; k < p.size(); ++k) {
    if (!(p[k] < 0.5) || label[k] >= 0) continue;
    std::vector<Eigen::Index> stack{k};
    label[k] = components;
    while (!stack.empty()) {
      const Eigen::Index u = stack.back();
      stack.pop_back();
      const int ux = static_cast<int>(u % nx), uy = static_cast<int>(u / nx);
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int vx = ux + dx, vy = uy + dy;
          if (vx < 0 || vy < 0 || vx >= nx || vy >= ny) continue;
          const Eigen::Index v = static_cast<Eigen::Index>(vy) * nx + vx;
          if (p[v] < 0.5 && label[v] < 0) {
            label[v] = components;
            stack.push_back(v);
          }
        }
    }
    ++components;
  }
  const auto node = [&](const Vec<2>& x) {
    const long cx = std::lround((x.x() - b.lo.x()) / h), cy = std::lround((x.y() - b.lo.y()) / h);
    return label[static_cast<std::size_t>(cy * nx + cx)];
  };
  std::vector<bool> out;
  for (const auto& q : pairs) {
    const int a = node(q.start), c = node(q.goal);
    out.push_back(a >= 0 && a == c && f.occupancy(q.start) < 0.5 && f.occupancy(q.goal) < 0.5);
  }
  return out;
}

// Squared Euclidean distance transform in one dimension (Felzenszwalb & Huttenlocher 2012): f
// holds 0 at the sites and +inf elsewhere on input, the squared distance (in samples) to the
// nearest site on output.
void edt1d(std::vector<double>& f) {
  const int n = static_cast<int>(f.size());
  std::vector<double> d(f.size()), z(f.size() + 1);
  std::vector<int> v(f.size());
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (!std::isfinite(f[q])) continue;
    double s = -std::numeric_limits<double>::infinity();
    while (k >= 0) {
      s = ((f[q] + double(q) * q) - (f[v[k]] + double(v[k]) * v[k])) / (2.0 * (q - v[k]));
      if (s > z[k]) break;
      --k;
    }
    ++k;
    v[k] = q;
    z[k] = k == 0 ? -std::numeric_limits<double>::infinity() : s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  if (k < 0) return;  // no site: all +inf
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[j + 1] < q) ++j;
    d[q] = double(q - v[j]) * (q - v[j]) + f[v[j]];
  }
  f = d;
}

// The widest passage between each pair: on a lattice of nodes (nx x ny, spacing h, node (0, 0)
// at lo) of which `occupied` marks the obstacles, the clearance of a node is its distance to
// the nearest occupied node, and a pair's bottleneck is the largest r such that start and goal
// are joined by an 8-connected chain of nodes of clearance > r: the largest disc robot that can
// pass (at the lattice's resolution), including the clearance of start and goal themselves.
// Returns per pair {bottleneck, start clearance, goal clearance} (m).
struct Passage {
  double bottleneck = 0, start = 0, goal = 0;
};
std::vector<Passage> widestPassages(const std::vector<char>& occupied, int nx, int ny, double h,
                                    const Vec<2>& lo,
                                    const std::vector<sfgmp::StartGoal<2>>& pairs) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> d2(occupied.size());
  {
    std::vector<double> col(static_cast<std::size_t>(ny)), row(static_cast<std::size_t>(nx));
    for (int x = 0; x < nx; ++x) {
      for (int y = 0; y < ny; ++y) col[y] = occupied[std::size_t(y) * nx + x] ? 0.0 : inf;
      edt1d(col);
      for (int y = 0; y < ny; ++y) d2[std::size_t(y) * nx + x] = col[y];
    }
    for (int y = 0; y < ny; ++y) {
      for (int x = 0; x < nx; ++x) row[x] = d2[std::size_t(y) * nx + x];
      edt1d(row);
      for (int x = 0; x < nx; ++x) d2[std::size_t(y) * nx + x] = row[x];
    }
  }
  const auto clearance = [&](std::size_t i) { return h * std::sqrt(d2[i]); };
  const auto node = [&](const Vec<2>& p) {
    const int cx = std::clamp(static_cast<int>(std::lround((p.x() - lo.x()) / h)), 0, nx - 1);
    const int cy = std::clamp(static_cast<int>(std::lround((p.y() - lo.y()) / h)), 0, ny - 1);
    return std::size_t(cy) * nx + cx;
  };
  std::vector<Passage> out;
  std::vector<double> best(occupied.size());
  for (const auto& q : pairs) {
    // Best-first widest path from the start: pop the node with the widest chain so far.
    std::fill(best.begin(), best.end(), -1.0);
    const std::size_t a = node(q.start), b = node(q.goal);
    std::priority_queue<std::pair<double, std::size_t>> open;
    best[a] = clearance(a);
    open.push({best[a], a});
    double found = 0;
    while (!open.empty()) {
      const auto [w, u] = open.top();
      open.pop();
      if (w < best[u]) continue;
      if (u == b) {
        found = w;
        break;
      }
      const int ux = static_cast<int>(u % nx), uy = static_cast<int>(u / nx);
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int vx = ux + dx, vy = uy + dy;
          if ((dx == 0 && dy == 0) || vx < 0 || vy < 0 || vx >= nx || vy >= ny) continue;
          const std::size_t v = std::size_t(vy) * nx + vx;
          const double wv = std::min(w, clearance(v));
          if (wv > best[v]) {
            best[v] = wv;
            open.push({wv, v});
          }
        }
    }
    out.push_back({found, clearance(a), clearance(b)});
  }
  return out;
}

// widestPassages on `field` (obstacles: p >= 0.5) sampled every `h` over its bounds.
std::vector<Passage> widestPassages(const sfgmp::OccupancyField<2>& field, double h,
                                    const std::vector<sfgmp::StartGoal<2>>& pairs) {
  int nx = 0, ny = 0;
  const Eigen::VectorXd p = sampleLattice(field, h, nx, ny);
  std::vector<char> occupied(static_cast<std::size_t>(p.size()));
  for (Eigen::Index k = 0; k < p.size(); ++k) occupied[k] = !(p[k] < 0.5);
  return widestPassages(occupied, nx, ny, h, field.bounds().lo, pairs);
}

// widestPassages on MRPT's grid, its cells the nodes (obstacles: P(free) <= 0.5, as
// PlannerSimple2D reads occupancyThreshold 0.5).
std::vector<Passage> widestPassages(const mrpt::maps::COccupancyGridMap2D& g,
                                    const std::vector<sfgmp::StartGoal<2>>& pairs) {
  const int nx = static_cast<int>(g.getSizeX()), ny = static_cast<int>(g.getSizeY());
  std::vector<char> occupied(std::size_t(nx) * ny);
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) occupied[std::size_t(y) * nx + x] = !(g.getCell(x, y) > 0.5f);
  return widestPassages(occupied, nx, ny, g.getResolution(), Vec<2>(g.idx2x(0), g.idx2y(0)),
                        pairs);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"CSfgmpPathPlanner beside PlannerSimple2D on the Intel pairs, and `navigate` "
               "(MRPT's reactive navigator on a simulated robot) on the short and medium pairs.",
               "bench_navigation"};
  std::string dataDir, mapPath, pairsPath, jsonPath;
  bool skipNavigate = false;
  int firstNavigatePair = 8;
  sfgmp::bench::addDataDir(app, dataDir);
  app.add_option("--map", mapPath, "Hilbert map (.hmap); default: fitted as in datasets/pairs.md");
  app.add_option("--pairs", pairsPath, "Pairs CSV")
      ->default_val(std::string(SFGMP_SOURCE_DIR) + "/datasets/intel_pairs.csv");
  app.add_option("--json", jsonPath, "Also write the figures as JSON to this file");
  app.add_flag("--skip-navigate", skipNavigate, "Planners only");
  bool skipPlanners = false;
  app.add_flag("--skip-planners", skipPlanners, "navigate only");
  std::string configPath;
  app.add_option("--config", configPath,
                 "MRPT navigation configuration (.ini; default: the one shipped with sfgmp): its "
                 "[CSfgmpPathPlanner] section configures the planner of both parts (robotRadius "
                 "excepted in part 1)");
  app.add_option("--first-navigate-pair", firstNavigatePair,
                 "navigate on pairs from this index on (8: medium and short)")
      ->default_val(8);
  CLI11_PARSE(app, argc, argv);

  try {
    const auto pairs = sfgmp::io::readPairs<2>(pairsPath);
    const sfgmp::io::CarmenLog log = sfgmp::io::readCarmenLog(dataDir + "/intel/intel.gfs.log");
    std::unique_ptr<sfgmp::HilbertMap<2>> map;
    if (!mapPath.empty()) {
      map = std::make_unique<sfgmp::HilbertMap<2>>(sfgmp::io::loadMapAs<2>(mapPath));
    } else {
      std::fprintf(stderr, "fitting the Intel map (all scans, default sampling and features)...\n");
      map = std::make_unique<sfgmp::HilbertMap<2>>(sfgmp::HilbertMap<2>::fit(
          sfgmp::scansToPoints(log.scans, sfgmp::ScanSamplingOptions{}),
          sfgmp::HilbertMapOptions{}));
    }
    sfgmp::mrpt::OccupancyGridBaseline grid(map->bounds());
    grid.insert(log.scans);
    const sfgmp::mrpt::GridOccupancyField gridField(grid.grid());

    // --- 1. planners, at PlannerSimple2D's default radius and at the navigator's robot ----
    std::unique_ptr<mrpt::config::CConfigFileBase> cfgFile;
    if (configPath.empty())
      cfgFile = std::make_unique<mrpt::config::CConfigFileMemory>(
          sfgmp::mrpt::defaultNavigationConfig());
    else
      cfgFile = std::make_unique<mrpt::config::CConfigFile>(configPath);
    const mrpt::config::CConfigFileBase& cfg = *cfgFile;
    std::unique_ptr<sfgmp::mrpt::SfgmpNavigation> nav;
    nav = std::make_unique<sfgmp::mrpt::SfgmpNavigation>(*map, cfg);
    const double robotRadius = nav->planner().options.robotRadius;
    nlohmann::json j;

    // --- 0. the widest passage of every pair, on both maps ---------------------------------
    // The largest disc that can go from start to goal in each map's free space (p < 0.5 on the
    // Hilbert map sampled every 2.5 cm; P(free) > 0.5 on MRPT's 5 cm grid, PlannerSimple2D's
    // reading), and the clearance of start and goal: what any planner can reach at a radius.
    const auto onMap = skipPlanners ? std::vector<Passage>(pairs.size())
                                    : widestPassages(*map, 0.025, pairs);
    const auto onGrid =
        skipPlanners ? std::vector<Passage>(pairs.size()) : widestPassages(grid.grid(), pairs);
    if (!skipPlanners)
      std::printf("widest passage (largest disc radius joining start and goal; clearance of the "
                "ends), m\n%-4s | %-25s | %-25s\n%-4s | %7s %8s %8s | %7s %8s %8s\n", "",
                "Hilbert map (2.5 cm)", "MRPT grid (5 cm)", "pair", "passage", "start", "goal",
                "passage", "start", "goal");
    for (std::size_t i = 0; i < pairs.size() && !skipPlanners; ++i) {
      std::printf("%-4zu | %7.3f %8.3f %8.3f | %7.3f %8.3f %8.3f\n", i, onMap[i].bottleneck,
                  onMap[i].start, onMap[i].goal, onGrid[i].bottleneck, onGrid[i].start,
                  onGrid[i].goal);
      j["passages"].push_back({{"pair", i}, {"map_radius", onMap[i].bottleneck},
                               {"map_start_clearance", onMap[i].start},
                               {"map_goal_clearance", onMap[i].goal},
                               {"grid_radius", onGrid[i].bottleneck},
                               {"grid_start_clearance", onGrid[i].start},
                               {"grid_goal_clearance", onGrid[i].goal}});
    }
    std::fflush(stdout);

    for (const double radius : {static_cast<double>(mrpt::nav::PlannerSimple2D{}.robotRadius),
                                robotRadius}) {
      if (skipPlanners) break;
      sfgmp::mrpt::CSfgmpPathPlanner ours;
      ours.options.loadFromConfigFile(cfg, "CSfgmpPathPlanner");
      ours.options.robotRadius = radius;
      mrpt::nav::PlannerSimple2D theirs;
      theirs.robotRadius = static_cast<float>(radius);
      const auto body = ours.footprint(map->resolution());
      const std::vector<bool> connected = connectedPairs(*map, body, pairs, 0.05);
      nlohmann::json& jr = j["planners"].emplace_back();
      jr["robot_radius"] = radius;
      jr["occupancy_threshold"] = ours.options.occupancyThreshold;
      jr["min_step"] = ours.options.minStepInReturnedPath;
      jr["grid_resolution"] = grid.grid().getResolution();
      int oursFound = 0, oursFree = 0, theirsFound = 0, theirsFree = 0, theirsFreeOnMap = 0;
      int solvable = 0;
      double oursSeconds = 0, theirsSeconds = 0;
      std::printf("\nrobot radius %.3f m (disc footprint on both maps)\n", radius);
      std::printf("%-4s %-4s | %-34s | %-34s\n", "", "", "CSfgmpPathPlanner (Hilbert map)",
                  "PlannerSimple2D (MRPT grid, 5 cm)");
      std::printf("%-4s %-4s | %5s %6s %6s %7s %6s | %5s %6s %6s %7s %6s | %s\n", "pair", "conn",
                  "found", "p_map", "p_grid", "len(m)", "t(s)", "found", "p_map", "p_grid",
                  "len(m)", "t(s)", "SFGMP's status and message");
      for (std::size_t i = 0; i < pairs.size(); ++i) {
        const Vec<2> a = pairs[i].start, b = pairs[i].goal;
        const mrpt::poses::CPose2D pa(a.x(), a.y(), 0), pb(b.x(), b.y(), 0);
        std::deque<mrpt::math::TPoint2D> p1, p2;
        bool nf1 = true, nf2 = true;
        auto t0 = Clock::now();
        sfgmp::SfgmpResult<2> r1;
        ours.computePath(*map, pa, pb, p1, nf1, -1, &r1);
        const double s1 = seconds(t0);
        t0 = Clock::now();
        theirs.computePath(grid.grid(), pa, pb, p2, nf2);
        const double s2 = seconds(t0);
        double l1 = 0, l2 = 0;
        const double m1 = nf1 ? NAN : maxAlong(*map, body, a, p1, &l1);
        const double g1 = nf1 ? NAN : maxAlong(gridField, body, a, p1, nullptr);
        const double m2 = nf2 ? NAN : maxAlong(*map, body, a, p2, &l2);
        const double g2 = nf2 ? NAN : maxAlong(gridField, body, a, p2, nullptr);
        solvable += connected[i];
        oursFound += !nf1;
        oursFree += !nf1 && m1 < 0.5;
        theirsFound += !nf2;
        theirsFree += !nf2 && g2 < 0.5;
        theirsFreeOnMap += !nf2 && m2 < 0.5;
        oursSeconds += s1;
        theirsSeconds += s2;
        std::printf("%-4zu %-4s | %5s %6.3f %6.3f %7.2f %6.2f | %5s %6.3f %6.3f %7.2f %6.2f | "
                    "%s %s\n",
                    i, connected[i] ? "yes" : "no", nf1 ? "no" : "yes", m1, g1, l1, s1,
                    nf2 ? "no" : "yes", m2, g2, l2, s2, sfgmp::toString(r1.status).c_str(),
                    r1.init.message.c_str());
        std::fflush(stdout);
        jr["pairs"].push_back({{"pair", i}, {"connected", static_cast<bool>(connected[i])},
                               {"sfgmp_found", !nf1}, {"sfgmp_max_p_map", nf1 ? -1 : m1},
                               {"sfgmp_max_p_grid", nf1 ? -1 : g1}, {"sfgmp_length", l1},
                               {"sfgmp_seconds", s1},
                               {"simple2d_found", !nf2}, {"simple2d_max_p_map", nf2 ? -1 : m2},
                               {"simple2d_max_p_grid", nf2 ? -1 : g2}, {"simple2d_length", l2},
                               {"simple2d_seconds", s2}});
      }
      const int n = static_cast<int>(pairs.size());
      std::printf("connected in the Hilbert map's free space at this radius (5 cm lattice): "
                  "%d/%d\n", solvable, n);
      std::printf("CSfgmpPathPlanner: found %d/%d, collision-free on the Hilbert map (disc) "
                  "%d/%d, %.2f s in all\n", oursFound, n, oursFree, n, oursSeconds);
      std::printf("PlannerSimple2D:   found %d/%d, collision-free on the grid (disc) %d/%d "
                  "(on the Hilbert map %d/%d), %.2f s in all\n",
                  theirsFound, n, theirsFree, n, theirsFreeOnMap, n, theirsSeconds);
      jr["summary"] = {{"pairs", n}, {"connected", solvable}, {"sfgmp_found", oursFound},
                       {"sfgmp_collision_free", oursFree}, {"sfgmp_seconds", oursSeconds},
                       {"simple2d_found", theirsFound},
                       {"simple2d_collision_free_grid", theirsFree},
                       {"simple2d_collision_free_map", theirsFreeOnMap},
                       {"simple2d_seconds", theirsSeconds}};
    }

    // --- 2. navigate ---------------------------------------------------------------------
    // Baseline: the same navigator, robot, laser and measurement on the same map, following
    // PlannerSimple2D's path on MRPT's grid (radius: the planner's, the disc circumscribing the
    // robot), replanned from the robot's pose where SFGMP would be.
    if (!skipNavigate) {
      sfgmp::mrpt::SfgmpNavigation baseline(*map, cfg);
      mrpt::nav::PlannerSimple2D simple;
      simple.robotRadius = static_cast<float>(robotRadius);
      baseline.setPathSource([&](const mrpt::math::TPose2D& from, const Vec<2>& goal,
                                 std::deque<mrpt::math::TPoint2D>& path) {
        bool notFound = true;
        simple.computePath(grid.grid(), mrpt::poses::CPose2D(from),
                           mrpt::poses::CPose2D(goal.x(), goal.y(), 0), path, notFound);
        return !notFound;
      });
      int reached = 0, clean = 0, runs = 0, baseReached = 0, baseClean = 0;
      std::printf("\nnavigate (start heading 0; planner radius %.3f m, the navigator's robot)\n"
                  "%-4s | %-58s | %-42s\n"
                  "%-4s | %7s %5s %7s %7s %7s %7s %-10s %6s | %7s %5s %7s %7s %7s %-9s\n",
                  robotRadius, "", "SFGMP (CSfgmpPathPlanner on the Hilbert map)",
                  "PlannerSimple2D on the grid, same navigator", "pair", "reached", "coll",
                  "max_p", "sim(s)", "len(m)", "replans", "outcome", "wall(s)", "reached", "coll",
                  "max_p", "sim(s)", "len(m)", "outcome");
      for (std::size_t i = static_cast<std::size_t>(firstNavigatePair); i < pairs.size(); ++i) {
        const mrpt::math::TPose2D start(pairs[i].start.x(), pairs[i].start.y(), 0.0);
        const auto t0 = Clock::now();
        const auto r = nav->run(start, pairs[i].goal);
        const double wall = seconds(t0);
        const auto b = baseline.run(start, pairs[i].goal);
        ++runs;
        reached += r.reached;
        clean += r.reached && r.collisions == 0;
        baseReached += b.reached;
        baseClean += b.reached && b.collisions == 0;
        std::printf("%-4zu | %7s %5d %7.3f %7.1f %7.2f %7d %-10s %6.1f | %7s %5d %7.3f %7.1f %7.2f "
                    "%-9s\n",
                    i, r.reached ? "yes" : "no", r.collisions, r.maxOccupancy, r.simSeconds,
                    r.pathLength, r.replans, r.outcome.c_str(), wall, b.reached ? "yes" : "no",
                    b.collisions, b.maxOccupancy, b.simSeconds, b.pathLength, b.outcome.c_str());
        std::fflush(stdout);
        j["navigate"].push_back(
            {{"pair", i}, {"reached", r.reached}, {"collisions", r.collisions},
             {"max_occupancy", r.maxOccupancy}, {"sim_seconds", r.simSeconds},
             {"path_length", r.pathLength}, {"replans", r.replans}, {"outcome", r.outcome},
             {"plan_found", r.planFound}, {"turn_steps", r.turnSteps}, {"wall_seconds", wall},
             {"simple2d", {{"reached", b.reached}, {"collisions", b.collisions},
                           {"max_occupancy", b.maxOccupancy}, {"sim_seconds", b.simSeconds},
                           {"path_length", b.pathLength}, {"replans", b.replans},
                           {"outcome", b.outcome}, {"plan_found", b.planFound}}}});
      }
      std::printf("navigate: reached without collision %d/%d (reached %d/%d); on "
                  "PlannerSimple2D's path: %d/%d (reached %d/%d)\n",
                  clean, runs, reached, runs, baseClean, runs, baseReached, runs);
      j["navigate_summary"] = {{"runs", runs}, {"reached", reached},
                               {"reached_without_collision", clean},
                               {"simple2d_reached", baseReached},
                               {"simple2d_reached_without_collision", baseClean},
                               {"planner_radius", robotRadius}};
    }
    for (const auto& jr : j["planners"]) std::cout << jr["summary"].dump() << "\n";
    if (j.contains("navigate_summary")) std::cout << j["navigate_summary"].dump() << "\n";
    if (!jsonPath.empty())
      sfgmp::io::writeFileAtomic(jsonPath, [&](std::ostream& out) { out << j.dump(2) << "\n"; });
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_navigation: %s\n", e.what());
    return 1;
  }
  return 0;
}
