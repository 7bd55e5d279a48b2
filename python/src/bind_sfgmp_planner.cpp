/// \file bind_sfgmp_planner.cpp
/// \brief Bindings of sfgmp_planner.hpp: SfgmpOptions2D / 3D, SfgmpResult2D / 3D,
/// SfgmpPlanner2D / 3D (Algorithm 1) and the robot footprints.

#include "bind_common.hpp"
#include "bind_options.hpp"
#include "bind_modules.hpp"
#include "map_guard.hpp"

#include "sfgmp/sfgmp_planner.hpp"

namespace sfgmp::python {

namespace {

template <int D>
void bindPlanner(py::module_& m) {
  using Options = SfgmpOptions<D>;
  using Result = SfgmpResult<D>;
  using Planner = SfgmpPlanner<D>;

  bindOptions<Options>(m, dimName("SfgmpOptions", D),
                        R"doc(Everything that configures SfgmpPlanner (the CLI uses the same names).

Objective U(xi) = U_obs(xi) + lambda U_dyn(xi) (Eq. (4)), c(x) the field's occupancy, U_dyn =
1/2 int ||xi'||^2 dt (Eq. (6)). `lambda` is a Python keyword, so the field is `lambda_`.)doc");

  const std::string resultName = dimName("SfgmpResult", D);
  py::class_<Result, PlannerResult<D>>(m, resultName.c_str(),
                                       "Result of SfgmpPlanner.solve: the common PlannerResult "
                                       "plus the GP path itself.")
      .def_readwrite("gp", &Result::gp, "The optimised path (GPPathND), queryable at any t.")
      .def_readwrite("converged", &Result::converged,
                     "The tolerance test was met (not just max iterations / budget).")
      .def_readwrite("mean_query_seconds", &Result::meanQuerySeconds,
                     "Mean per-iteration time in field queries (s).")
      .def_readwrite("mean_update_seconds", &Result::meanUpdateSeconds,
                     "Mean per-iteration time in the GP update (s).")
      .def_readonly("init", &Result::init,
                    "Where the initial path came from and what it cost (InitialisationReport).");

  const std::string name = dimName("SfgmpPlanner", D);
  py::class_<Planner> cls(m, name.c_str());
  cls.attr("__doc__") = R"doc(Algorithm 1: the stochastic functional gradient planner on an occupancy field.

Each iteration draws a mini-batch (t*, u*), queries P_occ at x = xi_n(t*) + u*, and where
P_occ <= P_safe moves the point by the stochastic functional gradient (Eqs. (14), (16)-(18)):
xi_{n+1}(t*) = xi_n(t*) - eta_n A^{-1} (J^T grad c(x) - lambda xi_n''(t*)); the GP, with xi_n as
prior mean, is then conditioned on the moved points and on start and goal.

Parameters
----------
field : OccupancyFieldND
    The map (kept alive by the planner).
options : SfgmpOptionsND, optional

Examples
--------
>>> planner = sfgmp.SfgmpPlanner2D(hilbert_map, sfgmp.SfgmpOptions2D(seed=3))
>>> result = planner.solve([1.0, 1.0], [9.0, 9.0])
>>> result.status, result.path.shape, result.metrics.max_occupancy
)doc";
  cls.def(py::init([](const OccupancyField<D>& field, const std::optional<Options>& options) {
            return std::make_unique<Planner>(field, options.value_or(Options{}));
          }),
          py::arg("field"), py::arg("options") = py::none(), py::keep_alive<1, 2>());
  cls.def(
      "solve",
      [](Planner& planner, ArrayLike start, ArrayLike goal, ArrayLike initial,
         Callback callback) {
        const Vec<D> s = toPoint<D>(start, "start");
        const Vec<D> g = toPoint<D>(goal, "goal");
        const ScopedPlannerCallback<Planner, GPPath<D>> scoped(planner, callback,
                                                               "callback (record, gp) -> None");
        if (initial.is_none()) {
          py::gil_scoped_release release;
          const ReadLock lock(planner.field());
          return planner.solve(s, g);
        }
        if (py::isinstance<GPPath<D>>(initial)) {
          const GPPath<D> path = py::cast<GPPath<D>>(initial);
          py::gil_scoped_release release;
          const ReadLock lock(planner.field());
          return planner.solve(s, g, path);
        }
        const PointSet<D> polyline = PointsIn<D>(initial, "initial").copy();
        py::gil_scoped_release release;
        const ReadLock lock(planner.field());
        return planner.solve(s, g, polyline);
      },
      py::arg("start"), py::arg("goal"), py::arg("initial") = py::none(),
      py::arg("callback") = py::none(),
      R"doc(Plans from start to goal.

Parameters
----------
start, goal : array_like, shape (D,)
initial : array_like, shape (N, D), or GPPathND, optional
    Initial path: a polyline (smoothed by GPPath.from_polyline, its ends then moved to start and
    goal) or a GP path used as prior mean. Default: options.init ('auto': the straight line
    when it is collision-free, else the global stage's corridors).
callback : callable, optional
    Called after every iteration as callback(record: IterationRecord, gp: GPPathND).

Returns
-------
SfgmpResultND
    status (PlannerStatus), path (N, D), metrics, trace, gp, converged, ...

Raises
------
ValueError
    When start or goal is not finite, has the wrong shape, or lies outside field.bounds.
)doc");
  cls.def(
      "replan",
      [](Planner& planner, const Result& previous, ArrayLike start, ArrayLike goal,
         const std::optional<Box<D>>& changed) {
        const Vec<D> s = toPoint<D>(start, "start");
        const Vec<D> g = toPoint<D>(goal, "goal");
        py::gil_scoped_release release;
        const ReadLock lock(planner.field());
        return planner.replan(previous, s, g, changed);
      },
      py::arg("previous"), py::arg("start"), py::arg("goal"), py::arg("changed") = py::none(),
      R"doc(Warm start: plans again from a previous result, with a new start, on the field as it is now.

The prior mean is the rest of previous's path (from its point nearest `start`); when that is
blocked (e.g. by newly inserted scans) the global stage's corridors are refined beside it.
`changed` (BoxND) bounds where the map changed, so the lattice is updated there only.
)doc");
  cls.def_property_readonly("options", [](const Planner& p) { return Options(p.options()); },
                            "The options (validated at construction; a copy).");
  cls.def_property_readonly("field", &Planner::field, py::return_value_policy::reference_internal,
                            "The field planned on.");
}

}  // namespace

void bindSfgmpPlanner(py::module_& m) {
  py::enum_<Initialisation> init(m, "Initialisation",
                                 "Where SFGMP's initial path (the prior mean) comes from.");
  init.value("auto", Initialisation::Auto, "the straight line when collision-free, else global")
      .value("straight", Initialisation::Straight, "the straight line")
      .value("global", Initialisation::Global, "the global stage's corridors, the best kept")
      .value("coarse", Initialisation::Coarse, "a coarse sampling-based path (OMPL)")
      .value("given", Initialisation::Given, "(reports) the caller's initial path")
      .value("warm", Initialisation::Warm, "(reports) replan: the rest of the previous path");
  enumFromString(init, [](const std::string& s) { return initialisationFromString(s); });
  init.def("__str__", [](Initialisation i) { return toString(i); });
  py::class_<RefinedStart>(m, "RefinedStart", "One starting path SFGMP refined.")
      .def_readonly("start_length", &RefinedStart::startLength, "starting polyline length (m)")
      .def_readonly("start_max_occupancy", &RefinedStart::startMaxOccupancy,
                    "its max occupancy (before SFGMP)")
      .def_readonly("length", &RefinedStart::length, "SFGMP's path length from it (m)")
      .def_readonly("max_occupancy", &RefinedStart::maxOccupancy, "its max occupancy")
      .def_readonly("objective", &RefinedStart::objective, "the paper's U, by which it is ranked")
      .def_readonly("success", &RefinedStart::success, "it passed the success test")
      .def_readonly("iterations", &RefinedStart::iterations, "SFGMP iterations");
  py::class_<InitialisationReport>(m, "InitialisationReport",
                                   "How the initial path was chosen and what it cost.")
      .def_readonly("requested", &InitialisationReport::requested, "options.init")
      .def_readonly("used", &InitialisationReport::used, "where the returned path started")
      .def_readonly("seconds", &InitialisationReport::seconds,
                    "time to obtain the starting path(s), lattice build excluded (s)")
      .def_readonly("build_seconds", &InitialisationReport::buildSeconds,
                    "lattice build this call waited for (s); not in plan_seconds")
      .def_readonly("starts", &InitialisationReport::starts, "the starting paths refined")
      .def_readonly("chosen", &InitialisationReport::chosen, "index of the one returned")
      .def_readonly("start_length", &InitialisationReport::startLength,
                    "length of the returned path's starting polyline (m)")
      .def_readonly("start_max_occupancy", &InitialisationReport::startMaxOccupancy,
                    "its max occupancy (before SFGMP)")
      .def_readonly("message", &InitialisationReport::message,
                    "why a stage found nothing (e.g. no path)");
  bindPlanner<2>(m);
  bindPlanner<3>(m);

  m.def(
      "disc_footprint",
      [](double radius, int n, bool withCentre, int dimension) -> py::object {
        auto pack = [](const auto& list, auto dim) {
          constexpr int D = decltype(dim)::value;
          auto out = newMatrix(static_cast<Eigen::Index>(list.size()), D);
          auto view = mapPoints<D>(out);
          for (std::size_t i = 0; i < list.size(); ++i)
            view.row(static_cast<Eigen::Index>(i)) = list[i].transpose();
          return out;
        };
        if (dimension == 2)
          return pack(discFootprint<2>(radius, n, withCentre), std::integral_constant<int, 2>{});
        if (dimension == 3)
          return pack(discFootprint<3>(radius, n, withCentre), std::integral_constant<int, 3>{});
        throw py::value_error("dimension must be 2 or 3, got " + std::to_string(dimension));
      },
      py::arg("radius"), py::arg("n") = 8, py::arg("with_centre") = true,
      py::arg("dimension") = 2,
      "Robot body points: n points evenly on a circle (2D) or a sphere (3D, Fibonacci lattice) of "
      "radius `radius` (m), plus the centre when `with_centre`: shape (K, dimension), for "
      "SfgmpOptions.body_points.");
  m.def(
      "polygon_footprint",
      [](ArrayLike vertices, double spacing, bool withCentre) {
        const PointSet<2> v = PointsIn<2>(vertices, "vertices").copy();
        const auto list = polygonFootprint(v, spacing, withCentre);
        auto out = newMatrix(static_cast<Eigen::Index>(list.size()), 2);
        auto view = mapPoints<2>(out);
        for (std::size_t i = 0; i < list.size(); ++i)
          view.row(static_cast<Eigen::Index>(i)) = list[i].transpose();
        return out;
      },
      py::arg("vertices"), py::arg("spacing"), py::arg("with_centre") = true,
      "Body points on the boundary of a 2D polygon (vertices (M, 2), m, in order) at most "
      "`spacing` apart (vertices included), plus the origin when `with_centre`: shape (K, 2).");
}

}  // namespace sfgmp::python
