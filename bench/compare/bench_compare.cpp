/// \file bench_compare.cpp
/// \brief Issue 4's benchmark: SFGMP against OMPL's RRT* and PRM* on the Intel-Lab map over
/// datasets/intel_pairs.csv (the paper's Table I), every planner measured in the same run by
/// the same sfgmp::evaluatePath.
///
///   bench_compare [--data-dir DIR] [--map intel.hmap] [--pairs datasets/intel_pairs.csv]
///                 [--reps 10] [--budget 1.0] [--seed 1] [--out DIR] [--quick]   (--help)
///
/// Without --map the map is fitted here exactly as `sfgmp convert` + `sfgmp fit` do with their
/// defaults (all scans of intel/intel.gfs.log from $SFGMP_DATA, else ../shared/datasets).
/// --quick: every 4th pair, 3 repetitions. Prints, per pair and overall, side by side: success,
/// max occupancy mean ± std, length mean ± std, mean time; then SFGMP's starting path beside its
/// result (what the optimisation changed) and, with --long-budget, SFGMP's length beside RRT*'s
/// given that budget; then issue 8's three targets with PASS/FAIL (success in every run,
/// dominance on every pair, median time <= 30 ms with the one-off lattice build apart), the
/// pairs that miss, and one JSON line (the comparison plus the targets).
/// With --out, also the comparison's JSON, markdown table and figure data (sfgmp.plot draws
/// the figures).

#include "bench_common.hpp"

#include "sfgmp/experiments/comparison.hpp"
#include "sfgmp/global_planner.hpp"
#include "sfgmp/hilbert_map.hpp"
#include "sfgmp/io/atomic_file.hpp"
#include "sfgmp/io/carmen.hpp"
#include "sfgmp/io/csv.hpp"
#include "sfgmp/io/map_file.hpp"
#include "sfgmp/statistics.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#ifndef SFGMP_SOURCE_DIR
#define SFGMP_SOURCE_DIR "."
#endif

namespace {

using namespace sfgmp;

struct Args {
  std::string dataDir;
  std::string map;
  std::string pairs = SFGMP_SOURCE_DIR "/datasets/intel_pairs.csv";
  std::string out;
  int reps = 10;
  double budget = 1.0;
  std::uint64_t seed = 1;
  bool quick = false;
  std::string init = "auto";  // SFGMP's initial path
  double longBudget = 0;      // RRT* with this budget as a second length reference (0: none)
  int longReps = 2;
};

HilbertMap<2> intelMap(const Args& a) {
  if (!a.map.empty()) return io::loadMapAs<2>(a.map);
  const std::string log = a.dataDir + "/intel/intel.gfs.log";
  std::fprintf(stderr, "bench_compare: fitting the Intel map from %s (sfgmp fit defaults)\n",
               log.c_str());
  const auto scans = io::readCarmenLog(log).scans;
  return HilbertMap<2>::fit(scansToPoints(scans, ScanSamplingOptions{}),
                            HilbertMapOptions::defaultsFor(FeatureKind::Sparse));
}

std::string cell(double mean, double stdev, const char* f) {
  if (!std::isfinite(mean)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, f, mean, stdev);
  return buf;
}

void benchmark(const Args& args) {
  {
    const HilbertMap<2> map = intelMap(args);
    std::vector<StartGoal<2>> pairs = io::readPairs<2>(args.pairs);
    std::vector<std::size_t> ids(pairs.size());
    for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = i;
    if (args.quick) {
      std::vector<StartGoal<2>> some;
      std::vector<std::size_t> someIds;
      for (std::size_t i = 0; i < pairs.size(); i += 4) {
        some.push_back(pairs[i]);
        someIds.push_back(i);
      }
      pairs = some;
      ids = someIds;
    }

    experiments::ComparisonOptions<2> options;
    options.planners = {"sfgmp", "rrtstar", "prmstar"};
    options.repetitions = args.reps;
    options.budget = args.budget;
    options.seed = args.seed;
    options.sfgmp.init = initialisationFromString(args.init);
    std::fprintf(stderr, "bench_compare: %zu pairs x %d reps, RRT*/PRM* budget %g s, SFGMP init %s\n",
                 pairs.size(), args.reps, args.budget, args.init.c_str());
    const std::vector<double> loadBefore = bench::loadAverage();
    const auto t0 = std::chrono::steady_clock::now();
    int lastDecile = -1;
    const experiments::Comparison<2> c = experiments::runComparison<2>(
        map, pairs, options, [&](double f, const std::string& msg) {
          const int decile = static_cast<int>(f * 20);
          if (decile != lastDecile) {
            lastDecile = decile;
            std::fprintf(stderr, "bench_compare: %3.0f%% %s\n", 100 * f, msg.c_str());
          }
        });
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::vector<double> loadAfter = bench::loadAverage();
    // The global stage's lattice of this map (built once by the first SFGMP query, shared by
    // the others through the process-wide cache; this fetches it).
    const LatticeInfo lattice =
        GlobalPlanner<2>(options.sfgmp.globalStage, options.sfgmp.bodyPoints).build(map);

    // --- per pair and overall, side by side -------------------------------------------------
    const char* names[3] = {"sfgmp", "rrtstar", "prmstar"};
    std::printf("\nSFGMP vs RRT* / PRM* on the Intel map: %zu pairs x %d reps, budget %g s "
                "(wall %.0f s)\n",
                pairs.size(), args.reps, args.budget, wall);
    std::printf("%-5s | %-21s | %-35s | %-44s | %-23s\n", "pair",
                "success SFGMP RRT* PRM*", "max occupancy SFGMP | RRT* | PRM*",
                "length [m] SFGMP | RRT* | PRM*", "time [s] SFGMP RRT* PRM*");
    const auto row = [&](const char* label,
                         const std::map<std::string, experiments::PlannerStats>& s) {
      std::printf("%-5s | %5.0f%% %5.0f%% %5.0f%%   | %-11s %-11s %-11s | %-14s %-14s %-14s | "
                  "%6.3f %6.3f %6.3f\n",
                  label, 100 * s.at(names[0]).successRate, 100 * s.at(names[1]).successRate,
                  100 * s.at(names[2]).successRate,
                  cell(s.at(names[0]).maxOccupancyMean, s.at(names[0]).maxOccupancyStd,
                       "%.2f±%.2f").c_str(),
                  cell(s.at(names[1]).maxOccupancyMean, s.at(names[1]).maxOccupancyStd,
                       "%.2f±%.2f").c_str(),
                  cell(s.at(names[2]).maxOccupancyMean, s.at(names[2]).maxOccupancyStd,
                       "%.2f±%.2f").c_str(),
                  cell(s.at(names[0]).lengthMean, s.at(names[0]).lengthStd, "%.2f±%.2f").c_str(),
                  cell(s.at(names[1]).lengthMean, s.at(names[1]).lengthStd, "%.2f±%.2f").c_str(),
                  cell(s.at(names[2]).lengthMean, s.at(names[2]).lengthStd, "%.2f±%.2f").c_str(),
                  s.at(names[0]).timeMean, s.at(names[1]).timeMean, s.at(names[2]).timeMean);
    };
    for (std::size_t k = 0; k < c.pairs.size(); ++k)
      row(std::to_string(ids[k]).c_str(), c.pairs[k].stats);
    row("all", c.summary);
    std::printf("paper | (Table I, one pair)     | 0.36±0.02   0.44±0.03   0.46±0.03   | "
                "20.90±0.10    21.50±0.10    22.50±0.50    |\n");

    // --- what SFGMP did to its starting path, and RRT* with a long budget --------------------
    std::optional<experiments::Comparison<2>> longRun;
    if (args.longBudget > 0) {
      experiments::ComparisonOptions<2> lo = options;
      lo.planners = {"rrtstar"};
      lo.repetitions = args.longReps;
      lo.budget = args.longBudget;
      std::fprintf(stderr, "bench_compare: RRT* with %g s, %d reps per pair\n", args.longBudget,
                   args.longReps);
      longRun = experiments::runComparison<2>(map, pairs, lo);
    }
    std::printf("\nSFGMP's starting path (%s) and SFGMP's path, means over runs; lengths beside "
                "RRT*'s (%g s%s)\n",
                args.init.c_str(), args.budget,
                longRun ? (", and " + std::to_string(args.longBudget) + " s").c_str() : "");
    std::printf("%-5s | %-29s | %-31s | %-14s | %s\n", "pair", "max occupancy start -> SFGMP",
                "length [m] start -> SFGMP", "SFGMP / RRT*", longRun ? "SFGMP / RRT* long" : "");
    nlohmann::json improvement = nlohmann::json::array();
    std::vector<double> longRatios;
    const auto improved = [&](const char* label, const experiments::PlannerStats& sf,
                              const experiments::PlannerStats& rrt,
                              const experiments::PlannerStats* rrtLong) {
      const double ratio = sf.lengthMean / rrt.lengthMean;
      const double longRatio = rrtLong ? sf.lengthMean / rrtLong->lengthMean : NAN;
      std::printf("%-5s | %.3f -> %.3f (%+6.1f %%)    | %6.2f -> %6.2f (%+5.1f %%)      | %.3f   "
                  "      | %s\n",
                  label, sf.startMaxOccupancyMean, sf.maxOccupancyMean,
                  100 * (sf.maxOccupancyMean / sf.startMaxOccupancyMean - 1), sf.startLengthMean,
                  sf.lengthMean, 100 * (sf.lengthMean / sf.startLengthMean - 1), ratio,
                  rrtLong ? cell(longRatio, 0, "%.3f").c_str() : "");
      improvement.push_back({{"pair", label},
                             {"start_max_occupancy_mean", sf.startMaxOccupancyMean},
                             {"max_occupancy_mean", sf.maxOccupancyMean},
                             {"start_length_mean", sf.startLengthMean},
                             {"length_mean", sf.lengthMean},
                             {"length_over_rrtstar", ratio},
                             {"length_over_rrtstar_long",
                              std::isfinite(longRatio) ? nlohmann::json(longRatio) : nullptr}});
      if (std::isfinite(longRatio) && std::string(label) != "all") longRatios.push_back(longRatio);
    };
    for (std::size_t k = 0; k < c.pairs.size(); ++k)
      improved(std::to_string(ids[k]).c_str(), c.pairs[k].stats.at("sfgmp"),
               c.pairs[k].stats.at("rrtstar"),
               longRun ? &longRun->pairs[k].stats.at("rrtstar") : nullptr);
    improved("all", c.summary.at("sfgmp"), c.summary.at("rrtstar"),
             longRun ? &longRun->summary.at("rrtstar") : nullptr);

    // --- the targets (experiments::sfgmpVersusBaselines, also in table.md) ------------------
    const experiments::SfgmpVersusBaselines v = *experiments::sfgmpVersusBaselines<2>(c);
    const auto toIds = [&](const std::vector<std::size_t>& ks) {
      std::vector<std::size_t> out;
      for (std::size_t k : ks) out.push_back(ids[k]);
      return out;
    };
    const std::vector<std::size_t> sfgmpMisses = toIds(v.sfgmpMissingPairs);
    const std::vector<std::size_t> dominanceMisses = toIds(v.dominanceMissingPairs);
    const double dominated = v.dominatedFraction;
    const double medianTime = v.sfgmpMedianSeconds;
    const bool t1 = v.everyPair();
    const bool t2 = v.dominates(1.0);
    const bool t3 = v.fast(0.030);
    const auto list = [](const std::vector<std::size_t>& l) {
      std::string s;
      for (std::size_t i : l) s += (s.empty() ? "" : ",") + std::to_string(i);
      return s.empty() ? std::string("none") : s;
    };
    std::printf("\ntargets:\n");
    std::printf("  [%s] SFGMP succeeds on every pair (all reps): %zu/%zu pairs; missing: %s\n",
                t1 ? "PASS" : "FAIL", c.pairs.size() - sfgmpMisses.size(), c.pairs.size(),
                list(sfgmpMisses).c_str());
    std::printf("  [%s] on every pair SFGMP mean max occ <= RRT* and PRM*, and mean length "
                "<= 1.02 x RRT*: %.0f%%; missing: %s\n",
                t2 ? "PASS" : "FAIL", 100 * dominated, list(dominanceMisses).c_str());
    std::printf("  [%s] SFGMP median time, initial path included, <= 0.030 s: %.4f s (initial "
                "path %.4f s on average; the one-off lattice build %.3f s apart)\n",
                t3 ? "PASS" : "FAIL", medianTime, v.sfgmpMeanInitSeconds, v.sfgmpBuildSeconds);
    std::printf("  [info] global stage per map: lattice %lld nodes (h = %.3f m, %d components, %d "
                "islands), built in %.3f s, %.1f MB\n",
                static_cast<long long>(lattice.nodes), lattice.cellSize, lattice.components,
                lattice.islands, lattice.buildSeconds, lattice.bytes / 1e6);
    const auto loadText = [](const std::vector<double>& l) {
      return l.size() == 3 ? cell(l[0], l[1], "%.1f, %.1f") + ", " + cell(l[2], 0, "%.1f")
                           : std::string("unknown");
    };
    std::printf("  [info] load average (1, 5, 15 min) before %s, after %s; every time above is "
                "wall time on this shared machine\n",
                loadText(loadBefore).c_str(), loadText(loadAfter).c_str());
    if (!longRatios.empty())
      std::printf("  [info] SFGMP mean length / RRT* (%g s) mean length: median %.3f, max %.3f "
                  "over the pairs\n",
                  args.longBudget, median(longRatios),
                  *std::max_element(longRatios.begin(), longRatios.end()));

    nlohmann::json j = nlohmann::json::parse(experiments::comparisonJson<2>(c));
    j["targets"] = {{"sfgmp_all_pairs", t1},
                    {"sfgmp_dominates_fraction", dominated},
                    {"sfgmp_dominates_every_pair", t2},
                    {"sfgmp_median_seconds", medianTime},
                    {"sfgmp_median_within_30ms", t3},
                    {"sfgmp_mean_init_seconds", v.sfgmpMeanInitSeconds},
                    {"sfgmp_lattice_build_seconds", v.sfgmpBuildSeconds},
                    {"sfgmp_missing_pairs", sfgmpMisses},
                    {"dominance_missing_pairs", dominanceMisses}};
    j["improvement_over_start"] = improvement;
    j["lattice"] = {{"nodes", lattice.nodes},           {"cell_size", lattice.cellSize},
                    {"valid_nodes", lattice.validNodes}, {"components", lattice.components},
                    {"islands", lattice.islands},       {"build_seconds", lattice.buildSeconds},
                    {"bytes", lattice.bytes}};
    j["load_average_before"] = loadBefore;
    j["load_average_after"] = loadAfter;
    j["sfgmp_init"] = args.init;
    if (longRun) j["rrtstar_long"] = nlohmann::json::parse(experiments::comparisonJson<2>(*longRun));
    j["pair_ids"] = ids;
    j["repetitions"] = args.reps;
    j["budget"] = args.budget;
    std::printf("%s\n", j.dump().c_str());

    if (!args.out.empty()) {
      std::filesystem::create_directories(args.out);
      io::writeFileAtomic((std::filesystem::path(args.out) / "comparison.json").string(),
                          j.dump() + "\n");
      io::writeFileAtomic((std::filesystem::path(args.out) / "table.md").string(),
                          experiments::comparisonTable<2>(c));
      experiments::writeComparisonFigureData(c, map, args.out);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  CLI::App app{"SFGMP against OMPL's RRT* and PRM* on the Intel-Lab map over start-goal pairs "
               "(the paper's Table I), every figure beside its baselines from the same run.",
               "bench_compare"};
  bench::addDataDir(app, args.dataDir);
  app.add_option("--map", args.map,
                 "Hilbert map (.hmap); default: fitted from intel/intel.gfs.log as `sfgmp convert` "
                 "+ `sfgmp fit` do with their defaults");
  app.add_option("--pairs", args.pairs, "Pairs CSV")->capture_default_str();
  app.add_option("--reps", args.reps, "Repetitions per planner and pair (--quick: 3)")
      ->check(CLI::PositiveNumber);
  app.add_option("--budget", args.budget, "Time budget of RRT* and PRM* (s)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--seed", args.seed, "Base seed")->capture_default_str();
  app.add_option("--out", args.out, "Folder for comparison.json, table.md and the figures");
  app.add_flag("--quick", args.quick, "Every 4th pair, 3 repetitions (unless --reps is given)");
  app.add_option("--init", args.init, "SFGMP's initial path: auto, straight, global or coarse")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "straight", "global", "coarse"}));
  app.add_option("--long-budget", args.longBudget,
                 "Also run RRT* with this budget (s) as a second length reference (0: no)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--long-reps", args.longReps, "Repetitions of that RRT* per pair")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  return bench::run(app, argc, argv, [&] {
    if (args.quick && app.count("--reps") == 0) args.reps = 3;
    benchmark(args);
  });
}
