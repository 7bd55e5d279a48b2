/// \file bind_global_planner.cpp
/// \brief Bindings of global_planner.hpp: GlobalPlannerOptions, Corridor2D / 3D, GlobalPlan2D /
/// 3D, LatticeInfo and GlobalPlanner2D / 3D (the global stage).

#include "bind_common.hpp"
#include "bind_modules.hpp"
#include "bind_options.hpp"
#include "map_guard.hpp"

#include "sfgmp/global_planner.hpp"

namespace sfgmp::python {

namespace {

template <int D>
void bindPlanner(py::module_& m) {
  using Planner = GlobalPlanner<D>;
  py::class_<Corridor<D>>(m, dimName("Corridor", D).c_str(),
                          "One corridor of the global stage: a polyline from start to goal that "
                          "is collision-free on the lattice.")
      .def_property_readonly(
          "path", [](const Corridor<D>& c) { return toNumpy<D>(c.path); },
          "Simplified polyline (N, D), start to goal (m).")
      .def_readonly("cost", &Corridor<D>::cost, "int (1 + w c) ds along the path (m).")
      .def_readonly("length", &Corridor<D>::length, "Polyline length (m).")
      .def_readonly("lattice_cost", &Corridor<D>::latticeCost,
                    "Cost of the lattice path before simplification (m).")
      .def_readonly("word", &Corridor<D>::word,
                    "2D: the reduced crossing word of its homotopy class (empty in 3D).");
  py::class_<GlobalPlan<D>>(m, dimName("GlobalPlan", D).c_str(),
                            "What GlobalPlanner.plan returns.")
      .def_readonly("status", &GlobalPlan<D>::status,
                    "exact_solution with corridors; no_solution (see message), invalid_start, "
                    "invalid_goal.")
      .def_readonly("corridors", &GlobalPlan<D>::corridors,
                    "Corridors in distinct homotopy classes, best first.")
      .def_readonly("seconds", &GlobalPlan<D>::seconds, "Query time (s), build excluded.")
      .def_readonly("build_seconds", &GlobalPlan<D>::buildSeconds,
                    "Lattice build this query waited for (s); 0 when reused.")
      .def_readonly("expansions", &GlobalPlan<D>::expansions, "Search states expanded.")
      .def_readonly("message", &GlobalPlan<D>::message, "Why there is no corridor.");

  py::class_<Planner> cls(m, dimName("GlobalPlanner", D).c_str());
  cls.attr("__doc__") = R"doc(The global stage: A* on a lattice of an occupancy field, the k best corridors in
distinct homotopy classes (2D), built once per map revision and shared between planners.

Parameters
----------
options : GlobalPlannerOptions, optional
body_points : array_like, shape (K, D), optional
    Robot body points (m); default a point robot.
)doc";
  cls.def(py::init([](const std::optional<GlobalPlannerOptions>& options, py::object body) {
            std::vector<Vec<D>> points = {Vec<D>::Zero()};
            if (!body.is_none()) {
              const PointSet<D> b = PointsIn<D>(body, "body_points").copy();
              points.clear();
              for (Eigen::Index i = 0; i < b.rows(); ++i) points.push_back(b.row(i).transpose());
            }
            return std::make_unique<Planner>(options.value_or(GlobalPlannerOptions{}), points);
          }),
          py::arg("options") = py::none(), py::arg("body_points") = py::none());
  cls.def(
      "plan",
      [](const Planner& p, const OccupancyField<D>& field, ArrayLike start, ArrayLike goal,
         double weight) {
        const Vec<D> s = toPoint<D>(start, "start");
        const Vec<D> g = toPoint<D>(goal, "goal");
        py::gil_scoped_release release;
        const ReadLock lock(field);
        return p.plan(field, s, g, weight);
      },
      py::arg("field"), py::arg("start"), py::arg("goal"), py::arg("occupancy_weight") = -1.0,
      "Up to options.corridors corridors from start to goal (builds or reuses the lattice); "
      "occupancy_weight >= 0 overrides the options' w. Raises ValueError for ends outside the "
      "field's bounds.");
  cls.def(
      "build",
      [](const Planner& p, const OccupancyField<D>& field) {
        py::gil_scoped_release release;
        const ReadLock lock(field);
        return p.build(field);
      },
      py::arg("field"), "Builds (or fetches) the lattice for the field's current revision.");
  cls.def(
      "refresh",
      [](const Planner& p, const OccupancyField<D>& field, const Box<D>& changed) {
        py::gil_scoped_release release;
        const ReadLock lock(field);
        return p.refresh(field, changed);
      },
      py::arg("field"), py::arg("changed"),
      "Updates the lattice where the field changed (BoxND) instead of rebuilding it.");
  cls.def_property_readonly("info", &Planner::info, "Figures of the current lattice.");
  cls.def_property_readonly(
      "options", [](const Planner& p) { return GlobalPlannerOptions(p.options()); },
      "The options (a copy).");
  cls.def(
      "homotopy_word",
      [](const Planner& p, ArrayLike polyline) {
        return p.homotopyWord(PointsIn<D>(polyline, "polyline").copy());
      },
      py::arg("polyline"),
      "The reduced crossing word of a polyline on the current lattice (2D; empty in 3D).");
  cls.def_static("clear_cache", &Planner::clearCache, "Empties the process-wide lattice cache.");
}

}  // namespace

void bindGlobalPlanner(py::module_& m) {
  bindOptions<GlobalPlannerOptions>(m, "GlobalPlannerOptions",
                                    "Everything that configures the global stage (lattice, "
                                    "footprint, k corridors).");
  py::class_<LatticeInfo>(m, "LatticeInfo", "Build figures of one lattice.")
      .def_readonly("cell_size", &LatticeInfo::cellSize, "h used (m)")
      .def_readonly("nodes", &LatticeInfo::nodes, "lattice nodes")
      .def_readonly("valid_nodes", &LatticeInfo::validNodes, "nodes whose footprint is free")
      .def_readonly("components", &LatticeInfo::components, "components of valid nodes")
      .def_readonly("islands", &LatticeInfo::islands, "2D: obstacles that separate classes")
      .def_readonly("build_seconds", &LatticeInfo::buildSeconds, "build wall time (s)")
      .def_readonly("bytes", &LatticeInfo::bytes, "memory held (B)")
      .def_readonly("revision", &LatticeInfo::revision, "field revision it was built from");
  bindPlanner<2>(m);
  bindPlanner<3>(m);
}

}  // namespace sfgmp::python
