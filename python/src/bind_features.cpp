/// \file bind_features.cpp
/// \brief Bindings of features.hpp: FeatureKind, NystromCentres and the three feature maps.

#include "bind_common.hpp"
#include "bind_modules.hpp"

#include "sfgmp/features.hpp"

namespace sfgmp::python {

NystromCentres nystromCentresFromString(const std::string& s) {
  return enumFromName<NystromCentres>(s, "Nystrom centre method");
}

namespace {

template <int D>
py::tuple evaluateOne(const FeatureMap<D>& f, ArrayLike x, bool jacobian) {
  const Vec<D> p = toPoint<D>(x, "x");
  FeatureRow<D> row;
  {
    py::gil_scoped_release release;
    f.evaluate(p, row, jacobian);
  }
  py::array_t<std::int64_t> index(row.size);
  auto values = newVector(row.size);
  for (int k = 0; k < row.size; ++k) {
    index.mutable_data()[k] = row.index[static_cast<std::size_t>(k)];
    values.mutable_data()[k] = row.value[static_cast<std::size_t>(k)];
  }
  if (!jacobian) return py::make_tuple(index, values);
  auto jac = newMatrix(row.size, D);
  auto view = mapPoints<D>(jac);
  for (int k = 0; k < row.size; ++k) view.row(k) = row.jacobian[static_cast<std::size_t>(k)];
  return py::make_tuple(index, values, jac);
}

template <int D>
py::object dense(const FeatureMap<D>& f, ArrayLike points, bool jacobian) {
  PointsIn<D> in(points, "points", /*allowSingle=*/false);
  const Eigen::Index n = in.rows();
  const Eigen::Index m = f.size();
  auto values = newMatrix(n, m);
  py::array_t<double> jac;
  if (jacobian)
    jac = py::array_t<double>({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(m),
                               static_cast<py::ssize_t>(D)});
  {
    py::gil_scoped_release release;
    double* v = values.mutable_data();
    std::fill(v, v + n * m, 0.0);
    double* j = jacobian ? jac.mutable_data() : nullptr;
    if (j) std::fill(j, j + n * m * D, 0.0);
    FeatureRow<D> row;
    for (Eigen::Index i = 0; i < n; ++i) {
      f.evaluate(in.view().row(i).transpose(), row, jacobian);
      for (int k = 0; k < row.size; ++k) {
        const Eigen::Index col = row.index[static_cast<std::size_t>(k)];
        v[i * m + col] = row.value[static_cast<std::size_t>(k)];
        if (j)
          for (int d = 0; d < D; ++d)
            j[(i * m + col) * D + d] = row.jacobian[static_cast<std::size_t>(k)][d];
      }
    }
  }
  if (!jacobian) return std::move(values);
  return py::make_tuple(values, jac);
}

template <int D>
void bindFeatureMaps(py::module_& m) {
  using Base = FeatureMap<D>;
  const std::string baseName = dimName("FeatureMap", D);
  py::class_<Base> base(m, baseName.c_str(), R"doc(A finite feature map phi: R^D -> R^M approximating the RBF kernel
k(x, x') = exp(-gamma ||x - x'||^2) (the paper's Eq. (3)).

The concrete maps are SparseFeatures, RandomFourierFeatures and NystromFeatures; each gives
phi(x) and its Jacobian d phi / d x in closed form.
)doc");
  base.def_property_readonly("kind", &Base::kind, "Which approximation this is (FeatureKind).")
      .def_property_readonly("size", &Base::size, "Number of features M.")
      .def("__len__", &Base::size, "Number of features M.")
      .def_property_readonly("max_active", &Base::maxActive,
                             "Upper bound on the number of non-zero entries of phi(x).")
      .def_property_readonly("gamma", &Base::gamma, "RBF parameter gamma (1/m^2).")
      .def_property_readonly("length_scale", &Base::lengthScale,
                             "Characteristic length (m): the grid spacing for sparse features, "
                             "else 1 / sqrt(2 gamma).")
      .def("evaluate", &evaluateOne<D>, py::arg("x"), py::arg("jacobian") = true,
           R"doc(The non-zero entries of phi(x) at one point.

Parameters
----------
x : array_like, shape (D,)
    The query point (m).
jacobian : bool, default True
    Also return d phi_j / d x for every returned entry.

Returns
-------
index : numpy.ndarray of int64, shape (K,)
    Feature indices j of the non-zero entries.
values : numpy.ndarray, shape (K,)
    phi_j(x).
jacobian : numpy.ndarray, shape (K, D)
    d phi_j / d x (only when `jacobian` is true).
)doc")
      .def("dense", &dense<D>, py::arg("points"), py::arg("jacobian") = false,
           R"doc(phi at every point as a dense matrix (for tests and small problems: N x M doubles).

Parameters
----------
points : array_like, shape (N, D)
jacobian : bool, default False
    Also return the Jacobians.

Returns
-------
values : numpy.ndarray, shape (N, M)
jacobian : numpy.ndarray, shape (N, M, D)
    d phi_j / d x at every point (only when `jacobian` is true; returned as a tuple with values).
)doc")
      .def(
          "query_weights",
          [](const Base& f, ArrayLike w) {
            Eigen::VectorXd weights = toVector(w, "weights", f.size());
            Eigen::VectorXd v;
            {
              py::gil_scoped_release release;
              f.queryWeights(weights, v);
            }
            auto out = newVector(v.size());
            mapVector(out) = v;
            return out;
          },
          py::arg("weights"),
          "Maps trained weights w (M,) to query weights v with dot(v, x) = w^T phi(x) "
          "(identity except for Nystrom features, where v = N^T w).")
      .def(
          "dot",
          [](const Base& f, ArrayLike v, ArrayLike points) {
            Eigen::VectorXd q = toVector(v, "query_weights", f.size());
            PointsIn<D> in(points, "points");
            auto values = newVector(in.rows());
            auto grad = newMatrix(in.rows(), D);
            {
              py::gil_scoped_release release;
              auto val = mapVector(values);
              auto g = mapPoints<D>(grad);
              Vec<D> gi;
              for (Eigen::Index i = 0; i < in.rows(); ++i) {
                val[i] = f.dot(q, in.view().row(i).transpose(), &gi);
                g.row(i) = gi.transpose();
              }
            }
            return py::make_tuple(values, grad);
          },
          py::arg("query_weights"), py::arg("points"),
          R"doc(w^T phi(x) and its gradient at every point, from query weights (see query_weights).

Returns
-------
values : numpy.ndarray, shape (N,)
gradient : numpy.ndarray, shape (N, D)
)doc")
      .def("copy", [](const Base& f) { return f.clone(); }, "A deep copy.")
      .def("__copy__", [](const Base& f) { return f.clone(); })
      .def("__deepcopy__", [](const Base& f, py::handle) { return f.clone(); }, py::arg("memo"));

  using Sparse = SparseFeatures<D>;
  const std::string sparseName = dimName("SparseFeatures", D);
  py::class_<Sparse, Base>(m, sparseName.c_str(), R"doc(RBF features centred on a regular lattice, truncated below `cutoff`, stored in blocks.

phi_j(x) = max(0, exp(-gamma ||x - c_j||^2) - cutoff) / (1 - cutoff), so a query touches only
the features within r_c = sqrt(ln(1 / cutoff) / gamma) of it. Features exist only in the blocks of
block_edge^D nodes allocated so far (where data have been): elsewhere phi(x) = 0.

Parameters
----------
bounds : BoxND or (lo, hi)
    Region whose nodes are allocated (a dense grid over the box; node 0 at its lower corner), m.
spacing : float
    Node spacing (m).
gamma : float
    RBF parameter (1/m^2).
cutoff : float, default 1e-3
    Kernel values below this are zero.
)doc")
      .def(py::init([](const Box<D>& bounds, double spacing, double gamma, double cutoff) {
             return Sparse(bounds, spacing, gamma, cutoff);
           }),
           py::arg("bounds"), py::arg("spacing"), py::arg("gamma"), py::arg("cutoff") = 1e-3)
      .def_static(
          "lattice",
          [](ArrayLike origin, double spacing, double gamma, double cutoff) {
            return Sparse(toPoint<D>(origin, "origin"), spacing, gamma, cutoff);
          },
          py::arg("origin"), py::arg("spacing"), py::arg("gamma"), py::arg("cutoff") = 1e-3,
          "The lattice with node 0 at `origin` and no block allocated yet (see allocate).")
      .def(
          "allocate",
          [](Sparse& f, ArrayLike points) {
            PointsIn<D> in(points, "points", /*allowSingle=*/true);
            PointSet<D> copy = in.copy();
            py::gil_scoped_release release;
            return f.allocate(copy);
          },
          py::arg("points"),
          "Allocates the blocks the supports of `points` (N, D) reach; returns how many were "
          "added. Raises ValueError when the memory budget would be exceeded.")
      .def_property_readonly(
          "blocks",
          [](const Sparse& f) {
            py::array_t<std::int64_t> out({static_cast<py::ssize_t>(f.blocks().size()),
                                           static_cast<py::ssize_t>(D)});
            auto v = out.mutable_unchecked<2>();
            for (std::size_t b = 0; b < f.blocks().size(); ++b)
              for (int i = 0; i < D; ++i)
                v(static_cast<py::ssize_t>(b), i) = f.blocks()[b][i];
            return out;
          },
          "Integer coordinates of the allocated blocks (B, D), in storage order; block b holds "
          "features b * block_edge^D ... (b + 1) * block_edge^D - 1.")
      .def_property_readonly_static(
          "block_edge", [](py::object) { return Sparse::kBlockEdge; }, "Nodes per block and axis.")
      .def_property_readonly("origin", [](const Sparse& f) { return toNumpy<D>(f.origin()); },
                             "Position of lattice node 0 (m).")
      .def_property_readonly("spacing", &Sparse::spacing, "Node spacing (m).")
      .def_property_readonly("cutoff", &Sparse::cutoff,
                             "Relative kernel value below which a feature is zero.")
      .def_property_readonly("radius", &Sparse::radius, "Support radius r_c (m).")
      .def(
          "centre",
          [](const Sparse& f, int j) {
            if (j < 0 || j >= f.size())
              throw py::index_error("feature index " + std::to_string(j) + " out of range [0, " +
                                    std::to_string(f.size()) + ")");
            return toNumpy<D>(f.centre(j));
          },
          py::arg("j"), "Centre of feature j (m).");

  using Fourier = RandomFourierFeatures<D>;
  const std::string fourierName = dimName("RandomFourierFeatures", D);
  py::class_<Fourier, Base>(m, fourierName.c_str(), R"doc(Random Fourier features phi_j(x) = sqrt(2 / M) cos(omega_j^T x + b_j) (Rahimi & Recht 2008).

omega_j ~ N(0, 2 gamma I), b_j ~ U[0, 2 pi).

Parameters
----------
components : int
    Number of features M.
gamma : float
    RBF parameter (1/m^2).
seed : int, default 0
    Seeds the frequencies and phases (same seed, same features).
)doc")
      .def(py::init([](int components, double gamma, std::uint64_t seed) {
             return Fourier(components, gamma, seed);
           }),
           py::arg("components"), py::arg("gamma"), py::arg("seed") = 0)
      .def_static(
          "from_arrays",
          [](ArrayLike omega, ArrayLike phase, double gamma) {
            PointsIn<D> o(omega, "omega", false, /*allowEmpty=*/false);
            return Fourier(o.copy(), toVector(phase, "phase", o.rows()), gamma);
          },
          py::arg("omega"), py::arg("phase"), py::arg("gamma"),
          "Features with given frequencies omega (M, D) and phases (M,).")
      .def_property_readonly("omega", [](const Fourier& f) { return toNumpy<D>(f.omega()); },
                             "Frequencies omega (M, D), 1/m.")
      .def_property_readonly(
          "phase",
          [](const Fourier& f) {
            auto out = newVector(f.phase().size());
            mapVector(out) = f.phase();
            return out;
          },
          "Phases b (M,), rad.");

  using Nystrom = NystromFeatures<D>;
  const std::string nystromName = dimName("NystromFeatures", D);
  py::class_<Nystrom, Base>(m, nystromName.c_str(), R"doc(Nystrom features phi(x) = K_mm^{-1/2} k_m(x) on M inducing points (Williams & Seeger 2001).

Parameters
----------
centres : array_like, shape (M, D)
    Inducing points (m); see choose_centres.
gamma : float
    RBF parameter (1/m^2).
)doc")
      .def(py::init([](ArrayLike centres, double gamma) {
             PointsIn<D> c(centres, "centres", false, /*allowEmpty=*/false);
             PointSet<D> copy = c.copy();
             py::gil_scoped_release release;
             return Nystrom(copy, gamma);
           }),
           py::arg("centres"), py::arg("gamma"))
      .def_static(
          "choose_centres",
          [](ArrayLike points, int components, EnumName methodName, std::uint64_t seed,
             int maxSamples, double gamma, ArrayLike labels) {
            const NystromCentres method = toEnum<NystromCentres>(methodName, &nystromCentresFromString);
            PointsIn<D> in(points, "points", false, /*allowEmpty=*/false);
            PointSet<D> copy = in.copy();
            Eigen::VectorXi y;
            if (!labels.is_none()) y = toLabels(labels, "labels", copy.rows());
            PointSet<D> out;
            {
              py::gil_scoped_release release;
              out = Nystrom::chooseCentres(copy, y, components, method, seed, maxSamples, gamma);
            }
            return toNumpy<D>(out);
          },
          py::arg("points"), py::arg("components"), py::arg("method") = NystromCentres::KMeans,
          py::arg("seed") = 0, py::arg("max_samples") = 0, py::arg("gamma") = 0.0,
          py::arg("labels") = py::none(),
          R"doc(Picks M inducing points from data.

Parameters
----------
points : array_like, shape (N, D)
components : int
    M.
method : NystromCentres or str, default "kmeans"
    k-means (Lloyd, k-means++ seeding, on at most `max_samples` points drawn with `seed`), a
    regular grid over the data's bounding box ("grid"), M data points drawn uniformly
    ("random"), "greedy": on at most `max_samples` points drawn with `seed`, the points that
    one by one most reduce the Nystrom approximation error of the kernel matrix over them
    (Smola & Schoelkopf 2000; needs `gamma`), or "supervised": on at most `max_samples`
    labelled points drawn with `seed`, the points whose kernel, added one at a time to a
    logistic fit of the labels, lowers its loss the most (import vector selection, Zhu &
    Hastie 2005; needs `gamma` and `labels`). The Nystrom maps' default.
seed : int, default 0
max_samples : int, default 0
    0: the method's default (20000 for k-means, 2000 for greedy, 60000 for supervised).
gamma : float, default 0
    The kernel's RBF parameter (1/m^2); required by "greedy" and "supervised".
labels : array_like, shape (N,), optional
    1 occupied, 0 (or -1) free; required by "supervised", ignored by the others.

Returns
-------
numpy.ndarray, shape (M, D)
)doc")
      .def_property_readonly("centres", [](const Nystrom& f) { return toNumpy<D>(f.centres()); },
                             "Inducing points (M, D), m.")
      .def_property_readonly(
          "normalisation", [](const Nystrom& f) { return Eigen::MatrixXd(f.normalisation()); },
          "The normalisation N = K_mm^{-1/2} (M, M).");
}

}  // namespace

void bindFeatures(py::module_& m) {
  py::enum_<FeatureKind> kind(m, "FeatureKind", "Which kernel approximation a feature map is.");
  kind.value("sparse", FeatureKind::Sparse, "RBF features on a grid, cut off (SparseFeatures)")
      .value("fourier", FeatureKind::Fourier, "random Fourier features")
      .value("nystrom", FeatureKind::Nystrom, "Nystrom features");
  enumFromString(kind, [](const std::string& s) { return featureKindFromString(s); });

  py::enum_<NystromCentres> centres(m, "NystromCentres", "How Nystrom inducing points are chosen.");
  centres.value("kmeans", NystromCentres::KMeans, "k-means (k-means++ seeding)")
      .value("grid", NystromCentres::Grid, "a regular grid over the data's bounding box")
      .value("random", NystromCentres::Random, "a uniform sample of the data points")
      .value("greedy", NystromCentres::Greedy,
             "data points that most reduce the Nystrom error, one by one (Smola & Schoelkopf)")
      .value("supervised", NystromCentres::Supervised,
             "data points whose kernel most lowers a logistic fit's loss, one by one (import "
             "vectors, Zhu & Hastie); needs the labels");
  enumFromString(centres, &nystromCentresFromString);

  bindFeatureMaps<2>(m);
  bindFeatureMaps<3>(m);
}

}  // namespace sfgmp::python
