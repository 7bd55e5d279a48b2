/// \file bind_simulation.cpp
/// \brief Bindings of experiments/simulation.hpp: the paper's §IV-A simulation study as one call,
/// and its report (JSON, markdown, figures) as `sfgmp simulate --out` writes it.

#include "bind_common.hpp"
#include "bind_options.hpp"
#include "bind_modules.hpp"
#include "map_guard.hpp"

#include "sfgmp/experiments/simulation.hpp"

#include <filesystem>

namespace sfgmp::python {

using experiments::SimulationOptions;
using experiments::SimulationReport;
using experiments::SimulationRun;

void bindSimulation(py::module_& m) {
  using O = SimulationOptions;
  bindOptions<O>(m, "SimulationOptions",
                 "Everything the §IV-A simulation study uses; the defaults reproduce the "
                 "documented study.")
      .def_static("default_world", &O::defaultWorld,
                  "The study's world: 10 m x 10 m, 5 discs and 3 boxes, seed 3.")
      .def_static("default_map", &O::defaultMap,
                  "The study's map: sparse features, gamma 10 / m^2, spacing 0.2 m, 5 epochs.");

  py::class_<SimulationRun>(m, "SimulationRun", "One planning run of the simulation study.")
      .def_readonly("planner", &SimulationRun::planner, "'rkhs' or 'sfgmp'")
      .def_readonly("field", &SimulationRun::field,
                    "'cost_field' or 'hilbert_map': the field planned on")
      .def_readonly("support", &SimulationRun::support, "RKHS support size N (0 for SFGMP)")
      .def_readonly("seed", &SimulationRun::seed, "SFGMP seed (0 for RKHS)")
      .def_readonly("result", &SimulationRun::result,
                    "status, path, metrics on the planned-on field, trace (PlannerResult2D)")
      .def_readonly("on_map", &SimulationRun::onMap,
                    "the path measured on the Hilbert map, with the true clearance (PathMetrics)")
      .def_property_readonly("success", &SimulationRun::success,
                             "success on the Hilbert map (on_map.success)")
      .def("__repr__", [](const SimulationRun& r) {
        return "SimulationRun(planner='" + r.planner + "', field='" + r.field +
               "', support=" + std::to_string(r.support) + ", seed=" + std::to_string(r.seed) +
               ", success=" + (r.success() ? "True" : "False") + ")";
      });

  using R = SimulationReport;
  py::class_<R>(m, "SimulationReport", "Everything the study's figures and tables need.")
      .def_readonly("world", &R::world, "the world (World2D)")
      .def_readonly("data", &R::data, "its training data (Dataset2D)")
      .def_property_readonly(
          "map", [](const R& r) -> py::object {
            if (!r.map) return py::none();
            return py::cast(GuardedHilbertMap<2>(HilbertMap<2>(*r.map)));
          },
          "the fitted Hilbert map (HilbertMap2D, a copy)")
      .def_readonly("map_agreement", &R::mapAgreement,
                    "fraction of a 0.1 m grid (cells > 0.2 m from any boundary) whose p >= 0.5 "
                    "agrees with the geometry")
      .def_readonly("fit_seconds", &R::fitSeconds, "Hilbert-map training time (s)")
      .def_readonly("rkhs_cost", &R::rkhsCost, "RKHS on the cost field (Fig. 1)")
      .def_property_readonly(
          "rkhs_cost_snapshots",
          [](const R& r) {
            py::list out;
            for (const auto& p : r.rkhsCostSnapshots) out.append(toNumpy<2>(p));
            return out;
          },
          "its iterates, every snapshot_every (list of (M, 2) arrays)")
      .def_readonly("rkhs_map", &R::rkhsMap, "RKHS on the Hilbert map, one run per support size")
      .def_readonly("sfgmp", &R::sfgmp, "SFGMP on the Hilbert map, one run per seed")
      .def_property_readonly("sfgmp_mean_path", [](const R& r) { return toNumpy<2>(r.sfgmpMeanPath); },
                             "mean of the SFGMP paths at common t (Fig. 4a), (M, 2)")
      .def_readonly("sfgmp_mean_max_occupancy", &R::sfgmpMeanMaxOccupancy,
                    "mean max occupancy per iteration (Fig. 4b)")
      .def_readonly("sfgmp_mean_path_metrics", &R::sfgmpMeanPathMetrics,
                    "the mean path measured on the map (PathMetrics)")
      .def_readonly("sfgmp_successes", &R::sfgmpSuccesses, "SFGMP runs that succeed on the map")
      .def_readonly("rkhs_map_successes", &R::rkhsMapSuccesses,
                    "RKHS runs on the map that succeed")
      .def_readonly("options", &R::options, "the options the study ran with (SimulationOptions)")
      .def("to_json", &experiments::simulationJson,
           "The JSON of `sfgmp simulate --out DIR` (DIR/simulation.json).")
      .def("to_markdown", &experiments::simulationTable,
           "The markdown table of `sfgmp simulate` (DIR/simulation.md).")
      .def(
          "write_images",
          [](const R& r, PathLike dir) {
            const std::string d = toPath(dir, "dir");
            return withFile(d, FileAccess::Write, [&] {
              std::filesystem::create_directories(d);
              return experiments::writeSimulationImages(r, d);
            });
          },
          py::arg("dir"),
          "Writes the map images of `sfgmp simulate --out` (hilbert_map.png, cost_field.png) into "
          "`dir` (created if missing); returns the files written. With to_json() saved there as "
          "simulation.json, sfgmp.plot.simulation_figures(dir) draws Figs. 1-4.");

  m.def(
      "run_simulation_study",
      [](const std::optional<O>& options, Callback progress) {
        const O o = options.value_or(O{});
        ProgressCallback cb;
        if (!progress.is_none()) {
          PyCallback fn(progress, "progress (fraction, message) -> None");
          cb = [fn](double fraction, const char* message) { fn(fraction, std::string(message)); };
        }
        SimulationReport report;
        {
          py::gil_scoped_release release;
          report = experiments::runSimulationStudy(o, cb);
        }
        return report;
      },
      py::arg("options") = py::none(), py::arg("progress") = py::none(),
      "The compiled half of sfgmp.run_simulation_study (python/sfgmp/_keywords.py), which "
      "documents it and also takes the SimulationOptions fields by keyword.");
}

}  // namespace sfgmp::python
