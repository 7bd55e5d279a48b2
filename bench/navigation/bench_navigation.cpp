/// \file bench_navigation.cpp
/// \brief Navigation in MRPT on the Intel-Lab map, every figure beside its baseline in the same
/// run:
///  1. CSfgmpPathPlanner on the Hilbert map beside mrpt::nav::PlannerSimple2D on MRPT's grid
///     built from the same scans, both with PlannerSimple2D's defaults (robot radius 0.35 m,
///     threshold 0.5, 0.4 m steps), on every pair of datasets/intel_pairs.csv: found, and
///     whether the returned path (origin, then its points joined by straight steps) keeps the
///     robot's disc below p = 0.5 on the Hilbert map and on the grid, checked every centimetre;
///     length and time.
///  2. `navigate` (sfgmp::mrpt::SfgmpNavigation, MRPT's reactive navigator driving a simulated
///     differential-drive robot along CSfgmpPathPlanner's waypoints) on the medium and short
///     pairs (8-23): reached, collisions, max occupancy under the footprint, simulated time,
///     length driven, replans.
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
#include <mrpt/config/CConfigFileMemory.h>
#include <mrpt/nav/planners/PlannerSimple2D.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>

namespace {

using sfgmp::Vec;
using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point a) {
  return std::chrono::duration<double>(Clock::now() - a).count();
}

// MRPT's grid as an occupancy field: p = 1 - P(free) of the cell holding x (0.5 outside).
class GridField final : public sfgmp::OccupancyField<2> {
 public:
  explicit GridField(const mrpt::maps::COccupancyGridMap2D& g) : g_(g) {}
  double occupancy(const Vec<2>& x) const override {
    const int cx = g_.x2idx(x.x()), cy = g_.y2idx(x.y());
    if (cx < 0 || cy < 0 || cx >= static_cast<int>(g_.getSizeX()) ||
        cy >= static_cast<int>(g_.getSizeY()))
      return 0.5;
    return 1.0 - g_.getCell(cx, cy);
  }
  double occupancy(const Vec<2>& x, Vec<2>& gradient) const override {
    gradient.setZero();  // piecewise constant; only the value is used here
    return occupancy(x);
  }
  sfgmp::Box<2> bounds() const override {
    return {Vec<2>(g_.getXMin(), g_.getYMin()), Vec<2>(g_.getXMax(), g_.getYMax())};
  }
  double resolution() const override { return g_.getResolution(); }

 private:
  const mrpt::maps::COccupancyGridMap2D& g_;
};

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

// Which pairs are connected in the free space of `field` seen through `body`: 8-connected
// components of a lattice of `h` (m) whose nodes have footprint occupancy < 0.5. The ceiling of
// what any planner can reach at that footprint (up to the lattice's resolution).
std::vector<bool> connectedPairs(const sfgmp::OccupancyField<2>& field,
                                 const std::vector<Vec<2>>& body,
                                 const std::vector<sfgmp::StartGoal<2>>& pairs, double h) {
  const sfgmp::FootprintField<2> f(field, body);
  const sfgmp::Box<2> b = field.bounds();
  const int nx = static_cast<int>((b.hi.x() - b.lo.x()) / h) + 1;
  const int ny = static_cast<int>((b.hi.y() - b.lo.y()) / h) + 1;
  sfgmp::PointSet<2> nodes(static_cast<Eigen::Index>(nx) * ny, 2);
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) nodes.row(y * nx + x) << b.lo.x() + x * h, b.lo.y() + y * h;
  Eigen::VectorXd p(nodes.rows());
  f.occupancyBatch(nodes, p);
  std::vector<int> label(static_cast<std::size_t>(nodes.rows()), -1);
  int components = 0;
  for (Eigen::Index k = 0; k < nodes.rows(); ++k) {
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
    const GridField gridField(grid.grid());

    // --- 1. planners, at PlannerSimple2D's default radius and at the navigator's robot ----
    const mrpt::config::CConfigFileMemory cfg(sfgmp::mrpt::defaultNavigationConfig());
    std::unique_ptr<sfgmp::mrpt::SfgmpNavigation> nav;
    nav = std::make_unique<sfgmp::mrpt::SfgmpNavigation>(*map, cfg);
    const double robotRadius = nav->planner().options.robotRadius;
    nlohmann::json j;
    for (const double radius : {static_cast<double>(mrpt::nav::PlannerSimple2D{}.robotRadius),
                                robotRadius}) {
      sfgmp::mrpt::CSfgmpPathPlanner ours;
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
      std::printf("%-4s %-4s | %5s %6s %6s %7s %6s | %5s %6s %6s %7s %6s\n", "pair", "conn",
                  "found", "p_map", "p_grid", "len(m)", "t(s)", "found", "p_map", "p_grid",
                  "len(m)", "t(s)");
      for (std::size_t i = 0; i < pairs.size(); ++i) {
        const Vec<2> a = pairs[i].start, b = pairs[i].goal;
        const mrpt::poses::CPose2D pa(a.x(), a.y(), 0), pb(b.x(), b.y(), 0);
        std::deque<mrpt::math::TPoint2D> p1, p2;
        bool nf1 = true, nf2 = true;
        auto t0 = Clock::now();
        ours.computePath(*map, pa, pb, p1, nf1, -1, nullptr);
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
        std::printf("%-4zu %-4s | %5s %6.3f %6.3f %7.2f %6.2f | %5s %6.3f %6.3f %7.2f %6.2f\n", i,
                    connected[i] ? "yes" : "no", nf1 ? "no" : "yes", m1, g1, l1, s1,
                    nf2 ? "no" : "yes", m2, g2, l2, s2);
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
    if (!skipNavigate) {
      int reached = 0, clean = 0, runs = 0;
      std::printf("\nnavigate (start heading 0; planner radius %.3f m, the navigator's robot)\n"
                  "%-4s | %7s %5s %7s %7s %7s %7s %-16s %6s\n",
                  robotRadius, "pair", "reached", "coll", "max_p", "sim(s)", "len(m)", "replans",
                  "outcome", "wall(s)");
      for (std::size_t i = static_cast<std::size_t>(firstNavigatePair); i < pairs.size(); ++i) {
        const auto t0 = Clock::now();
        const auto r = nav->run({pairs[i].start.x(), pairs[i].start.y(), 0.0}, pairs[i].goal);
        const double wall = seconds(t0);
        ++runs;
        reached += r.reached;
        clean += r.reached && r.collisions == 0;
        std::printf("%-4zu | %7s %5d %7.3f %7.1f %7.2f %7d %-16s %6.1f\n", i,
                    r.reached ? "yes" : "no", r.collisions, r.maxOccupancy, r.simSeconds,
                    r.pathLength, r.replans, r.outcome.c_str(), wall);
        std::fflush(stdout);
        j["navigate"].push_back({{"pair", i}, {"reached", r.reached},
                                 {"collisions", r.collisions}, {"max_occupancy", r.maxOccupancy},
                                 {"sim_seconds", r.simSeconds}, {"path_length", r.pathLength},
                                 {"replans", r.replans}, {"outcome", r.outcome},
                                 {"plan_found", r.planFound}, {"wall_seconds", wall}});
      }
      std::printf("navigate: reached without collision %d/%d (reached %d/%d)\n", clean, runs,
                  reached, runs);
      j["navigate_summary"] = {{"runs", runs}, {"reached", reached},
                               {"reached_without_collision", clean},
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
