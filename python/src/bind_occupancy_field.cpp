/// \file bind_occupancy_field.cpp
/// \brief Bindings of occupancy_field.hpp: the one interface through which planners (C++ or
/// Python) query any map — Hilbert maps, the distance cost field, ...

#include "bind_common.hpp"
#include "bind_modules.hpp"
#include "map_guard.hpp"

#include "sfgmp/occupancy_field.hpp"

namespace sfgmp::python {

namespace {

template <int D>
void bindField(py::module_& m) {
  using Field = OccupancyField<D>;
  const std::string name = dimName("OccupancyField", D);
  py::class_<Field>(m, name.c_str(), R"doc(A continuous occupancy field p: R^D -> [0, 1] with a spatial gradient.

The interface every planner uses (SfgmpPlanner, RkhsPlanner, the OMPL baselines); HilbertMap and
DistanceCostField implement it. Queries are batched, run on all cores with the GIL released, and
take (N, D) float64 arrays (other dtypes / orders are converted with a copy).
)doc")
      .def(
          "occupancy",
          [](const Field& f, ArrayLike points) -> py::object {
            PointsIn<D> in(points, "points", /*allowSingle=*/true);
            auto p = newVector(in.rows());
            {
              py::gil_scoped_release release;
              const ReadLock lock(f);
              f.occupancyBatch(in.view(), mapVector(p));
            }
            if (in.single()) return py::float_(p.data()[0]);
            return std::move(p);
          },
          py::arg("points"),
          R"doc(Occupancy probability p(x) (or cost, for a cost field) at every point.

Parameters
----------
points : array_like, shape (N, D) or (D,)
    Query points (m); must be finite.

Returns
-------
numpy.ndarray, shape (N,), or float for a single (D,) point

Raises
------
ValueError
    On a wrong shape or a non-finite coordinate.
)doc")
      .def(
          "occupancy_and_gradient",
          [](const Field& f, ArrayLike points) -> py::tuple {
            PointsIn<D> in(points, "points", /*allowSingle=*/true);
            auto p = newVector(in.rows());
            auto g = newMatrix(in.rows(), D);
            {
              py::gil_scoped_release release;
              const ReadLock lock(f);
              f.occupancyBatch(in.view(), mapVector(p), mapPoints<D>(g));
            }
            if (in.single())
              return py::make_tuple(py::float_(p.data()[0]), g.attr("reshape")(D));
            return py::make_tuple(p, g);
          },
          py::arg("points"),
          R"doc(Occupancy and its spatial gradient d p / d x (closed form; Eq. (13) for Hilbert maps).

Parameters
----------
points : array_like, shape (N, D) or (D,)

Returns
-------
occupancy : numpy.ndarray, shape (N,) (float for a single point)
gradient : numpy.ndarray, shape (N, D) ((D,) for a single point)
)doc")
      .def(
          "gradient",
          [](const Field& f, ArrayLike points) -> py::object {
            PointsIn<D> in(points, "points", /*allowSingle=*/true);
            auto p = newVector(in.rows());
            auto g = newMatrix(in.rows(), D);
            {
              py::gil_scoped_release release;
              const ReadLock lock(f);
              f.occupancyBatch(in.view(), mapVector(p), mapPoints<D>(g));
            }
            if (in.single()) return g.attr("reshape")(D);
            return std::move(g);
          },
          py::arg("points"),
          "The spatial gradient d p / d x at every point: shape (N, D), or (D,) for one point.")
      .def_property_readonly("bounds", &Field::bounds,
                             "Region where the field is defined (BoxND, m); outside it a planner "
                             "treats space as unknown.")
      .def_property_readonly("resolution", &Field::resolution,
                             "Smallest length scale on which the field varies (m), e.g. the "
                             "feature spacing; dense path checks sample at most half of it apart.")
      .def_property_readonly_static("dimension", [](py::handle) { return D; },
                                    "The dimension D of the space.");
}

}  // namespace

void bindOccupancyField(py::module_& m) {
  bindField<2>(m);
  bindField<3>(m);
}

}  // namespace sfgmp::python
