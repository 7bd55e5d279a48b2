/// \file bind_cost_field.cpp
/// \brief Bindings of cost_field.hpp: the distance-based cost field of the paper's Eq. (19).

#include "bind_common.hpp"
#include "bind_options.hpp"
#include "bind_modules.hpp"

#include "sfgmp/cost_field.hpp"

#include <cmath>

namespace sfgmp::python {

namespace {

template <int D>
void bindField(py::module_& m) {
  using Field = DistanceCostField<D>;
  const std::string name = dimName("DistanceCostField", D);
  py::class_<Field, OccupancyField<D>> cls(m, name.c_str());
  cls.attr("__doc__") = R"doc(The precomputed distance-based cost field of Eq. (19) (after CHOMP) for a world with known geometry.

c = -d + epsilon / 2 for d < 0, (d - epsilon)^2 / (2 epsilon) for 0 <= d <= epsilon, 0 beyond,
with d the world's signed distance. An OccupancyField (occupancy, occupancy_and_gradient, bounds,
resolution); its values are a cost, not a probability (they exceed 1 deep inside obstacles).

Parameters
----------
world : WorldND
    The world (copied).
options : CostFieldOptions, optional
)doc";
  cls.def(py::init([](const World<D>& world, const std::optional<CostFieldOptions>& options) {
            return Field(world, options.value_or(CostFieldOptions{}));
          }),
          py::arg("world"), py::arg("options") = py::none());
  cls.def_property_readonly("world", [](const Field& f) { return World<D>(f.world()); },
                            "The world (a copy).");
  cls.def_property_readonly("options", [](const Field& f) { return CostFieldOptions(f.options()); },
                            "The options (a copy).");
}

}  // namespace

void bindCostField(py::module_& m) {
  bindOptions<CostFieldOptions>(m, "CostFieldOptions",
                        "Options of DistanceCostField.");

  bindField<2>(m);
  bindField<3>(m);

  m.def(
      "distance_cost",
      [](ArrayLike d, double epsilon) {
        if (!(epsilon > 0) || !std::isfinite(epsilon))
          throw py::value_error("epsilon must be positive and finite, got " +
                                py::cast<std::string>(py::repr(py::float_(epsilon))));
        Eigen::VectorXd dist = toVector(d, "d");
        auto c = newVector(dist.size());
        auto dc = newVector(dist.size());
        for (Eigen::Index i = 0; i < dist.size(); ++i)
          c.mutable_data()[i] = DistanceCostField<2>::cost(dist[i], epsilon, dc.mutable_data() + i);
        return py::make_tuple(c, dc);
      },
      py::arg("d"), py::arg("epsilon"),
      "Eq. (19): the cost c(d) of signed distances d (N,) and its derivative dc/dd: ((N,), (N,)).");
}

}  // namespace sfgmp::python
