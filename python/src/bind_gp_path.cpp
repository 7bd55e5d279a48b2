/// \file bind_gp_path.cpp
/// \brief Bindings of gp_path.hpp: KernelType, PathKernel, GPPathOptions2D / 3D and
/// GPPath2D / 3D (the paper's §III-C-2 and Algorithm 1's recursion).

#include "bind_common.hpp"
#include "bind_options.hpp"
#include "bind_modules.hpp"

#include "sfgmp/gp_path.hpp"

namespace sfgmp::python {

namespace {

// Path times: a scalar (returned as single) or a 1-D array.
struct Times {
  Eigen::VectorXd t;
  bool scalar = false;
};

Times toTimes(py::handle obj) {
  Times out;
  DoubleArray a = toDoubleArray(obj, "t");
  if (a.ndim() == 0) {
    out.scalar = true;
    out.t = Eigen::VectorXd::Constant(1, a.data()[0]);
  } else if (a.ndim() == 1) {
    out.t = Eigen::Map<const Eigen::VectorXd>(a.data(), a.shape(0));
  } else {
    throw py::value_error("t must be a number or have shape (N,), got shape " + shapeString(a));
  }
  for (Eigen::Index i = 0; i < out.t.size(); ++i)
    if (!(out.t[i] >= 0.0 && out.t[i] <= 1.0))
      throw py::value_error("t[" + std::to_string(i) + "] = " +
                            py::cast<std::string>(py::repr(py::float_(out.t[i]))) +
                            " lies outside [0, 1]");
  return out;
}

template <int D>
py::object rowsOrPoint(py::array_t<double> a, bool scalar) {
  if (scalar) return a.attr("reshape")(D);
  return std::move(a);
}

template <int D>
std::vector<PathObservation<D>> toObservations(ArrayLike t, ArrayLike values, ArrayLike noise,
                                               py::handle derivative) {
  Eigen::VectorXd times = toVector(t, "t");
  const Eigen::Index k = times.size();
  PointsIn<D> v(values, "values", /*allowSingle=*/k == 1);
  if (v.rows() != k)
    throw py::value_error("values must have shape (" + std::to_string(k) + ", " +
                          std::to_string(D) + ") to match t, got " + std::to_string(v.rows()) +
                          " rows");
  Eigen::VectorXd n;
  DoubleArray na = toDoubleArray(noise, "noise");
  if (na.ndim() == 0)
    n = Eigen::VectorXd::Constant(k, na.data()[0]);
  else
    n = toVector(noise, "noise", k);
  std::vector<bool> deriv(static_cast<std::size_t>(k), false);
  if (py::isinstance<py::bool_>(derivative)) {
    std::fill(deriv.begin(), deriv.end(), py::cast<bool>(derivative));
  } else {
    Eigen::VectorXi dv = toIntVector(derivative, "derivative", k);
    for (Eigen::Index i = 0; i < k; ++i) deriv[static_cast<std::size_t>(i)] = dv[i] != 0;
  }
  std::vector<PathObservation<D>> obs(static_cast<std::size_t>(k));
  for (Eigen::Index i = 0; i < k; ++i) {
    auto& o = obs[static_cast<std::size_t>(i)];
    o.t = times[i];
    o.value = v.view().row(i).transpose();
    o.noise = n[i];
    o.derivative = deriv[static_cast<std::size_t>(i)];
  }
  return obs;
}

template <int D>
void bindGp(py::module_& m) {
  using Options = GPPathOptions<D>;
  using Path = GPPath<D>;
  const std::string optionsName = dimName("GPPathOptions", D);
  bindOptions<Options>(m, optionsName,
                        "Options of a GP path: the kernel K = k B and the compaction scheme that "
                         "keeps evaluation cost bounded.")
      .def("resolved_support_size", &Options::resolvedSupportSize,
           "The support size actually used (resolves 0).")
      .def("resolved_max_terms", &Options::resolvedMaxTerms,
           "The compaction threshold actually used (resolves 0).");

  const std::string name = dimName("GPPath", D);
  py::class_<Path> cls(m, name.c_str());
  cls.attr("__doc__") = R"doc(A vector-valued GP path xi: [0, 1] -> R^D, xi(t) ~ GP(mu(t), K(t, t')) (the paper's §III-C-2).

The mean is the straight line start -> goal (or a given prior mean) plus kernel terms added by
condition() (Eq. (10)); the posterior mean becomes the next prior mean (Algorithm 1). Value,
first and second derivatives are closed form. Memory and evaluation cost stay bounded
(compaction, see GPPathOptions).

Parameters
----------
start, goal : array_like, shape (D,)
    Ends of the prior-mean straight line (m).
options : GPPathOptionsND, optional
)doc";
  cls.def(py::init([](ArrayLike start, ArrayLike goal, const std::optional<Options>& options) {
            return Path(toPoint<D>(start, "start"), toPoint<D>(goal, "goal"),
                        options.value_or(Options{}));
          }),
          py::arg("start"), py::arg("goal"), py::arg("options") = py::none());
  cls.def_static(
      "from_polyline",
      [](ArrayLike polyline, const std::optional<Options>& options, double noise) {
        PointSet<D> p = PointsIn<D>(polyline, "polyline").copy();
        const Options o = options.value_or(Options{});
        py::gil_scoped_release release;
        return Path::fromPolyline(p, o, noise);
      },
      py::arg("polyline"), py::arg("options") = py::none(), py::arg("noise") = 1e-4,
      "A smooth path through the vertices of a polyline (N, D), N >= 2: the straight line from "
      "the first to the last vertex conditioned on every vertex at its normalised arc length "
      "with noise variance `noise` (m^2); the ends are held with noise 1e-10.");
  cls.def_static("with_prior_mean", &Path::withPriorMean, py::arg("prior"), py::arg("options"),
                 "A new path whose prior mean is a frozen copy of the mean of `prior`.");
  cls.def(
      "condition",
      [](Path& p, ArrayLike t, ArrayLike values, ArrayLike noise, ArrayLike derivative) {
        auto obs = toObservations<D>(t, values, noise, derivative);
        py::gil_scoped_release release;
        p.condition(obs);
      },
      py::arg("t"), py::arg("values"), py::arg("noise") = 1e-6, py::arg("derivative") = false,
      R"doc(Conditions the GP on observations and makes the posterior mean the new mean (Eq. (10)).

Parameters
----------
t : array_like, shape (K,)
    Path times in [0, 1].
values : array_like, shape (K, D)
    Observed xi(t) (m), or xi'(t) (m per unit t) where `derivative` is true.
noise : float or array_like, shape (K,), default 1e-6
    Observation noise variances.
derivative : bool or array_like of bool, shape (K,), default False
    Which observations are of the first derivative.
)doc");
  cls.def(
      "__call__",
      [](const Path& p, ArrayLike t) {
        Times times = toTimes(t);
        auto out = newMatrix(times.t.size(), D);
        {
          py::gil_scoped_release release;
          p.evaluateBatch(times.t, mapPoints<D>(out));
        }
        return rowsOrPoint<D>(out, times.scalar);
      },
      py::arg("t"), "The mean xi(t): shape (N, D) for t of shape (N,), (D,) for a number.");
  cls.def(
      "evaluate",
      [](const Path& p, ArrayLike t) {
        Times times = toTimes(t);
        auto v = newMatrix(times.t.size(), D);
        auto d1 = newMatrix(times.t.size(), D);
        auto d2 = newMatrix(times.t.size(), D);
        {
          py::gil_scoped_release release;
          p.evaluateBatch(times.t, mapPoints<D>(v), mapPoints<D>(d1), mapPoints<D>(d2));
        }
        return py::make_tuple(rowsOrPoint<D>(v, times.scalar), rowsOrPoint<D>(d1, times.scalar),
                              rowsOrPoint<D>(d2, times.scalar));
      },
      py::arg("t"),
      "The mean and its first and second derivatives in t (closed form): three arrays of shape "
      "(N, D), or (D,) for a number.");
  cls.def(
      "polyline",
      [](const Path& p, int n) {
        if (n < 2) throw py::value_error("n must be >= 2, got " + std::to_string(n));
        PointSet<D> out;
        {
          py::gil_scoped_release release;
          out = p.polyline(n);
        }
        return toNumpy<D>(out);
      },
      py::arg("n") = 201, "n points at t = i / (n - 1): shape (n, D).");
  cls.def(
      "variance",
      [](const Path& p, ArrayLike t) -> py::object {
        Times times = toTimes(t);
        const auto n = static_cast<py::ssize_t>(times.t.size());
        py::array_t<double> out({n, static_cast<py::ssize_t>(D), static_cast<py::ssize_t>(D)});
        double* o = out.mutable_data();
        {
          py::gil_scoped_release release;
          for (py::ssize_t i = 0; i < n; ++i) {
            const Eigen::Matrix<double, D, D> v = p.variance(times.t[i]);
            for (int r = 0; r < D; ++r)
              for (int c = 0; c < D; ++c) o[(i * D + r) * D + c] = v(r, c);
          }
        }
        if (times.scalar) return out.attr("reshape")(D, D);
        return std::move(out);
      },
      py::arg("t"),
      "Posterior covariance of xi(t) given the latest condition() call: (N, D, D), or (D, D) "
      "for a number.");
  cls.def("dynamics_cost", &Path::dynamicsCost, py::arg("n") = 201,
          "U_dyn = 1/2 int_0^1 ||xi'(t)||^2 dt (Eq. (6)), trapezoid rule on n samples.");
  cls.def("length", &Path::length, py::arg("n") = 201,
          "Length of the polyline of n uniform samples (m).");
  cls.def_property_readonly("num_terms", &Path::numTerms,
                            "Number of kernel terms in the mean (evaluation cost).");
  cls.def_property_readonly("compactions", &Path::compactions, "Number of compactions so far.");
  cls.def_property_readonly("last_compaction_error", &Path::lastCompactionError,
                            "Error of the latest compaction (max over the check grid, m).");
  cls.def_property_readonly("max_compaction_error", &Path::maxCompactionError,
                            "Largest compaction error so far (m).");
  cls.def_property_readonly("options", [](const Path& p) { return Options(p.options()); },
                            "The options (a copy).");
  cls.def("copy", [](const Path& p) { return Path(p); }, "A deep copy.");
  cls.def("__copy__", [](const Path& p) { return Path(p); });
  cls.def("__deepcopy__", [](const Path& p, py::handle) { return Path(p); }, py::arg("memo"));
  cls.def("__repr__", [name](const Path& p) {
    auto list = [](const Vec<D>& v) {
      return py::cast<std::string>(py::repr(toNumpy<D>(v).attr("tolist")()));
    };
    return name + "(start=" + list(p(0.0)) + ", goal=" + list(p(1.0)) +
           ", terms=" + std::to_string(p.numTerms()) + ")";
  });
}

}  // namespace

void bindGpPath(py::module_& m) {
  py::enum_<KernelType> type(m, "KernelType", "The scalar stationary kernel family of a GP path.");
  type.value("se", KernelType::SquaredExponential, "squared exponential")
      .value("matern52", KernelType::Matern52, "Matern 5/2");
  enumFromString(type, [](const std::string& s) { return kernelTypeFromString(s); });

  bindOptions<PathKernel>(m, "PathKernel",
                        "Scalar kernel k(t, t') = variance g(t - t') over path time t in "
                            "[0, 1] (squared exponential g = exp(-r^2 / (2 l^2)) or Matern 5/2).")
      .def("__call__", [](const PathKernel& k, double t, double s) { return k(t, s); },
           py::arg("t"), py::arg("s"), "k(t, s).");

  bindGp<2>(m);
  bindGp<3>(m);
}

}  // namespace sfgmp::python
