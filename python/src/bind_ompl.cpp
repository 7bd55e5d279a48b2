/// \file bind_ompl.cpp
/// \brief Bindings of plugins/ompl (sfgmp/ompl/baselines.hpp): RRT*, PRM* and RRT-Connect from
/// OMPL on any occupancy field, and SFGMP's coarse initial path. Empty without the plugin
/// (sfgmp.HAVE_OMPL is then False).

#include "bind_common.hpp"
#include "bind_options.hpp"
#include "bind_modules.hpp"
#include "map_guard.hpp"

#ifdef SFGMP_HAVE_OMPL
#include "sfgmp/ompl/baselines.hpp"
#endif

namespace sfgmp::python {

#ifdef SFGMP_HAVE_OMPL

namespace {

template <int D>
void bindOmplDim(py::module_& m) {
  using Options = ompl::OmplOptions<D>;
  using Coarse = ompl::CoarsePathOptions<D>;
  using Planner = ompl::OmplPlanner<D>;

  bindOptions<Options>(m, dimName("OmplOptions", D),
                       R"doc(Everything that defines an OMPL baseline query.

A state is valid when it lies inside the field's bounds and every body point's occupancy is
below valid_threshold; motions are checked at most motion_spacing apart; the objective is path
length (plus clearance_weight times the occupancy integral when > 0).)doc");
  bindOptions<Coarse>(m, dimName("CoarsePathOptions", D),
                      "The options of coarse_path(): short RRT-Connect runs, simplified, the "
                      "shortest kept (SFGMP's optional initial path, §III-C-2).");

  const std::string name = dimName("OmplPlanner", D);
  py::class_<Planner> cls(m, name.c_str());
  cls.attr("__doc__") = R"doc(RRT*, PRM* or RRT-Connect from OMPL 1.5 on an occupancy field.

Each solve() builds a fresh OMPL problem, seeded with options.seed. RRT* and RRT-Connect
reproduce a run exactly only when it ends before the time budget (max_iterations, or the first
solution for RRT-Connect); PRM* is never bit-reproducible (OMPL times its phases).

Parameters
----------
field : OccupancyFieldND
    The map (kept alive by the planner).
kind : PlannerKind or str
    'rrtstar', 'prmstar' or 'rrtconnect'.
options : OmplOptionsND, optional
)doc";
  cls.def(py::init([](const OccupancyField<D>& field, EnumName kind,
                      const std::optional<Options>& options) {
            const auto k = toEnum<ompl::PlannerKind>(kind, &ompl::plannerKindFromString);
            return std::make_unique<Planner>(field, k, options.value_or(Options{}));
          }),
          py::arg("field"), py::arg("kind"), py::arg("options") = py::none(),
          py::keep_alive<1, 2>());
  cls.def(
      "solve",
      [](Planner& planner, ArrayLike start, ArrayLike goal) {
        const Vec<D> s = toPoint<D>(start, "start");
        const Vec<D> g = toPoint<D>(goal, "goal");
        py::gil_scoped_release release;
        const ReadLock lock(planner.field());
        return planner.solve(s, g);
      },
      py::arg("start"), py::arg("goal"),
      R"doc(Plans from start to goal within options.time_budget.

Returns
-------
PlannerResultND
    status: exact_solution when OMPL found an exact path that evaluate_path calls a success;
    approximate_solution for any other path; no_solution when the budget ran out without one;
    invalid_start / invalid_goal for an occupied start / goal.

Raises
------
ValueError
    For a non-finite start / goal or one outside field.bounds.
)doc");
  cls.def(
      "is_valid",
      [](const Planner& planner, ArrayLike points) -> py::object {
        PointsIn<D> in(points, "points", /*allowSingle=*/true);
        py::array_t<bool> out(static_cast<py::ssize_t>(in.rows()));
        {
          py::gil_scoped_release release;
          const ReadLock lock(planner.field());
          bool* o = out.mutable_data();
          for (Eigen::Index i = 0; i < in.rows(); ++i)
            o[i] = planner.isValid(in.view().row(i).transpose());
        }
        if (in.single()) return py::bool_(out.data()[0]);
        return std::move(out);
      },
      py::arg("points"),
      "The validity checker's decision per point: inside the bounds and body occupancy < "
      "valid_threshold. Shape (N,) bool, or a bool for one (D,) point.");
  cls.def(
      "body_occupancy",
      [](const Planner& planner, ArrayLike points) -> py::object {
        PointsIn<D> in(points, "points", /*allowSingle=*/true);
        auto out = newVector(in.rows());
        {
          py::gil_scoped_release release;
          const ReadLock lock(planner.field());
          auto o = mapVector(out);
          for (Eigen::Index i = 0; i < in.rows(); ++i)
            o[i] = planner.bodyOccupancy(in.view().row(i).transpose());
        }
        if (in.single()) return py::float_(out.data()[0]);
        return std::move(out);
      },
      py::arg("points"), "max_k p(x + u_k) over the body points, per point.");
  cls.def_property_readonly("motion_spacing", &Planner::motionSpacing,
                            "The motion-check spacing in use (m).");
  cls.def_property_readonly("kind", &Planner::kind, "The planner kind (PlannerKind).");
  cls.def_property(
      "options", [](const Planner& p) { return Options(p.options()); },
      [](Planner& p, const Options& o) { p.setOptions(o); },
      "The options (a copy); assigning validates and replaces them, e.g. a new seed per "
      "repetition.");

  m.def(
      "coarse_path",
      [](const OccupancyField<D>& field, ArrayLike start, ArrayLike goal,
         const std::optional<Coarse>& options) {
        const Vec<D> s = toPoint<D>(start, "start");
        const Vec<D> g = toPoint<D>(goal, "goal");
        const Coarse o = options.value_or(Coarse{});
        py::gil_scoped_release release;
        const ReadLock lock(field);
        return ompl::coarsePath<D>(field, s, g, o);
      },
      py::arg("field"), py::arg("start"), py::arg("goal"), py::arg("options") = py::none(),
      "The compiled half of sfgmp.coarse_path (python/sfgmp/_keywords.py), which documents "
      "it and also takes the CoarsePathOptions fields by keyword.");

  // SfgmpPlanner's coarse initialisation (SfgmpOptions.init = 'coarse'), added to the class
  // bound in bind_sfgmp_planner.cpp.
  py::object planner = py::type::of<SfgmpPlanner<D>>();
  planner.attr("set_coarse_planner") = py::cpp_function(
      [](SfgmpPlanner<D>& p, const std::optional<Coarse>& options) {
        p.setCoarsePlanner(ompl::coarsePlanner<D>(p.field(), options.value_or(Coarse{})));
      },
      py::name("set_coarse_planner"), py::is_method(planner), py::arg("options") = py::none(),
      "Installs coarse_path (RRT-Connect, simplified; CoarsePathOptionsND) as the coarse planner "
      "of init = 'coarse'.");
}

}  // namespace

void bindOmpl(py::module_& m) {
  py::enum_<ompl::PlannerKind> kind(m, "PlannerKind", "Which OMPL planner.");
  kind.value("rrtstar", ompl::PlannerKind::RrtStar, "RRT* (Karaman & Frazzoli 2010)")
      .value("prmstar", ompl::PlannerKind::PrmStar, "PRM* (Karaman & Frazzoli 2011)")
      .value("rrtconnect", ompl::PlannerKind::RrtConnect, "RRT-Connect (Kuffner & LaValle 2000)");
  enumFromString(kind, [](const std::string& s) { return ompl::plannerKindFromString(s); });
  kind.def("__str__", [](ompl::PlannerKind k) { return ompl::toString(k); });
  bindOmplDim<2>(m);
  bindOmplDim<3>(m);
}

#else

void bindOmpl(py::module_&) {}

#endif

}  // namespace sfgmp::python
