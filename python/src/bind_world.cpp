/// \file bind_world.cpp
/// \brief Bindings of world.hpp: simulated worlds with known geometry (discs / balls and boxes),
/// the seeded random world generator and the §IV-A training data.

#include "bind_common.hpp"
#include "bind_options.hpp"
#include "bind_modules.hpp"

#include "sfgmp/world.hpp"

namespace sfgmp::python {

namespace {

template <int D>
void bindWorldTypes(py::module_& m) {
  using W = World<D>;
  OptionsBinder<Disc<D>>(m, dimName("Disc", D),
                         D == 2 ? "A disc obstacle." : "A ball obstacle.")
      .template vecField<D>("centre", &Disc<D>::centre, "centre (D,), m")
      .field("radius", &Disc<D>::radius, "radius (m)")
      .finish();
  OptionsBinder<AlignedBox<D>>(m, dimName("AlignedBox", D), "An axis-aligned box obstacle.")
      .template vecField<D>("centre", &AlignedBox<D>::centre, "centre (D,), m")
      .template vecField<D>("half_size", &AlignedBox<D>::halfSize, "half edge lengths (D,), m")
      .finish();

  OptionsBinder<W>(m, dimName("World", D),
                   R"doc(A world: a bounded region, obstacles (discs / balls and axis-aligned boxes), a start and a goal.

`discs` and `boxes` are lists of copies: assign a new list to change them (appending to the
returned list does not change the world).)doc")
      .field("bounds", &W::bounds, "the region (BoxND, m)")
      .field("discs", &W::discs, "disc / ball obstacles (list of DiscND)")
      .field("boxes", &W::boxes, "box obstacles (list of AlignedBoxND)")
      .template vecField<D>("start", &W::start, "planning start (D,), m")
      .template vecField<D>("goal", &W::goal, "planning goal (D,), m")
      .finish()
      .def(
          "signed_distance",
          [](const W& w, ArrayLike points) -> py::object {
            PointsIn<D> in(points, "points", /*allowSingle=*/true);
            auto out = newVector(in.rows());
            {
              py::gil_scoped_release release;
              auto o = mapVector(out);
              for (Eigen::Index i = 0; i < in.rows(); ++i)
                o[i] = w.signedDistance(Vec<D>(in.view().row(i).transpose()));
            }
            if (in.single()) return py::float_(out.data()[0]);
            return std::move(out);
          },
          py::arg("points"),
          "Signed distance to the nearest obstacle boundary (m; negative inside; inf without "
          "obstacles): shape (N,), or a float for one (D,) point.")
      .def(
          "signed_distance_and_gradient",
          [](const W& w, ArrayLike points) -> py::tuple {
            PointsIn<D> in(points, "points", /*allowSingle=*/true);
            auto out = newVector(in.rows());
            auto grad = newMatrix(in.rows(), D);
            {
              py::gil_scoped_release release;
              auto o = mapVector(out);
              auto g = mapPoints<D>(grad);
              Vec<D> gi;
              for (Eigen::Index i = 0; i < in.rows(); ++i) {
                o[i] = w.signedDistance(Vec<D>(in.view().row(i).transpose()), gi);
                g.row(i) = gi.transpose();
              }
            }
            if (in.single()) return py::make_tuple(py::float_(out.data()[0]), grad.attr("reshape")(D));
            return py::make_tuple(out, grad);
          },
          py::arg("points"),
          "Signed distance and its gradient (unit length almost everywhere): ((N,), (N, D)).")
      .def_property_readonly("obstacles", &W::obstacles, "Number of obstacles.");

  using O = WorldOptions<D>;
  bindOptions<O>(m, dimName("WorldOptions", D),
                        "How random_world places obstacles.");
}

}  // namespace

void bindWorld(py::module_& m) {
  bindWorldTypes<2>(m);
  bindWorldTypes<3>(m);

  bindOptions<WorldSamplingOptions>(m, "WorldSamplingOptions",
                        "How Hilbert-map training data is drawn from a world "
                                      "(§IV-A).");

  const char* randomDoc =
      "The compiled half of sfgmp.random_world (python/sfgmp/_keywords.py), which documents it "
      "and also takes the WorldOptions fields by keyword.";
  m.def(
      "random_world",
      [](const WorldOptions<2>& o) {
        py::gil_scoped_release release;
        return randomWorld<2>(o);
      },
      py::arg("options"), randomDoc);
  m.def(
      "random_world",
      [](const WorldOptions<3>& o) {
        py::gil_scoped_release release;
        return randomWorld<3>(o);
      },
      py::arg("options"), "The same for 3D worlds.");

  const char* sampleDoc =
      "The compiled half of sfgmp.sample_training_data (python/sfgmp/_keywords.py), which "
      "documents it and also takes the WorldSamplingOptions fields by keyword.";
  m.def(
      "sample_training_data",
      [](const World<2>& w, const std::optional<WorldSamplingOptions>& o) {
        py::gil_scoped_release release;
        return sampleTrainingData<2>(w, o.value_or(WorldSamplingOptions{}));
      },
      py::arg("world"), py::arg("options") = py::none(), sampleDoc);
  m.def(
      "sample_training_data",
      [](const World<3>& w, const std::optional<WorldSamplingOptions>& o) {
        py::gil_scoped_release release;
        return sampleTrainingData<3>(w, o.value_or(WorldSamplingOptions{}));
      },
      py::arg("world"), py::arg("options") = py::none(), "The same for 3D worlds.");
}

}  // namespace sfgmp::python
