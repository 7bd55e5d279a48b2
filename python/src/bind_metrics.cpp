/// \file bind_metrics.cpp
/// \brief Bindings of classification_metrics.hpp (roc_auc, accuracy, mean_nll) and
/// path_metrics.hpp (evaluate_path, densify, path_length).

#include "bind_common.hpp"
#include "bind_options.hpp"
#include "bind_modules.hpp"
#include "map_guard.hpp"

#include "sfgmp/classification_metrics.hpp"
#include "sfgmp/path_metrics.hpp"
#include "sfgmp/world.hpp"

namespace sfgmp::python {

namespace {

// Scores and labels of the same length (labels 1 / 0 / -1).
std::pair<Eigen::VectorXd, Eigen::VectorXi> scoresAndLabels(py::handle scores, py::handle labels,
                                                            const char* scoreName) {
  Eigen::VectorXd s = toVector(scores, scoreName);
  Eigen::VectorXi l = toLabels(labels, "labels", s.size());
  return {std::move(s), std::move(l)};
}

int pathDimension(ArrayLike path, const char* name) {
  DoubleArray a = toDoubleArray(path, name);
  if (a.ndim() != 2 || (a.shape(1) != 2 && a.shape(1) != 3))
    throw py::value_error(std::string(name) + " must have shape (N, 2) or (N, 3), got shape " +
                          shapeString(a));
  return static_cast<int>(a.shape(1));
}

template <int D>
void bindEvaluatePath(py::module_& m, const char* doc) {
  m.def(
      "evaluate_path",
      [](const OccupancyField<D>& field, ArrayLike path, ArrayLike start, ArrayLike goal,
         const std::optional<PathMetricsOptions>& options, ArrayLike signedDistance) {
        PointsIn<D> in(path, "path");
        if (in.rows() < 2)
          throw py::value_error("path must have at least 2 rows, got shape (" +
                                std::to_string(in.rows()) + ", " + std::to_string(D) + ")");
        const PointSet<D> polyline = in.copy();
        const Vec<D> s = start.is_none() ? Vec<D>(polyline.row(0).transpose())
                                         : toPoint<D>(start, "start");
        const Vec<D> g = goal.is_none() ? Vec<D>(polyline.row(polyline.rows() - 1).transpose())
                                        : toPoint<D>(goal, "goal");
        const PathMetricsOptions o = options.value_or(PathMetricsOptions{});
        if (signedDistance.is_none()) {
          py::gil_scoped_release release;
          const ReadLock lock(field);
          return evaluatePath<D>(field, polyline, s, g, o);
        }
        if (py::isinstance<World<D>>(signedDistance)) {
          const SignedDistance<D> sd = py::cast<const World<D>&>(signedDistance).signedDistanceFunction();
          py::gil_scoped_release release;
          const ReadLock lock(field);
          return evaluatePath<D>(field, polyline, s, g, o, sd);
        }
        // A Python callable: called with the GIL held, one (D,) point at a time.
        py::object fn = py::reinterpret_borrow<py::object>(signedDistance);
        if (py::hasattr(fn, "signed_distance")) fn = fn.attr("signed_distance");
        if (!PyCallable_Check(fn.ptr()))
          throw py::type_error("signed_distance must be callable (x -> float) or have a "
                               "signed_distance method");
        SignedDistance<D> sd = [fn](const Vec<D>& x) {
          return py::cast<double>(fn(toNumpy<D>(x)));
        };
        return evaluatePath<D>(field, polyline, s, g, o, sd);
      },
      py::arg("field"), py::arg("path"), py::arg("start") = py::none(),
      py::arg("goal") = py::none(), py::arg("options") = py::none(),
      py::arg("signed_distance") = py::none(), doc);
}

}  // namespace

void bindClassificationMetrics(py::module_& m) {
  m.def(
      "roc_auc",
      [](ArrayLike scores, ArrayLike labels) {
        auto [s, l] = scoresAndLabels(scores, labels, "scores");
        py::gil_scoped_release release;
        return rocAuc(s, l);
      },
      py::arg("scores"), py::arg("labels"),
      R"doc(Area under the ROC curve of scores against labels (ties count one half).

Parameters
----------
scores : array_like, shape (N,)
    Any monotone score (probabilities, logits).
labels : array_like, shape (N,)
    1 = occupied, 0 or -1 = free.

Returns
-------
float

Raises
------
ValueError
    When sizes differ, a value is not finite or a class is missing.
)doc");
  m.def(
      "accuracy",
      [](ArrayLike probabilities, ArrayLike labels, double threshold) {
        auto [p, l] = scoresAndLabels(probabilities, labels, "probabilities");
        py::gil_scoped_release release;
        return accuracy(p, l, threshold);
      },
      py::arg("probabilities"), py::arg("labels"), py::arg("threshold") = 0.5,
      "Fraction of labels predicted right by p > threshold (labels 1 / 0 / -1).");
  m.def(
      "mean_nll",
      [](ArrayLike probabilities, ArrayLike labels, double eps) {
        auto [p, l] = scoresAndLabels(probabilities, labels, "probabilities");
        py::gil_scoped_release release;
        return meanNll(p, l, eps);
      },
      py::arg("probabilities"), py::arg("labels"), py::arg("eps") = 1e-12,
      "Mean negative log-likelihood (nats) of the labels, probabilities clipped to "
      "[eps, 1 - eps].");

  py::class_<ClassificationReport>(m, "ClassificationReport",
                                   "The figures `sfgmp eval` reports.")
      .def_readonly("auc", &ClassificationReport::auc, "ROC AUC")
      .def_readonly("accuracy", &ClassificationReport::accuracy, "accuracy at p = 0.5")
      .def_readonly("nll", &ClassificationReport::nll, "mean NLL (nats)")
      .def_readonly("n_points", &ClassificationReport::nPoints, "number of points evaluated")
      .def("to_dict",
           [](const ClassificationReport& r) {
             py::dict d;
             d["auc"] = r.auc;
             d["accuracy"] = r.accuracy;
             d["nll"] = r.nll;
             d["n_points"] = r.nPoints;
             return d;
           }, "The figures as a dict (the keys of `sfgmp eval --json`).")
      .def("__repr__", [](const ClassificationReport& r) {
        return "ClassificationReport(auc=" + py::cast<std::string>(py::repr(py::float_(r.auc))) +
               ", accuracy=" + py::cast<std::string>(py::repr(py::float_(r.accuracy))) +
               ", nll=" + py::cast<std::string>(py::repr(py::float_(r.nll))) +
               ", n_points=" + std::to_string(r.nPoints) + ")";
      });
  m.def(
      "classification_report",
      [](ArrayLike probabilities, ArrayLike labels) {
        auto [p, l] = scoresAndLabels(probabilities, labels, "probabilities");
        py::gil_scoped_release release;
        return classificationReport(p, l);
      },
      py::arg("probabilities"), py::arg("labels"),
      "AUC, accuracy at 0.5 and mean NLL at once (ClassificationReport).");
}

void bindPathMetrics(py::module_& m) {
  bindOptions<PathMetricsOptions>(m, "PathMetricsOptions",
                        "How a path is measured.");

  py::class_<PathMetrics>(m, "PathMetrics", "The figures of one path (the paper's Table I).")
      .def(py::init<>())
      .def_readwrite("max_occupancy", &PathMetrics::maxOccupancy,
                     "max of p(x) over the densely sampled path")
      .def_readwrite("length", &PathMetrics::length, "polyline length (m)")
      .def_readwrite("success", &PathMetrics::success,
                     "max_occupancy < threshold and endpoints at start and goal")
      .def_readwrite("start_error", &PathMetrics::startError,
                     "distance of the first vertex to the start (m)")
      .def_readwrite("goal_error", &PathMetrics::goalError,
                     "distance of the last vertex to the goal (m)")
      .def_readwrite("min_clearance", &PathMetrics::minClearance,
                     "minimum signed distance to obstacles along the path (m); nan when "
                     "geometry is unknown")
      .def_readwrite("samples", &PathMetrics::samples,
                     "number of points at which the field was queried")
      .def("to_dict",
           [](const PathMetrics& p) {
             py::dict d;
             d["max_occupancy"] = p.maxOccupancy;
             d["length"] = p.length;
             d["success"] = p.success;
             d["start_error"] = p.startError;
             d["goal_error"] = p.goalError;
             d["min_clearance"] = p.minClearance;
             d["samples"] = p.samples;
             return d;
           }, "The figures as a dict.")
      .def("__repr__", [](const PathMetrics& p) {
        auto f = [](double v) { return py::cast<std::string>(py::repr(py::float_(v))); };
        return "PathMetrics(success=" + std::string(p.success ? "True" : "False") +
               ", max_occupancy=" + f(p.maxOccupancy) + ", length=" + f(p.length) +
               ", start_error=" + f(p.startError) + ", goal_error=" + f(p.goalError) +
               ", min_clearance=" + f(p.minClearance) + ", samples=" + std::to_string(p.samples) +
               ")";
      });

  bindEvaluatePath<2>(m, "The compiled half of sfgmp.evaluate_path (python/sfgmp/_keywords.py), "
                         "which documents it and also takes the PathMetricsOptions fields by "
                         "keyword.");
  bindEvaluatePath<3>(m, "The same for 3D fields.");

  m.def(
      "densify",
      [](ArrayLike path, double spacing) -> py::object {
        auto run = [&](auto dim) -> py::object {
          constexpr int D = decltype(dim)::value;
          PointSet<D> p = PointsIn<D>(path, "path", false, false).copy();
          PointSet<D> out;
          {
            py::gil_scoped_release release;
            out = densify<D>(p, spacing);
          }
          return toNumpy<D>(out);
        };
        if (pathDimension(path, "path") == 2) return run(std::integral_constant<int, 2>{});
        return run(std::integral_constant<int, 3>{});
      },
      py::arg("path"), py::arg("spacing"),
      "The polyline (N, D) resampled so that consecutive points are at most `spacing` (m) "
      "apart; vertices kept.");
  m.def(
      "path_length",
      [](ArrayLike path) {
        if (pathDimension(path, "path") == 2) return pathLength<2>(PointsIn<2>(path, "path").copy());
        return pathLength<3>(PointsIn<3>(path, "path").copy());
      },
      py::arg("path"), "Length of a polyline (N, D) in metres.");
}

}  // namespace sfgmp::python
