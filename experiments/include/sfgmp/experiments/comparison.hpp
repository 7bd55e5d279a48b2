#pragma once
/// \file comparison.hpp
/// \brief The paper's real-data comparison (§IV-B, Fig. 6, Table I) made repeatable: SFGMP
/// against OMPL's RRT* and PRM* (and the RKHS planner, RRT-Connect) over start-goal pairs,
/// several seeded repetitions each, every planner measured by the same sfgmp::evaluatePath.
///
/// Statistics (PlannerStats), per pair and pooled over all pairs (the summary):
///  - success_rate: fraction of runs whose path passes evaluatePath's success test (max
///    occupancy < 0.5 and both ends at start and goal); runs without a path count as failures;
///  - max_occupancy_*, length_*: mean and sample standard deviation (n - 1; 0 for one run) over
///    the runs that returned a complete path (both ends at start and goal, valid or not), so an
///    SFGMP path through an obstacle counts while an OMPL "approximate solution" that stops
///    short of the goal does not; NaN (JSON null) when no run returned one;
///  - time_mean: mean wall time per run over all runs (s). For SFGMP it includes obtaining the
///    initial path (the global stage's query, a coarse RRT-Connect path), not the global
///    stage's lattice build (once per map; RunRecord::buildSeconds);
///  - start_length_mean, start_max_occupancy_mean (SFGMP): the polylines its returned paths
///    started from, over the complete runs, beside length_mean and max_occupancy_mean: what
///    the optimisation itself changed.
///
/// Seeds: repetition r of pair i runs every planner with seed mixSeed(seed + 7919 i + r)
/// (OMPL gets it reduced to [1, 2^31 - 1]); the same options give the same SFGMP / RKHS paths.
/// OMPL runs end on their time budget, so they are reproducible only in distribution.

#include "sfgmp/experiments/planners.hpp"
#include "sfgmp/ompl/baselines.hpp"
#include "sfgmp/planner_status.hpp"
#include "sfgmp/rkhs_planner.hpp"
#include "sfgmp/sfgmp_planner.hpp"

#include <cstdint>
#include <functional>
#include <map>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace sfgmp::experiments {

/// \brief Everything that configures a comparison (fields:
/// OptionTable<experiments::ComparisonOptions<D>>).
template <int D>
struct ComparisonOptions {
  std::vector<std::string> planners = {"sfgmp", "rrtstar", "prmstar"};
  int repetitions = 10;
  double budget = 1.0;
  std::uint64_t seed = 1;
  ::sfgmp::ompl::CoarsePathOptions<D> coarse;
  SfgmpOptions<D> sfgmp;
  RkhsOptions<D> rkhs;
  ::sfgmp::ompl::OmplOptions<D> ompl;
  PathMetricsOptions metrics;

  /// \brief Throws InvalidArgument naming the first option out of range, an unknown or
  /// repeated planner.
  void validate() const;
};

}  // namespace sfgmp::experiments

namespace sfgmp {

/// \brief The fields of experiments::ComparisonOptions<D>.
template <int D>
struct OptionTable<experiments::ComparisonOptions<D>> {
  static constexpr const char* name = "ComparisonOptions";
  template <class V>
  static void visit(V&& v) {
    using O = experiments::ComparisonOptions<D>;
    v(field("planners", &O::planners, "",
            "planners in report order (sfgmp, rkhs, rrtstar, prmstar, rrtconnect; no "
            "duplicates)"));
    v(field("repetitions", &O::repetitions, "", "runs per planner and pair").atLeast(1));
    v(field("budget", &O::budget, "s", "time budget of RRT*, PRM* and RRT-Connect").positive());
    v(field("seed", &O::seed, "",
            "base seed: repetition r of pair i uses mixSeed(seed + 7919 i + r)"));
    v(field("coarse", &O::coarse, "",
            "SFGMP's coarse RRT-Connect path, when sfgmp.init is coarse (the line when it "
            "fails)"));
    v(field("sfgmp", &O::sfgmp, "",
            "SFGMP's options (its seed is replaced per run); sfgmp.init chooses its prior mean "
            "(auto, the default: the straight line when collision-free, else the global "
            "stage's corridors)"));
    v(field("rkhs", &O::rkhs, "", "the RKHS planner's options"));
    v(field("ompl", &O::ompl, "",
            "the OMPL planners' options (timeBudget and seed are replaced per run)"));
    v(field("metrics", &O::metrics, "", "how every path is measured"));
  }
};

}  // namespace sfgmp

namespace sfgmp::experiments {

/// \brief One run of one planner on one pair.
template <int D>
struct RunRecord {
  PlannerStatus status = PlannerStatus::NoSolution;  ///< the planner's outcome
  PointSet<D> path;           ///< its polyline (empty without a path)
  PathMetrics metrics;        ///< evaluatePath(path) (default values without a path)
  bool complete = false;      ///< a path with both ends at start and goal
  double seconds = 0;         ///< wall time, SFGMP's initial path included (s)
  /// SFGMP: where its path started (straight, global, coarse, given); Straight for the others.
  Initialisation initUsed = Initialisation::Straight;
  double initSeconds = 0;     ///< SFGMP: time to obtain its starting path(s), in `seconds` (s)
  double buildSeconds = 0;    ///< SFGMP: lattice build the run waited for, not in `seconds` (s)
  /// SFGMP: length and max occupancy of the polyline its returned path started from (NaN for
  /// the others): what the optimisation itself changed.
  double startLength = std::numeric_limits<double>::quiet_NaN();
  double startMaxOccupancy = std::numeric_limits<double>::quiet_NaN();
  int iterations = 0;         ///< the planner's iteration count
  std::uint64_t seed = 0;     ///< the seed the run used
  /// Max occupancy along the path after each iteration (SFGMP, RKHS; empty for OMPL ones).
  std::vector<double> maxOccupancyTrace;
};

/// \brief Figures of one planner over a set of runs (see the file comment).
struct PlannerStats {
  int runs = 0;                  ///< runs counted
  int completeRuns = 0;          ///< runs with a complete path (the occupancy/length sample)
  double successRate = 0;        ///< success_rate
  double maxOccupancyMean = 0;   ///< max_occupancy_mean
  double maxOccupancyStd = 0;    ///< max_occupancy_std
  double lengthMean = 0;         ///< length_mean (m)
  double lengthStd = 0;          ///< length_std (m)
  double timeMean = 0;           ///< time_mean (s)
  double timeMedian = 0;         ///< median wall time per run (s)
  /// SFGMP: mean length / max occupancy of the starting polylines over the complete runs
  /// (start_length_mean, start_max_occupancy_mean); NaN for the other planners.
  double startLengthMean = std::numeric_limits<double>::quiet_NaN();
  double startMaxOccupancyMean = std::numeric_limits<double>::quiet_NaN();
};

/// \brief The statistics of a set of runs.
template <int D>
PlannerStats summarize(const std::vector<const RunRecord<D>*>& runs);

/// \brief All runs of all planners on one pair.
template <int D>
struct PairResult {
  StartGoal<D> pair;                                          ///< the query
  std::map<std::string, std::vector<RunRecord<D>>> runs;      ///< planner -> its runs
  std::map<std::string, PlannerStats> stats;                  ///< planner -> its figures
};

/// \brief A whole comparison.
template <int D>
struct Comparison {
  std::vector<std::string> planners;             ///< in report order
  std::vector<PairResult<D>> pairs;              ///< in input order
  std::map<std::string, PlannerStats> summary;   ///< planner -> figures pooled over all pairs
  int repetitions = 0;                           ///< runs per planner and pair
  double budget = 0;                             ///< the OMPL planners' budget (s)
};

/// \brief Called with (fraction done in [0, 1], a short message) as runs finish.
using ComparisonProgress = std::function<void(double, const std::string&)>;

/// \brief Runs every planner `repetitions` times on every pair, sequentially (timings are not
/// disturbed by each other). A start or goal outside the field's bounds or not finite throws
/// InvalidArgument naming the pair; an occupied one is a failed run (InvalidStart/InvalidGoal).
template <int D>
Comparison<D> runComparison(const OccupancyField<D>& field,
                            const std::vector<StartGoal<D>>& pairs,
                            const ComparisonOptions<D>& options,
                            const ComparisonProgress& progress = {});

/// \brief The comparison as JSON text: {"pairs": [{"start": [...], "goal": [...], "results":
/// {PLANNER: STATS}}, ...], "summary": {PLANNER: STATS}} with STATS = {"success_rate",
/// "max_occupancy_mean", "max_occupancy_std", "length_mean", "length_std", "time_mean",
/// "start_length_mean", "start_max_occupancy_mean"}; NaN is written as null.
template <int D>
std::string comparisonJson(const Comparison<D>& comparison);

/// \brief SFGMP against RRT* and PRM*, pair by pair: the criteria of the Intel benchmark
/// (bench/compare). Pair indices refer to Comparison::pairs.
struct SfgmpVersusBaselines {
  double lengthFactor = 1.02;   ///< SFGMP's mean length may be this times RRT*'s
  /// Pairs on which some SFGMP run did not succeed.
  std::vector<std::size_t> sfgmpMissingPairs;
  /// Pairs on which SFGMP's mean max occupancy is above RRT*'s or PRM*'s, or its mean length
  /// above lengthFactor x RRT*'s (a baseline without a complete path cannot beat SFGMP; SFGMP
  /// needs a complete path itself).
  std::vector<std::size_t> dominanceMissingPairs;
  double dominatedFraction = 0;  ///< 1 - |dominanceMissingPairs| / pairs
  /// Median SFGMP wall time per run, its initial path included, a lattice build excluded (s).
  double sfgmpMedianSeconds = 0;
  double sfgmpMeanInitSeconds = 0;  ///< mean time to obtain the initial path per run (s)
  double sfgmpBuildSeconds = 0;     ///< lattice builds over all runs (s; once per map)
  double budget = 0;             ///< the OMPL planners' budget (s)

  bool everyPair() const { return sfgmpMissingPairs.empty(); }  ///< SFGMP succeeds everywhere
  /// SFGMP dominates on at least `fraction` of the pairs (issue 8: every pair).
  bool dominates(double fraction = 1.0) const { return dominatedFraction >= fraction; }
  /// SFGMP's median time is at most `seconds` (issue 8: 30 ms).
  bool fast(double seconds = 0.03) const { return sfgmpMedianSeconds <= seconds; }
};

/// \brief SfgmpVersusBaselines of a comparison that ran "sfgmp", "rrtstar" and "prmstar";
/// std::nullopt when one of them did not run.
template <int D>
std::optional<SfgmpVersusBaselines> sfgmpVersusBaselines(const Comparison<D>& comparison,
                                                         double lengthFactor = 1.02);

/// \brief A markdown report: the summary in the form of the paper's Table I (rows maximum
/// occupancy, path length, success rate, planning time; one column per planner) beside the
/// paper's figures, the SfgmpVersusBaselines criteria when SFGMP, RRT* and PRM* ran, then one
/// row per pair and planner.
template <int D>
std::string comparisonTable(const Comparison<D>& comparison);

/// \brief Options of writeComparisonFigureData (fields: OptionTable<experiments::FigureOptions>).
struct FigureOptions {
  int overlayRuns = 5;
  double pixelSize = 0.05;
  bool allPairs = true;

  /// \brief Throws InvalidArgument naming the first option out of range.
  void validate() const;
};

}  // namespace sfgmp::experiments

namespace sfgmp {

/// \brief The fields of experiments::FigureOptions.
template <>
struct OptionTable<experiments::FigureOptions> {
  static constexpr const char* name = "FigureOptions";
  template <class V>
  static void visit(V&& v) {
    using O = experiments::FigureOptions;
    v(field("overlayRuns", &O::overlayRuns, "", "paths kept per planner and pair (Fig. 6a-c show five)")
          .atLeast(1));
    v(field("pixelSize", &O::pixelSize, "m", "metres per pixel of the map image").positive());
    v(field("allPairs", &O::allPairs, "",
            "data for every pair; false: only the first pair (the paper's Fig. 6 shows one)"));
  }
};

}  // namespace sfgmp

namespace sfgmp::experiments {

inline void FigureOptions::validate() const { validateFields(*this); }

/// \brief Writes what the Fig. 6 figures are drawn from into `dir` (created if missing):
/// `map.png`, the field's occupancy raster over its bounds, and `figures.json` = {"image":
/// "map.png", "bounds": [xmin, ymin, xmax, ymax], "pixel_size", "planners", "display_names":
/// {PLANNER: NAME}, "overlay_runs", "pairs": [{"index", "start", "goal", "planners": {PLANNER:
/// {"paths": [up to overlayRuns polylines [[x, y]...]], "max_occupancy_traces": [per run: max
/// occupancy after each iteration (SFGMP, RKHS; empty for OMPL)], "runs", "max_occupancy_mean",
/// "max_occupancy_std", "length_mean", "length_std" (null when no complete path)}}}]}.
/// sfgmp.plot.comparison_figures(dir) draws pair_<i>_<planner>.png (Fig. 6a-c) and
/// pair_<i>_convergence.png (Fig. 6d) from them. Returns the files written.
std::vector<std::string> writeComparisonFigureData(const Comparison<2>& comparison,
                                                   const OccupancyField<2>& field,
                                                   const std::string& dir,
                                                   const FigureOptions& options = {});

/// \brief The same for a 3D comparison: `map.png` is the horizontal slice of the field at the
/// first pair's start height (the middle of the bounds without pairs), start, goal and paths
/// are projected onto it (x, y), and figures.json also holds "slice_z" (m), so
/// sfgmp.plot.comparison_figures draws it unchanged.
std::vector<std::string> writeComparisonFigureData(const Comparison<3>& comparison,
                                                   const OccupancyField<3>& field,
                                                   const std::string& dir,
                                                   const FigureOptions& options = {});

extern template struct ComparisonOptions<2>;
extern template struct ComparisonOptions<3>;

}  // namespace sfgmp::experiments
