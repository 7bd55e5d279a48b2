#pragma once
/// \file simulation.hpp
/// \brief The simulation study of the paper's §IV-A: a random world, its Hilbert map, RKHS on the
/// precomputed cost field (Fig. 1), RKHS on the Hilbert map with several support sizes (Fig. 3)
/// and SFGMP on the Hilbert map over several seeds (Fig. 4); and its report (JSON, a markdown
/// table, figures), which `sfgmp simulate` and Python write alike.

#include "sfgmp/cost_field.hpp"
#include "sfgmp/hilbert_map.hpp"
#include "sfgmp/rkhs_planner.hpp"
#include "sfgmp/sfgmp_planner.hpp"
#include "sfgmp/world.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace sfgmp::experiments {

/// \brief Everything the study uses; the defaults reproduce the documented study (fields:
/// OptionTable<experiments::SimulationOptions>).
struct SimulationOptions {
  WorldOptions<2> world = defaultWorld();
  WorldSamplingOptions sampling;
  HilbertMapOptions map = defaultMap();
  CostFieldOptions cost;
  RkhsOptions<2> rkhs;
  int rkhsCostSupport = 50;
  std::vector<int> rkhsSupport = {5, 50, 100, 200};
  SfgmpOptions<2> sfgmp;
  int seeds = 10;
  std::uint64_t firstSeed = 0;
  int snapshotEvery = 5;
  int meanPathSamples = 201;

  /// \brief The study's world: 10 m x 10 m, 5 discs and 3 boxes, seed 3.
  static WorldOptions<2> defaultWorld();
  /// \brief The study's map: sparse features, gamma 10 / m^2, spacing 0.2 m, 5 epochs.
  static HilbertMapOptions defaultMap();
  /// \brief Throws InvalidArgument naming the first option out of range.
  void validate() const;
};

}  // namespace sfgmp::experiments

namespace sfgmp {

/// \brief The fields of experiments::SimulationOptions.
template <>
struct OptionTable<experiments::SimulationOptions> {
  static constexpr const char* name = "SimulationOptions";
  template <class V>
  static void visit(V&& v) {
    using O = experiments::SimulationOptions;
    v(field("world", &O::world, "", "the random world (seed included)"));
    v(field("sampling", &O::sampling, "", "its Hilbert-map training data (§IV-A)"));
    v(field("map", &O::map, "", "the Hilbert map fitted to that data"));
    v(field("cost", &O::cost, "", "Eq. (19) for the RKHS reference run (Fig. 1)"));
    v(field("rkhs", &O::rkhs, "", "RKHS options (supportPoints set per run)"));
    v(field("rkhsCostSupport", &O::rkhsCostSupport, "", "N of the RKHS run on the cost field")
          .atLeast(1));
    v(field("rkhsSupport", &O::rkhsSupport, "", "N of the RKHS runs on the map (Fig. 3)")
          .atLeast(1));
    v(field("sfgmp", &O::sfgmp, "", "SFGMP options (seed set per run)"));
    v(field("seeds", &O::seeds, "", "SFGMP repetitions (Fig. 4)").atLeast(1));
    v(field("firstSeed", &O::firstSeed, "", "SFGMP seeds are firstSeed, firstSeed + 1, ..."));
    v(field("snapshotEvery", &O::snapshotEvery, "",
            "RKHS on the cost field: keep every n-th iterate")
          .atLeast(1));
    v(field("meanPathSamples", &O::meanPathSamples, "",
            "samples of the mean SFGMP path (uniform in t)")
          .atLeast(2));
  }
};

}  // namespace sfgmp

namespace sfgmp::experiments {

/// \brief One planning run of the study.
struct SimulationRun {
  std::string planner;        ///< "rkhs" or "sfgmp"
  std::string field;          ///< "cost_field" or "hilbert_map": the field planned on
  int support = 0;            ///< RKHS support size N (0 for SFGMP)
  std::uint64_t seed = 0;     ///< SFGMP seed (0 for RKHS)
  PlannerResult<2> result;    ///< status, path, metrics on the planned-on field, trace
  /// The path measured on the Hilbert map, with the true clearance from the world geometry.
  PathMetrics onMap;
  /// Success on the Hilbert map (onMap.success): the figure the study compares.
  bool success() const { return onMap.success; }
};

/// \brief What runSimulationStudy returns (everything the figures and tables need).
struct SimulationReport {
  SimulationOptions options;               ///< the options the study ran with
  World<2> world;                          ///< the world
  LabelledPoints<2> data;                  ///< its training data
  std::shared_ptr<const HilbertMap<2>> map;  ///< the fitted Hilbert map
  /// Fraction of a 0.1 m grid (cells more than 0.2 m from any boundary) whose p >= 0.5 agrees
  /// with the geometry (inside / outside).
  double mapAgreement = 0;
  double fitSeconds = 0;                   ///< Hilbert-map training time (s)
  SimulationRun rkhsCost;                  ///< RKHS on the cost field (Fig. 1)
  std::vector<PointSet<2>> rkhsCostSnapshots;  ///< its iterates (every snapshotEvery)
  std::vector<SimulationRun> rkhsMap;      ///< RKHS on the Hilbert map, one per support size
  std::vector<SimulationRun> sfgmp;        ///< SFGMP on the Hilbert map, one per seed
  PointSet<2> sfgmpMeanPath;               ///< mean of the SFGMP paths at common t (Fig. 4a)
  std::vector<double> sfgmpMeanMaxOccupancy;  ///< mean max occupancy per iteration (Fig. 4b)
  PathMetrics sfgmpMeanPathMetrics;        ///< the mean path measured on the map
  int sfgmpSuccesses = 0;                  ///< SFGMP runs that succeed on the map
  int rkhsMapSuccesses = 0;                ///< RKHS runs on the map that succeed
};

/// \brief Runs the whole study (deterministic for given options). Throws InvalidArgument on
/// bad options and std::runtime_error when the world cannot be generated.
SimulationReport runSimulationStudy(const SimulationOptions& options = {},
                                    const ProgressCallback& progress = {});

/// \brief The report as JSON text (indented): {"world": {"seed", "obstacles", "start", "goal",
/// "bounds": [xmin, ymin, xmax, ymax], "discs": [[cx, cy, r]...], "boxes": [[cx, cy, hx, hy]...]},
/// "map": {"training_points", "fit_seconds", "agreement"}, "rkhs_cost_field": RUN + {"iterates":
/// [PATH...]}, "rkhs_hilbert_map": [RUN...], "sfgmp": [RUN...], "sfgmp_successes",
/// "sfgmp_seeds", "sfgmp_mean_path": METRICS + {"path": PATH}, "sfgmp_mean_max_occupancy": [...],
/// "rkhs_hilbert_map_successes", "training_data": [[x, y, label]...], "images":
/// {"hilbert_map", "cost_field": file names in the folder, "pixel_size" (m)}}; RUN = {"planner",
/// "field", "status", "iterations", "plan_seconds", "on_planning_field": METRICS,
/// "on_hilbert_map": METRICS, "success", "support" (RKHS) or "seed" (SFGMP), "path": PATH,
/// "trace": {"iteration": [...], "max_occupancy": [...]}}; METRICS = {"success",
/// "max_occupancy", "length", "start_error", "goal_error", "min_clearance" (null when unknown)};
/// PATH = [[x, y]...]. sfgmp.plot.simulation_figures draws Figs. 1-4 from it.
std::string simulationJson(const SimulationReport& report);

/// \brief A markdown report: the world and map, one table row per run, the success counts.
std::string simulationTable(const SimulationReport& report);

/// \brief Writes the raster images the figures are drawn on into `dir` (which must exist):
/// hilbert_map.png (the fitted map) and cost_field.png (Eq. (19)) over the world's bounds at
/// 0.02 m per pixel. Returns the files written.
std::vector<std::string> writeSimulationImages(const SimulationReport& report,
                                               const std::string& dir);

}  // namespace sfgmp::experiments
