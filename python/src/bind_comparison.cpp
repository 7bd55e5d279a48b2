/// \file bind_comparison.cpp
/// \brief Bindings of experiments/comparison.hpp: SFGMP against RRT*, PRM* (and RKHS,
/// RRT-Connect) over start-goal pairs — the paper's Table I made repeatable (only with the OMPL
/// plugin); and the pairs files it reads (io/csv.hpp, always).

#include "bind_common.hpp"
#include "bind_options.hpp"
#include "bind_modules.hpp"
#include "map_guard.hpp"

#include "sfgmp/experiments/planners.hpp"
#include "sfgmp/io/csv.hpp"
#ifdef SFGMP_HAVE_OMPL
#include "sfgmp/experiments/comparison.hpp"
#endif

namespace sfgmp::python {
namespace {

// Pairs from a (K, 2 D) array [start, goal] or a sequence of (start, goal).
template <int D>
std::vector<StartGoal<D>> toPairs(py::handle obj) {
  std::vector<StartGoal<D>> pairs;
  if (py::isinstance<py::array>(obj)) {
    DoubleArray a = toDoubleArray(obj, "pairs");
    if (a.ndim() != 2 || a.shape(1) != 2 * D)
      throw py::value_error("pairs must have shape (K, " + std::to_string(2 * D) +
                            ") (start then goal coordinates), got shape " + shapeString(a));
    requireFinite(a, "pairs");
    for (py::ssize_t i = 0; i < a.shape(0); ++i) {
      StartGoal<D> p;
      for (int k = 0; k < D; ++k) {
        p.start[k] = a.data()[i * 2 * D + k];
        p.goal[k] = a.data()[i * 2 * D + D + k];
      }
      pairs.push_back(p);
    }
    return pairs;
  }
  for (py::handle item : py::reinterpret_borrow<py::iterable>(obj)) {
    auto seq = py::reinterpret_borrow<py::sequence>(item);
    if (py::len(seq) != 2) throw py::value_error("each pair must be (start, goal)");
    StartGoal<D> p;
    p.start = toPoint<D>(seq[0], "start");
    p.goal = toPoint<D>(seq[1], "goal");
    pairs.push_back(p);
  }
  return pairs;
}

template <int D>
py::array_t<double> pairsToNumpy(const std::vector<StartGoal<D>>& pairs) {
  auto out = newMatrix(static_cast<Eigen::Index>(pairs.size()), 2 * D);
  double* o = out.mutable_data();
  for (std::size_t i = 0; i < pairs.size(); ++i)
    for (int k = 0; k < D; ++k) {
      o[i * 2 * D + k] = pairs[i].start[k];
      o[i * 2 * D + D + k] = pairs[i].goal[k];
    }
  return out;
}

void bindPairs(py::module_& m) {
  m.def(
      "read_pairs",
      [](PathLike path) -> py::object {
        const std::string p = inputPath(path);
        const int dim = withFile(p, FileAccess::Read, [&] { return io::pairsDimension(p); });
        if (dim == 2)
          return pairsToNumpy<2>(withFile(p, FileAccess::Read, [&] { return io::readPairs<2>(p); }));
        return pairsToNumpy<3>(withFile(p, FileAccess::Read, [&] { return io::readPairs<3>(p); }));
      },
      py::arg("path"),
      "Reads a pairs CSV file (header start_x,start_y[,start_z],goal_x,goal_y[,goal_z], any "
      "order): an array (K, 2 D), start then goal per row. OSError / FormatError on bad files.");
  m.def(
      "write_pairs",
      [](ArrayLike pairs, PathLike path) {
        const std::string p = toPath(path);
        DoubleArray a = toDoubleArray(pairs, "pairs");
        if (a.ndim() == 2 && a.shape(1) == 6) {
          const auto v = toPairs<3>(pairs);
          withFile(p, FileAccess::Write, [&] { io::writePairs<3>(v, p); });
        } else {
          const auto v = toPairs<2>(pairs);
          withFile(p, FileAccess::Write, [&] { io::writePairs<2>(v, p); });
        }
      },
      py::arg("pairs"), py::arg("path"),
      "Writes pairs (K, 4) or (K, 6) as the CSV read_pairs reads, atomically.");
}

// Planner names (experiments/planners.hpp): the one table sfgmp.plan selects from.
void bindPlanners(py::module_& m) {
  m.def("planner_names", &experiments::availablePlanners,
        "The planners sfgmp.plan and run_comparison accept, as built: 'sfgmp', 'rkhs' and, with "
        "the OMPL plugin, 'rrtstar', 'prmstar', 'rrtconnect'.");
  m.def(
      "planner_name",
      [](const std::string& name) {
        return experiments::toString(experiments::plannerFromName(name));
      },
      py::arg("name"),
      "The planner `name` if it is one of planner_names(); ValueError naming it otherwise.");
  // The planner an options object belongs to (sfgmp.plan without planner=...).
  const auto named = [&m](auto tag, const char* name) {
    using O = typename decltype(tag)::type;
    m.def("planner_for_options", [name](const O&) { return std::string(name); },
          py::arg("options"));
  };
  named(std::common_type<SfgmpOptions<2>>{}, "sfgmp");
  named(std::common_type<SfgmpOptions<3>>{}, "sfgmp");
  named(std::common_type<RkhsOptions<2>>{}, "rkhs");
  named(std::common_type<RkhsOptions<3>>{}, "rkhs");
  m.def(
      "planner_for_options",
      [](py::handle options) -> std::string {
        throw py::value_error("options of type " +
                              py::cast<std::string>(py::type::of(options).attr("__name__")) +
                              " select no planner (OMPL options need planner='rrtstar', "
                              "'prmstar' or 'rrtconnect')");
      },
      py::arg("options"),
      "The planner an options object configures: 'sfgmp' for SfgmpOptionsND, 'rkhs' for "
      "RkhsOptionsND; ValueError for any other.");
}

#ifdef SFGMP_HAVE_OMPL

namespace ex = experiments;

py::dict statsDict(const ex::PlannerStats& s) {
  py::dict d;
  d["runs"] = s.runs;
  d["complete_runs"] = s.completeRuns;
  d["success_rate"] = s.successRate;
  d["max_occupancy_mean"] = s.maxOccupancyMean;
  d["max_occupancy_std"] = s.maxOccupancyStd;
  d["length_mean"] = s.lengthMean;
  d["length_std"] = s.lengthStd;
  d["time_mean"] = s.timeMean;
  d["time_median"] = s.timeMedian;
  d["start_length_mean"] = s.startLengthMean;
  d["start_max_occupancy_mean"] = s.startMaxOccupancyMean;
  return d;
}

template <int D>
void bindComparisonDim(py::module_& m) {
  using Options = ex::ComparisonOptions<D>;
  bindOptions<Options>(m, dimName("ComparisonOptions", D),
                       "Everything that configures run_comparison (the paper's Table I).");

  using Run = ex::RunRecord<D>;
  py::class_<Run>(m, dimName("RunRecord", D).c_str(), "One run of one planner on one pair.")
      .def_readonly("status", &Run::status, "the planner's outcome (PlannerStatus)")
      .def_property_readonly("path", [](const Run& r) { return toNumpy<D>(r.path); },
                             "its polyline (N, D); (0, D) without a path")
      .def_readonly("metrics", &Run::metrics, "evaluate_path of the path (PathMetrics)")
      .def_readonly("complete", &Run::complete, "a path with both ends at start and goal")
      .def_readonly("seconds", &Run::seconds,
                    "wall time, SFGMP's initial path included, a lattice build excluded (s)")
      .def_readonly("init_used", &Run::initUsed,
                    "SFGMP: where its path started (Initialisation)")
      .def_readonly("init_seconds", &Run::initSeconds,
                    "SFGMP: time to obtain its starting path(s) (s)")
      .def_readonly("build_seconds", &Run::buildSeconds,
                    "SFGMP: the lattice build the run waited for (s), not in seconds")
      .def_readonly("start_length", &Run::startLength,
                    "SFGMP: length of the polyline its path started from (m)")
      .def_readonly("start_max_occupancy", &Run::startMaxOccupancy,
                    "SFGMP: max occupancy of that polyline")
      .def_readonly("iterations", &Run::iterations, "the planner's iteration count")
      .def_readonly("seed", &Run::seed, "the seed the run used")
      .def_readonly("max_occupancy_trace", &Run::maxOccupancyTrace,
                    "max occupancy after each iteration (SFGMP, RKHS; empty for OMPL)");

  using Pair = ex::PairResult<D>;
  py::class_<Pair>(m, dimName("PairResult", D).c_str(), "All runs of all planners on one pair.")
      .def_property_readonly("start", [](const Pair& p) { return toNumpy<D>(p.pair.start); },
                             "start (D,)")
      .def_property_readonly("goal", [](const Pair& p) { return toNumpy<D>(p.pair.goal); },
                             "goal (D,)")
      .def_readonly("runs", &Pair::runs, "planner -> list of RunRecordND")
      .def_readonly("stats", &Pair::stats, "planner -> PlannerStats");

  using Comp = ex::Comparison<D>;
  auto cls = py::class_<Comp>(m, dimName("Comparison", D).c_str(),
                              "A whole comparison: every run, per-pair and pooled statistics.")
      .def_readonly("planners", &Comp::planners, "planner names in report order")
      .def_readonly("pairs", &Comp::pairs, "per-pair results (list of PairResultND)")
      .def_readonly("summary", &Comp::summary, "planner -> PlannerStats pooled over all pairs")
      .def_readonly("repetitions", &Comp::repetitions, "runs per planner and pair")
      .def_readonly("budget", &Comp::budget, "the OMPL planners' budget (s)")
      .def("to_json", [](const Comp& c) { return ex::comparisonJson<D>(c); },
           "The JSON of `sfgmp compare --json`: {\"pairs\": [...], \"summary\": {PLANNER: STATS}} "
           "(NaN as null).")
      .def("to_markdown", [](const Comp& c) { return ex::comparisonTable<D>(c); },
           "A markdown report: the summary in the form of the paper's Table I, then one row per "
           "pair and planner.");
  if constexpr (D == 2) {
    cls.def(
        "write_figure_data",
        [](const Comp& c, const OccupancyField<2>& field, PathLike dir,
           const std::optional<ex::FigureOptions>& options) {
          const std::string d = toPath(dir, "dir");
          const ex::FigureOptions o = options.value_or(ex::FigureOptions{});
          return withFile(d, FileAccess::Write,
                          [&] {  // runs with the GIL released
                            const ReadLock lock(field);
                            return ex::writeComparisonFigureData(c, field, d, o);
                          });
        },
        py::arg("field"), py::arg("dir"), py::arg("options") = py::none(),
        "Writes map.png (the field's occupancy raster) and figures.json (paths, traces, "
        "statistics) into `dir`, what sfgmp.plot.comparison_figures(dir) draws Fig. 6 from; "
        "returns the files written.");
  }

  m.def(
      "run_comparison",
      [](const OccupancyField<D>& field, ArrayLike pairs, const std::optional<Options>& options,
         Callback progress) {
        const auto p = toPairs<D>(pairs);
        const Options o = options.value_or(Options{});
        ex::ComparisonProgress cb;
        if (!progress.is_none()) {
          PyCallback fn(progress, "progress (fraction, message) -> None");
          cb = [fn](double fraction, const std::string& message) { fn(fraction, message); };
        }
        Comp result;
        {
          py::gil_scoped_release release;
          const ReadLock lock(field);
          result = ex::runComparison<D>(field, p, o, cb);
        }
        return result;
      },
      py::arg("field"), py::arg("pairs"), py::arg("options") = py::none(),
      py::arg("progress") = py::none(),
      "The compiled half of sfgmp.run_comparison (python/sfgmp/_keywords.py), which documents "
      "it and also takes the ComparisonOptions fields by keyword.");
}

void bindComparisonAll(py::module_& m) {
  py::class_<ex::PlannerStats>(m, "PlannerStats", "Figures of one planner over a set of runs.")
      .def_readonly("runs", &ex::PlannerStats::runs, "runs counted")
      .def_readonly("complete_runs", &ex::PlannerStats::completeRuns,
                    "runs with a complete path (the occupancy / length sample)")
      .def_readonly("success_rate", &ex::PlannerStats::successRate, "fraction of successes")
      .def_readonly("max_occupancy_mean", &ex::PlannerStats::maxOccupancyMean, "mean max occupancy")
      .def_readonly("max_occupancy_std", &ex::PlannerStats::maxOccupancyStd,
                    "sample standard deviation of max occupancy")
      .def_readonly("length_mean", &ex::PlannerStats::lengthMean, "mean length (m)")
      .def_readonly("length_std", &ex::PlannerStats::lengthStd, "length standard deviation (m)")
      .def_readonly("time_mean", &ex::PlannerStats::timeMean, "mean wall time per run (s)")
      .def_readonly("time_median", &ex::PlannerStats::timeMedian, "median wall time per run (s)")
      .def_readonly("start_length_mean", &ex::PlannerStats::startLengthMean,
                    "SFGMP: mean length of the starting polylines (m); NaN for the others")
      .def_readonly("start_max_occupancy_mean", &ex::PlannerStats::startMaxOccupancyMean,
                    "SFGMP: mean max occupancy of the starting polylines; NaN for the others")
      .def("to_dict", &statsDict, "The figures as a dict.")
      .def("__repr__", [](const ex::PlannerStats& s) {
        return "PlannerStats(" + py::cast<std::string>(py::repr(statsDict(s))) + ")";
      });

  bindOptions<ex::FigureOptions>(m, "FigureOptions", "Options of Comparison2D.write_figure_data.");

  bindComparisonDim<2>(m);
  bindComparisonDim<3>(m);
}

#endif  // SFGMP_HAVE_OMPL

}  // namespace

void bindComparison(py::module_& m) {
  bindPairs(m);
  bindPlanners(m);
#ifdef SFGMP_HAVE_OMPL
  bindComparisonAll(m);
#endif
}

}  // namespace sfgmp::python
