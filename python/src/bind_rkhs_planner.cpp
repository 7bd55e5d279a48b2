/// \file bind_rkhs_planner.cpp
/// \brief Bindings of rkhs_planner.hpp: the RKHS functional-gradient baseline of Marinho et al.
/// (RSS 2016), RkhsOptions2D / 3D, RkhsResult2D / 3D, RkhsPlanner2D / 3D.

#include "bind_common.hpp"
#include "bind_options.hpp"
#include "bind_modules.hpp"
#include "map_guard.hpp"

#include "sfgmp/rkhs_planner.hpp"

namespace sfgmp::python {

namespace {

template <int D>
void bindPlanner(py::module_& m) {
  using Options = RkhsOptions<D>;
  using Result = RkhsResult<D>;
  using Planner = RkhsPlanner<D>;

  bindOptions<Options>(m, dimName("RkhsOptions", D),
                        R"doc(Options of RkhsPlanner (Marinho et al. 2016).

Path xi(t) = start + t (goal - start) + sum_i K0(t, t_i) a_i on N support times t_i = i / (N + 1)
fixed a priori (K0 vanishes at t = 0, 1, so the ends are held exactly); objective
U_obs + lambda / 2 ||xi - line||_H^2. `lambda` is a Python keyword, so the field is `lambda_`.)doc");

  py::class_<Result, PlannerResult<D>>(m, dimName("RkhsResult", D).c_str(),
                                       "Result of RkhsPlanner.solve: the common PlannerResult plus "
                                       "the RKHS coefficients.")
      .def_property_readonly(
          "support_times",
          [](const Result& r) {
            auto out = newVector(r.supportTimes.size());
            mapVector(out) = r.supportTimes;
            return out;
          },
          "Support times t_i (N,).")
      .def_property_readonly("coefficients", [](const Result& r) { return toNumpy<D>(r.coefficients); },
                             "Coefficients a_i (N, D).")
      .def_readwrite("converged", &Result::converged, "The tolerance test was met.");

  const std::string name = dimName("RkhsPlanner", D);
  py::class_<Planner> cls(m, name.c_str());
  cls.attr("__doc__") = R"doc(Functional gradient descent in an RKHS with a fixed support (Marinho et al., RSS 2016): the
baseline of the paper's §IV-A. Deterministic (no random choices).

Parameters
----------
field : OccupancyFieldND
    The map (kept alive by the planner).
options : RkhsOptionsND, optional
)doc";
  cls.def(py::init([](const OccupancyField<D>& field, const std::optional<Options>& options) {
            return std::make_unique<Planner>(field, options.value_or(Options{}));
          }),
          py::arg("field"), py::arg("options") = py::none(), py::keep_alive<1, 2>());
  cls.def(
      "solve",
      [](Planner& planner, ArrayLike start, ArrayLike goal, Callback callback) {
        const Vec<D> s = toPoint<D>(start, "start");
        const Vec<D> g = toPoint<D>(goal, "goal");
        const ScopedPlannerCallback<Planner, PointSet<D>> scoped(
            planner, callback, "callback (record, path) -> None");
        py::gil_scoped_release release;
        const ReadLock lock(planner.field());
        return planner.solve(s, g);
      },
      py::arg("start"), py::arg("goal"), py::arg("callback") = py::none(),
      R"doc(Plans from start to goal.

Parameters
----------
start, goal : array_like, shape (D,)
callback : callable, optional
    Called after every iteration as callback(record: IterationRecord, path: ndarray (M, D)),
    the path sampled on the convergence grid.

Returns
-------
RkhsResultND

Raises
------
ValueError
    When start or goal is not finite, has the wrong shape, or lies outside field.bounds.
)doc");
  cls.def_property_readonly("options", [](const Planner& p) { return Options(p.options()); },
                            "The options (validated at construction; a copy).");
}

}  // namespace

void bindRkhsPlanner(py::module_& m) {
  bindPlanner<2>(m);
  bindPlanner<3>(m);
}

}  // namespace sfgmp::python
