/// \file bench_global.cpp
/// \brief The global stage's candidate designs, side by side on the Intel-Lab map (issue 8):
/// build time and memory per map, query time, corridor quality, and SFGMP refined from each
/// corridor — beside a multi-query roadmap (OMPL's PRM, grown once per map) and RRT* as the
/// length reference.
///
///   bench_global [--map intel.hmap] [--pairs N] [--seed S] [--rrt-budget S] [--prm-budget S]
///                [--json FILE] [--quick]
///
/// Pairs: NOT datasets/intel_pairs.csv (kept for the comparison): seeded random pairs of laser
/// poses of the log that are clear on the map (p < 0.3 at the pose and on a 0.3 m circle),
/// taken in reverse log order and thinned to >= 2 m apart, with start and goal 4-35 m apart.
/// Each design plans every pair once (deterministic); SFGMP (default options, seed 0) refines
/// its best corridor; corridor and SFGMP paths are measured by evaluatePath on the map, their
/// lengths beside RRT*'s (OMPL, --rrt-budget s) on the same pair. Times are wall-clock medians
/// over the pairs (state the machine's load beside them); the lattice build is reported apart.

#include "bench_common.hpp"

#include "sfgmp/global_planner.hpp"
#include "sfgmp/hilbert_map.hpp"
#include "sfgmp/io/carmen.hpp"
#include "sfgmp/io/map_file.hpp"
#include "sfgmp/ompl/baselines.hpp"
#include "sfgmp/ompl/space.hpp"
#include "sfgmp/random.hpp"
#include "sfgmp/sfgmp_planner.hpp"
#include "sfgmp/statistics.hpp"

#include <nlohmann/json.hpp>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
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
using Clock = std::chrono::steady_clock;
namespace ob = ::ompl::base;
namespace og = ::ompl::geometric;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct Args {
  std::string dataDir, map, json;
  int pairs = 30;
  std::uint64_t seed = 1;
  double rrtBudget = 2.0;
  double prmBudget = 3.0;
  bool quick = false;
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::min<double>(v.size() - 1, std::floor(q * v.size())))];
}

struct Pair {
  Vec<2> start, goal;
};

/// Seeded random pairs of clear log poses (reverse log order, thinned to 2 m).
std::vector<Pair> tuningPairs(const HilbertMap<2>& map, const std::vector<LaserScan>& scans,
                              int count, std::uint64_t seed) {
  std::vector<Vec<2>> cand;
  const double pi = 3.14159265358979323846;
  for (auto it = scans.rbegin(); it != scans.rend(); ++it) {
    const Vec<2> x(it->x, it->y);
    if (!map.bounds().contains(x) || !(map.occupancy(x) < 0.3)) continue;
    bool ok = true;
    for (int k = 0; k < 16 && ok; ++k)
      ok = map.occupancy(Vec<2>(x + 0.3 * Vec<2>(std::cos(k * pi / 8), std::sin(k * pi / 8)))) <
           0.3;
    bool far = true;
    for (const auto& c : cand) far = far && (c - x).norm() >= 2.0;
    if (ok && far) cand.push_back(x);
  }
  Rng rng(seed);
  std::vector<Pair> out;
  for (int guard = 0; static_cast<int>(out.size()) < count && guard < 100000; ++guard) {
    const auto i = rng.below(cand.size()), j = rng.below(cand.size());
    const double d = (cand[i] - cand[j]).norm();
    if (i == j || d < 4.0 || d > 35.0) continue;
    out.push_back({cand[i], cand[j]});
  }
  return out;
}

/// One design's figures over the pairs.
struct DesignStats {
  std::string name;
  double buildSeconds = 0;
  double megabytes = 0;
  std::vector<double> queryMs, corridorRatio, corridorOcc, sfgmpRatio, sfgmpOcc, sfgmpMs,
      expansions;
  int found = 0, sfgmpOk = 0, classes = 0;
  nlohmann::json perPair = nlohmann::json::array();
};

/// OMPL's PRM as a multi-query roadmap on the same objective (length + w int p ds): grown once
/// for `budget` seconds, then each query connects start and goal and searches the graph.
class Roadmap {
 public:
  Roadmap(const OccupancyField<2>& field, double w, double budget, std::uint32_t seed)
      : field_(field) {
    ::ompl::msg::setLogLevel(::ompl::msg::LOG_WARN);
    ::ompl::RNG::setSeed(seed);
    si_ = sfgmp::ompl::makeSpaceInformation<2>(field, {Vec<2>::Zero()}, 0.5);
    pdef_ = std::make_shared<ob::ProblemDefinition>(si_);
    pdef_->setOptimizationObjective(
        sfgmp::ompl::makeObjective<2>(si_, field, {Vec<2>::Zero()}, w, field.resolution()));
    prm_ = std::make_shared<og::PRM>(si_);
    prm_->setProblemDefinition(pdef_);
    prm_->setup();
    const auto t0 = Clock::now();
    prm_->growRoadmap(budget);
    buildSeconds_ = since(t0);
  }
  double buildSeconds() const { return buildSeconds_; }
  double megabytes() const {
    // Vertices: a state (2 doubles) plus the graph's bookkeeping; edges: two adjacency entries
    // and a weight (an estimate: OMPL does not report its memory).
    return (prm_->milestoneCount() * (16.0 + 96.0) + prm_->edgeCount() * 48.0) / 1e6;
  }
  unsigned milestones() const { return prm_->milestoneCount(); }
  /// The roadmap's path (empty when the query fails within `budget`).
  PointSet<2> query(const Vec<2>& s, const Vec<2>& g, double budget) {
    prm_->clearQuery();
    pdef_->clearStartStates();
    pdef_->clearGoal();
    pdef_->clearSolutionPaths();
    ob::ScopedState<ob::RealVectorStateSpace> a(si_->getStateSpace()), b(si_->getStateSpace());
    a[0] = s[0];
    a[1] = s[1];
    b[0] = g[0];
    b[1] = g[1];
    pdef_->setStartAndGoalStates(a, b);
    const ob::PlannerStatus st = prm_->solve(ob::timedPlannerTerminationCondition(budget));
    if (st != ob::PlannerStatus::EXACT_SOLUTION) return {};
    const auto* path = pdef_->getSolutionPath()->as<og::PathGeometric>();
    PointSet<2> out(static_cast<Eigen::Index>(path->getStateCount()), 2);
    for (std::size_t i = 0; i < path->getStateCount(); ++i)
      out.row(static_cast<Eigen::Index>(i)) = sfgmp::ompl::toPoint<2>(path->getState(i)).transpose();
    return out;
  }

 private:
  const OccupancyField<2>& field_;
  ob::SpaceInformationPtr si_;
  ob::ProblemDefinitionPtr pdef_;
  std::shared_ptr<og::PRM> prm_;
  double buildSeconds_ = 0;
};

/// SFGMP (default options) refined from a corridor; records its figures.
void refine(const HilbertMap<2>& map, const Pair& p, const PointSet<2>& corridor, double ref,
            DesignStats& d, nlohmann::json& row) {
  SfgmpOptions<2> so;
  SfgmpPlanner<2> planner(map, so);
  const SfgmpResult<2> r = planner.solve(p.start, p.goal, corridor);
  d.sfgmpOk += r.metrics.success ? 1 : 0;
  d.sfgmpMs.push_back(r.planSeconds * 1e3);
  if (r.metrics.success) {
    d.sfgmpRatio.push_back(r.metrics.length / ref);
    d.sfgmpOcc.push_back(r.metrics.maxOccupancy);
  }
  row["sfgmp_success"] = r.metrics.success;
  row["sfgmp_length"] = r.metrics.length;
  row["sfgmp_max_occupancy"] = r.metrics.maxOccupancy;
  row["sfgmp_ms"] = r.planSeconds * 1e3;
}

void benchmark(const Args& args) {
  const std::string log = args.dataDir + "/intel/intel.gfs.log";
  const io::CarmenLog carmen = io::readCarmenLog(log);
  HilbertMap<2> map = [&] {
    if (!args.map.empty()) return io::loadMapAs<2>(args.map);
    std::fprintf(stderr, "bench_global: fitting the Intel map from %s (sfgmp fit defaults)\n",
                 log.c_str());
    return HilbertMap<2>::fit(scansToPoints(carmen.scans, ScanSamplingOptions{}),
                              HilbertMapOptions::defaultsFor(FeatureKind::Sparse));
  }();
  const std::vector<Pair> pairs = tuningPairs(map, carmen.scans, args.pairs, args.seed);
  std::fprintf(stderr, "bench_global: %zu pairs\n", pairs.size());

  // Reference lengths: RRT* on each pair.
  std::vector<double> rrt(pairs.size(), std::numeric_limits<double>::quiet_NaN());
  {
    sfgmp::ompl::OmplOptions<2> oo;
    oo.timeBudget = args.rrtBudget;
    sfgmp::ompl::OmplPlanner<2> planner(map, sfgmp::ompl::PlannerKind::RrtStar, oo);
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      oo.seed = sfgmp::ompl::omplSeed(args.seed + i);
      planner.setOptions(oo);
      const PlannerResult<2> r = planner.solve(pairs[i].start, pairs[i].goal);
      if (r.metrics.success) rrt[i] = r.metrics.length;
    }
  }

  const double w = 1.0 / SfgmpOptions<2>{}.lambda;
  std::vector<DesignStats> designs;
  struct Lattice {
    const char* name;
    double cellFactor;  // of the map's resolution
    int corridors;
  };
  for (const Lattice& l : {Lattice{"lattice h=res/2, k=1", 0.5, 1},
                           Lattice{"lattice h=res, k=1", 1.0, 1},
                           Lattice{"lattice h=res/2, k=3", 0.5, 3},
                           Lattice{"lattice h=res, k=3", 1.0, 3}}) {
    GlobalPlanner<2>::clearCache();
    GlobalPlannerOptions o;
    o.cellSize = l.cellFactor * map.resolution();
    o.corridors = l.corridors;
    GlobalPlanner<2> gp(o);
    DesignStats d;
    d.name = l.name;
    const LatticeInfo li = gp.build(map);
    d.buildSeconds = li.buildSeconds;
    d.megabytes = li.bytes / 1e6;
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      const GlobalPlan<2> plan = gp.plan(map, pairs[i].start, pairs[i].goal, w);
      nlohmann::json row = {{"pair", i}, {"status", toString(plan.status)}};
      d.queryMs.push_back(plan.seconds * 1e3);
      d.expansions.push_back(static_cast<double>(plan.expansions));
      if (plan.corridors.empty() || !std::isfinite(rrt[i])) {
        d.perPair.push_back(row);
        continue;
      }
      ++d.found;
      d.classes += static_cast<int>(plan.corridors.size());
      const Corridor<2>& c = plan.corridors.front();
      const PathMetrics m = evaluatePath<2>(map, c.path, pairs[i].start, pairs[i].goal);
      d.corridorRatio.push_back(m.length / rrt[i]);
      d.corridorOcc.push_back(m.maxOccupancy);
      row["corridor_length"] = m.length;
      row["corridor_max_occupancy"] = m.maxOccupancy;
      row["corridors"] = plan.corridors.size();
      row["query_ms"] = plan.seconds * 1e3;
      if (l.corridors == 1) refine(map, pairs[i], c.path, rrt[i], d, row);
      d.perPair.push_back(row);
    }
    designs.push_back(std::move(d));
  }
  {
    Roadmap prm(map, w, args.prmBudget, sfgmp::ompl::omplSeed(args.seed));
    DesignStats d;
    d.name = "roadmap (OMPL PRM, " + std::to_string(prm.milestones()) + " vertices)";
    d.buildSeconds = prm.buildSeconds();
    d.megabytes = prm.megabytes();
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      const auto t0 = Clock::now();
      const PointSet<2> path = prm.query(pairs[i].start, pairs[i].goal, 0.5);
      d.queryMs.push_back(since(t0) * 1e3);
      nlohmann::json row = {{"pair", i}};
      if (path.rows() < 2 || !std::isfinite(rrt[i])) {
        d.perPair.push_back(row);
        continue;
      }
      ++d.found;
      ++d.classes;
      const PathMetrics m = evaluatePath<2>(map, path, pairs[i].start, pairs[i].goal);
      d.corridorRatio.push_back(m.length / rrt[i]);
      d.corridorOcc.push_back(m.maxOccupancy);
      row["corridor_length"] = m.length;
      row["corridor_max_occupancy"] = m.maxOccupancy;
      refine(map, pairs[i], path, rrt[i], d, row);
      d.perPair.push_back(row);
    }
    designs.push_back(std::move(d));
  }

  int reference = 0;
  for (double r : rrt) reference += std::isfinite(r) ? 1 : 0;
  std::printf("# The global stage's designs on the Intel map: %zu random pairs of log poses, "
              "RRT* (%.1f s) found %d\n\n",
              pairs.size(), args.rrtBudget, reference);
  std::printf("| design | build (s) | memory (MB) | query median / p90 (ms) | expansions (median) "
              "| found | corridors per pair | corridor length / RRT* (median, max) | corridor max "
              "p (median) | SFGMP from it: ok, length / RRT* (median, max), max p (median), ms "
              "(median) |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---|\n");
  nlohmann::json j;
  for (const DesignStats& d : designs) {
    const double maxRatio = d.corridorRatio.empty()
                                ? NAN
                                : *std::max_element(d.corridorRatio.begin(), d.corridorRatio.end());
    const double maxSfgmp = d.sfgmpRatio.empty()
                                ? NAN
                                : *std::max_element(d.sfgmpRatio.begin(), d.sfgmpRatio.end());
    char sf[160] = "—";
    if (!d.sfgmpMs.empty())
      std::snprintf(sf, sizeof sf, "%d/%d, %.3f, %.3f, %.2f, %.1f", d.sfgmpOk, d.found,
                    median(d.sfgmpRatio), maxSfgmp, median(d.sfgmpOcc), median(d.sfgmpMs));
    std::printf("| %s | %.3f | %.1f | %.2f / %.2f | %.0f | %d/%zu | %.2f | %.3f, %.3f | %.2f | %s |\n",
                d.name.c_str(), d.buildSeconds, d.megabytes, median(d.queryMs),
                percentile(d.queryMs, 0.9), median(d.expansions), d.found, pairs.size(),
                d.found ? double(d.classes) / d.found : 0.0, median(d.corridorRatio), maxRatio,
                median(d.corridorOcc), sf);
    j["designs"].push_back({{"name", d.name},
                            {"build_seconds", d.buildSeconds},
                            {"megabytes", d.megabytes},
                            {"query_ms_median", median(d.queryMs)},
                            {"query_ms_p90", percentile(d.queryMs, 0.9)},
                            {"found", d.found},
                            {"corridor_length_ratio_median", median(d.corridorRatio)},
                            {"corridor_max_occupancy_median", median(d.corridorOcc)},
                            {"sfgmp_successes", d.sfgmpOk},
                            {"sfgmp_length_ratio_median", median(d.sfgmpRatio)},
                            {"sfgmp_ms_median", median(d.sfgmpMs)},
                            {"pairs", d.perPair}});
  }
  j["rrtstar_budget"] = args.rrtBudget;
  j["rrtstar_lengths"] = rrt;
  if (!args.json.empty())
    bench::writeJson(args.json, j);
  else
    std::printf("\n%s\n", j["designs"].dump().c_str());
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  CLI::App app{"The global stage's designs on the Intel map (lattice resolutions, k corridors, a "
               "multi-query PRM roadmap): build time, memory, query time, corridor quality, "
               "SFGMP refined from each, beside RRT*'s length on the same pairs.",
               "bench_global"};
  bench::addDataDir(app, args.dataDir);
  app.add_option("--map", args.map, "Hilbert map (.hmap); default: fitted from the Intel log");
  app.add_option("--pairs", args.pairs, "Random pairs of log poses (--quick: 8)")
      ->check(CLI::PositiveNumber);
  app.add_option("--seed", args.seed, "Seed of the pairs and of the OMPL planners")
      ->capture_default_str();
  app.add_option("--rrt-budget", args.rrtBudget, "RRT*'s budget per pair (s; --quick: 1)")
      ->check(CLI::PositiveNumber);
  app.add_option("--prm-budget", args.prmBudget, "Time to grow the PRM roadmap (s)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--json", args.json, "Write the figures as JSON");
  app.add_flag("--quick", args.quick, "8 pairs, RRT* 1 s");
  return bench::run(app, argc, argv, [&] {
    if (args.quick && app.count("--pairs") == 0) args.pairs = 8;
    if (args.quick && app.count("--rrt-budget") == 0) args.rrtBudget = 1.0;
    benchmark(args);
  });
}
