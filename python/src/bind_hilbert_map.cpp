/// \file bind_hilbert_map.cpp
/// \brief Bindings of hilbert_map.hpp: HilbertMapOptions and HilbertMap2D / HilbertMap3D.

#include "bind_common.hpp"
#include "bind_options.hpp"
#include "bind_modules.hpp"
#include "map_guard.hpp"

#include "sfgmp/hilbert_map.hpp"

#include <algorithm>

namespace sfgmp::python {

namespace {

// The points of an (N, D) array or a dataset, with their labels when given (a dataset carries
// its own): the input of the calls that build a map's features before training.
template <int D>
std::pair<PointSet<D>, Eigen::VectorXi> pointsWithLabels(py::handle points, py::handle labels,
                                                          const char* name) {
  if (labels.is_none() && !py::isinstance<LabelledPoints<D>>(points)) {
    PointsIn<D> in(points, name, false, /*allowEmpty=*/false);
    return {in.copy(), Eigen::VectorXi()};
  }
  LabelledPoints<D> data = toDataset<D>(points, labels, py::none());
  if (data.size() == 0) throw py::value_error(std::string(name) + ": no points");
  return {std::move(data.points), std::move(data.labels)};
}

template <int D>
py::object logits(const GuardedHilbertMap<D>& map, ArrayLike points) {
  PointsIn<D> in(points, "points", /*allowSingle=*/true);
  auto z = newVector(in.rows());
  {
    py::gil_scoped_release release;
    const ReadLock lock(map);
    auto out = mapVector(z);
    const Eigen::Index n = in.rows();
    const auto view = in.view();
#pragma omp parallel for schedule(static) if (n > 256)
    for (Eigen::Index i = 0; i < n; ++i) out[i] = map.logit(view.row(i).transpose());
  }
  if (in.single()) return py::float_(z.data()[0]);
  return std::move(z);
}

template <int D>
void bindMap(py::module_& m) {
  using Base = HilbertMap<D>;
  using Map = GuardedHilbertMap<D>;  // the map and its lock (map_guard.hpp)
  const std::string name = dimName("HilbertMap", D);
  const std::string fieldName = dimName("OccupancyField", D);
  const std::string doc = R"doc(A continuous occupancy map p(x) = sigma(w^T phi(x)) (Eq. (2); Ramos & Ott, RSS 2015).

Logistic regression on approximate RBF-kernel features, trained by SGD (see HilbertMapOptions).
An OccupancyField)doc" + std::to_string(D) + R"doc(D: occupancy(points), occupancy_and_gradient(points),
bounds and resolution are inherited from it.

A scikit-learn estimator (a binary classifier, 1 = occupied): HilbertMap)doc" +
                          std::to_string(D) + R"doc(D(**params) takes the
fields of HilbertMapOptions as keyword parameters and is not fitted; fit(X, y) trains it in
place and returns it; partial_fit(X, y) streams batches (the first one decides the bounds);
predict_proba(X) is (N, 2) [P(free), P(occupied)], predict(X) the labels, decision_function(X)
the logit w^T phi(x), score(X, y) the accuracy; get_params / set_params make sklearn's clone,
cross_val_score, GridSearchCV and Pipeline work. Using a map before it is fitted raises
sfgmp.NotFittedError.

fit_new(points, labels, options) builds a new fitted map in one call; on_features(features,
bounds, options) an untrained one (p = 0.5 everywhere) on given features.

Parameters
----------
**params
    Any HilbertMapOptions field by keyword (features, gamma, spacing, ..., seed).

Examples
--------
>>> import numpy as np, sfgmp
>>> m = sfgmp.HilbertMap)doc" + std::to_string(D) + R"doc(D(gamma=60.0).fit(points, labels)
>>> p = m.predict_proba(points)[:, 1]
)doc";
  // The C++ map type, so that bindings taking a HilbertMap accept the Python objects; every
  // method lives on the guarded class below.
  py::class_<Base, OccupancyField<D>>(m, ("_" + name + "Base").c_str());
  py::class_<Map, Base> cls(m, name.c_str(), py::dynamic_attr());  // __dict__: the params
  cls.attr("__doc__") = doc;
  // The C++ half of HilbertMapND(**params) (python/sfgmp/_estimator.py passes the options).
  cls.def(py::init([](const std::optional<HilbertMapOptions>& options) {
            const HilbertMapOptions o = options.value_or(HilbertMapOptions{});
            o.validate();
            return Map::unfitted(o);
          }),
          py::arg("options") = py::none());
  cls.def_static(
      "on_features",
      [](const FeatureMap<D>& features, const Box<D>& bounds,
         const std::optional<HilbertMapOptions>& options) {
        return Map(features.clone(), options.value_or(HilbertMapOptions{}), bounds);
      },
      py::arg("features"), py::arg("bounds"), py::arg("options") = py::none(),
      R"doc(A new untrained map (w = 0, p = 0.5 everywhere) on the given features (copied), defined
over `bounds` (BoxND or (lo, hi), m); train it with partial_fit or train.)doc");
  cls.def_static(
      "fit_new",
      [](ArrayLike points, ArrayLike labels, const std::optional<HilbertMapOptions>& options,
         ArrayLike scan) {
        LabelledPoints<D> data = toDataset<D>(points, labels, scan);
        const HilbertMapOptions o =
            options.value_or(HilbertMapOptions::defaultsFor(FeatureKind::Sparse, data.resolution));
        py::gil_scoped_release release;
        return Map(Base::fit(data, o));
      },
      py::arg("points"), py::arg("labels") = py::none(), py::arg("options") = py::none(),
      py::arg("scan") = py::none(),
      R"doc(Builds a new map: features for the data, then options.epochs epochs of SGD.

The same as HilbertMapND(**options fields).fit(points, labels): the map's bounds are the
data's bounding box grown by options.margin; sparse features cover them, Nystrom centres are
picked from the points. Deterministic for a given options.seed.

Parameters
----------
points : array_like, shape (N, D), or DatasetND
    Training positions (m), or a dataset (then labels and scan stay None).
labels : array_like, shape (N,)
    1 = occupied, 0 or -1 = free.
options : HilbertMapOptions, optional
    Default: HilbertMapOptions.defaults_for("sparse", the dataset's resolution).
scan : array_like of int, shape (N,), optional
    Scan id of each point (kept for bookkeeping; training does not use it).

Returns
-------
HilbertMapND

Raises
------
ValueError
    On wrong shapes, non-finite coordinates, labels other than 1 / 0 / -1, no points, or
    options out of range (the message names the option).
)doc");
  cls.def(
      "_fit",
      [](Map& map, const HilbertMapOptions& options, ArrayLike points, ArrayLike labels,
         ArrayLike scan) {
        LabelledPoints<D> data = toDataset<D>(points, labels, scan);
        py::gil_scoped_release release;
        Base fitted = Base::fit(data, options);  // trained outside the lock: readers go on
        const WriteLock lock(map);
        map.replace(std::move(fitted));
      },
      py::arg("options"), py::arg("points"), py::arg("labels") = py::none(),
      py::arg("scan") = py::none(),
      "fit() in place with these options (the estimator's fit builds them from its params).");
  cls.def(
      "_start",
      [](Map& map, const HilbertMapOptions& options, ArrayLike points, ArrayLike labels) {
        auto [copy, y] = pointsWithLabels<D>(points, labels, "X");
        py::gil_scoped_release release;
        Base fresh = Base::untrainedFor(copy, options, y);
        const WriteLock lock(map);
        map.replace(std::move(fresh));
      },
      py::arg("options"), py::arg("points"), py::arg("labels") = py::none(),
      "Becomes an untrained map whose features and bounds suit data spread like `points` "
      "(the first partial_fit of an unfitted estimator; supervised Nystrom centres also need "
      "the batch's `labels`).");
  cls.def_property_readonly(
      "fitted", [](const Map& map) { return map.fitted(); },
      "False for an estimator made by HilbertMapND(**params) until fit / partial_fit.");
  cls.def_static(
      "make_features",
      [](ArrayLike points, const std::optional<HilbertMapOptions>& options, ArrayLike labels) {
        auto [copy, y] = pointsWithLabels<D>(points, labels, "points");
        const HilbertMapOptions o = options.value_or(HilbertMapOptions{});
        py::gil_scoped_release release;
        return Base::makeFeatures(copy, o, y);
      },
      py::arg("points"), py::arg("options") = py::none(), py::arg("labels") = py::none(),
      "The features `options` describe for data spread like `points` (the sparse grid covers "
      "their bounding box plus options.margin; Nystrom centres come from them, and supervised "
      "centres from their `labels` too).");
  cls.def(
      "train",
      [](Map& map, ArrayLike points, ArrayLike labels, int epochs, ArrayLike scan) {
        LabelledPoints<D> data = toDataset<D>(points, labels, scan);
        py::gil_scoped_release release;
        const WriteLock lock(map);
        map.train(data, epochs);
      },
      py::arg("points"), py::arg("labels") = py::none(), py::arg("epochs") = 1,
      py::arg("scan") = py::none(),
      "Runs `epochs` shuffled SGD passes over the data, continuing the step-size schedule. "
      "`points` may be a DatasetND.");
  cls.def(
      "_partial_fit",
      [](Map& map, ArrayLike points, ArrayLike labels, ArrayLike scan) {
        LabelledPoints<D> data = toDataset<D>(points, labels, scan);
        py::gil_scoped_release release;
        const WriteLock lock(map);
        map.partialFit(data);
      },
      py::arg("points"), py::arg("labels") = py::none(), py::arg("scan") = py::none(),
      R"doc(One streaming SGD pass over new observations (e.g. one scan), in a seeded random order.

Parameters
----------
points : array_like, shape (N, D), or DatasetND
labels : array_like, shape (N,)
    1 = occupied, 0 or -1 = free.
scan : array_like of int, shape (N,), optional
)doc");
  cls.def(
      "objective",
      [](const Map& map, ArrayLike points, ArrayLike labels) {
        LabelledPoints<D> data = toDataset<D>(points, labels, py::none());
        py::gil_scoped_release release;
        const ReadLock lock(map);
        return map.objective(data);
      },
      py::arg("points"), py::arg("labels") = py::none(),
      "The regularised training objective averaged over the data (log-loss + L2 / 2 ||w||^2 + "
      "L1 ||w||_1).");
  cls.def("logit", &logits<D>, py::arg("points"),
          "z = w^T phi(x) at every point: shape (N,), or a float for one (D,) point.");
  cls.def_property(
      "weights",
      [](const Map& map) {
        auto out = newVector(map.weights().size());  // the size never changes after construction
        {
          py::gil_scoped_release release;
          const ReadLock lock(map);
          mapVector(out) = map.weights();
        }
        return out;
      },
      [](Map& map, ArrayLike w) {
        const Eigen::VectorXd weights = toVector(w, "weights", map.features().size());
        py::gil_scoped_release release;
        const WriteLock lock(map);
        map.setWeights(weights);
      },
      "Trained weights w (M,) (a copy); assigning replaces them (size M, finite).");
  cls.def_property_readonly(
      "features",
      [](const Map& map) -> const FeatureMap<D>& {
        map.requireFitted();
        return map.features();
      },
      py::return_value_policy::reference_internal, "The feature map (FeatureMapND).");
  cls.def_property_readonly("options", [](const Map& map) { return HilbertMapOptions(map.options()); },
                            "The options the map was built with (a copy).");
  cls.def_property(
      "steps",
      [](const Map& map) {
        py::gil_scoped_release release;
        const ReadLock lock(map);
        return map.steps();
      },
      [](Map& map, std::int64_t steps) {
        py::gil_scoped_release release;
        const WriteLock lock(map);
        map.setSteps(steps);
      },
      "SGD steps taken so far (drives the step-size schedule).");
  const auto copy = [](const Map& map) {
    py::gil_scoped_release release;
    if (!map.fitted()) return Map(map);  // only options to copy (fitted_ never goes back)
    const ReadLock lock(map);
    return Map(map);
  };
  cls.def("copy", copy, "A deep copy.");
  cls.def("__copy__", copy);
  cls.def("__deepcopy__", [copy](const Map& map, py::handle) { return copy(map); },
          py::arg("memo"));
  cls.def("_summary", [name](const Map& map) {
    map.requireFitted();
    std::int64_t steps = 0;
    {
      py::gil_scoped_release release;
      const ReadLock lock(map);
      steps = map.steps();
    }
    const Box<D> b = map.bounds();
    auto list = [](const Vec<D>& v) {
      return py::cast<std::string>(py::repr(toNumpy<D>(v).attr("tolist")()));
    };
    return name + "(features=" + toString(map.features().kind()) +
           ", size=" + std::to_string(map.features().size()) + ", bounds=(" + list(b.lo) + ", " +
           list(b.hi) + "), resolution=" +
           py::cast<std::string>(py::repr(py::float_(map.resolution()))) +
           ", steps=" + std::to_string(steps) + ")";
  });
}

}  // namespace

void bindHilbertMap(py::module_& m) {
  // scikit-learn's NotFittedError is a ValueError and an AttributeError; so is ours (sklearn is
  // not a dependency of the package).
  static PyObject* notFitted = nullptr;  // owned by the module (never freed)
  notFitted = PyErr_NewExceptionWithDoc(
      "sfgmp._core.NotFittedError",
      "A map made as an estimator (HilbertMap2D(**params)) was used before fit / partial_fit. "
      "A subclass of ValueError and AttributeError, as scikit-learn's NotFittedError.",
      py::make_tuple(py::handle(PyExc_ValueError), py::handle(PyExc_AttributeError)).ptr(),
      nullptr);
  if (!notFitted) throw py::error_already_set();
  m.add_object("NotFittedError", py::handle(notFitted));
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const NotFitted& e) {
      PyErr_SetString(notFitted, e.what());
    }
  });

  bindOptions<HilbertMapOptions>(m, "HilbertMapOptions",
                        R"doc(Everything that defines how a Hilbert map is built and trained.

Objective per observation (y in {0, 1}, z = w^T phi(x)):
l(w) = log(1 + exp(z)) - y z + l2 / 2 ||w||^2 + l1 ||w||_1, minimised by SGD in a seeded random
order, step size eta_t = learning_rate / (1 + t / decay_steps)^decay_power.)doc", "Raises ValueError naming the first option out of range.")
      .def_static(
          "defaults_for",
          [](EnumName features, double dataResolution) {
            return HilbertMapOptions::defaultsFor(
                toEnum<FeatureKind>(features, &featureKindFromString), dataResolution);
          },
          py::arg("features") = FeatureKind::Sparse, py::arg("data_resolution") = 0.0,
          R"doc(The defaults for a feature kind and data sampled on a grid of `data_resolution` m.

Sparse features are never finer than the data: spacing = max(0.1, data_resolution) and
gamma = 0.6 / spacing^2 (60 at 0.1 m). Fourier and Nystrom features use gamma = 2 and 1000 / 300
components. Raises ValueError for a negative resolution.
)doc")
      .def_static(
          "with_given",
          [](const HilbertMapOptions& values, const std::vector<std::string>& given,
             double dataResolution) {
            // Python names the fields in snake_case, the table in camelCase: either is accepted.
            const std::vector<std::string> known = fieldPaths<HilbertMapOptions>();
            std::vector<std::string> paths;
            for (const std::string& name : given) {
              auto it = std::find_if(known.begin(), known.end(), [&](const std::string& p) {
                return p == name || snakeCase(p) == name;
              });
              if (it == known.end())
                throw py::value_error("HilbertMapOptions has no field '" + name + "'");
              paths.push_back(*it);
            }
            return HilbertMapOptions::withGiven(values, paths, dataResolution);
          },
          py::arg("values"), py::arg("given"), py::arg("data_resolution") = 0.0,
          R"doc(The options of a fit that sets only the fields named in `given` to their values in
`values`: defaults_for(values.features, data_resolution) with those fields copied; a sparse
spacing given without gamma takes the gamma the defaults pair with it. The rule of `sfgmp fit`
and of fit_map(points, labels, **fields). Raises ValueError naming an unknown field.
)doc");

  bindMap<2>(m);
  bindMap<3>(m);
}

}  // namespace sfgmp::python
