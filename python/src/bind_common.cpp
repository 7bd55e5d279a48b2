/// \file bind_common.cpp
/// \brief numpy conversion with argument checks, and the mapping of file errors.

#include "bind_common.hpp"

#include "sfgmp/io/paths.hpp"

#include <cerrno>
#include <cmath>
#include <filesystem>
#include <unistd.h>

namespace sfgmp::python {

namespace {

PyObject* formatError = nullptr;  // sfgmp.FormatError; owned by the module (never freed)

std::string numberString(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return py::cast<std::string>(py::repr(py::float_(v)));
}

}  // namespace

std::string dimName(const char* base, int dim) {
  return std::string(base) + std::to_string(dim) + "D";
}

std::string shapeString(const py::array& array) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < array.ndim(); ++i) {
    if (i) s += ", ";
    s += std::to_string(array.shape(i));
  }
  if (array.ndim() == 1) s += ",";
  return s + ")";
}

DoubleArray toDoubleArray(py::handle obj, const char* name) {
  if (obj.is_none()) throw py::value_error(std::string(name) + " must be an array, got None");
  // Complex input would be cast with a ComplexWarning (an error under -W error) and lose the
  // imaginary part: refuse it instead.
  if (py::isinstance<py::array>(obj)) {
    const auto kind = py::reinterpret_borrow<py::array>(obj).dtype().kind();
    if (kind == 'c' || kind == 'O' || kind == 'U' || kind == 'S' || kind == 'V' || kind == 'M' ||
        kind == 'm')
      throw py::value_error(std::string(name) + " must hold real numbers, got dtype " +
                            py::cast<std::string>(py::str(
                                py::reinterpret_borrow<py::array>(obj).dtype())));
  }
  DoubleArray a = DoubleArray::ensure(obj);
  if (!a) {
    PyErr_Clear();
    throw py::value_error(std::string(name) + " must be an array of numbers, got " +
                          py::cast<std::string>(py::str(py::type::of(obj).attr("__name__"))));
  }
  return a;
}

void requireFinite(const DoubleArray& array, const char* name) {
  const double* data = array.data();
  const py::ssize_t n = array.size();
  for (py::ssize_t i = 0; i < n; ++i) {
    if (!std::isfinite(data[i])) {
      std::string where;
      if (array.ndim() == 2) {
        where = "[" + std::to_string(i / array.shape(1)) + ", " +
                std::to_string(i % array.shape(1)) + "]";
      } else {
        where = "[" + std::to_string(i) + "]";
      }
      throw py::value_error(std::string(name) + where + " is " + numberString(data[i]) +
                            " (values must be finite)");
    }
  }
}

template <int D>
PointsIn<D>::PointsIn(py::handle obj, const char* name, bool allowSingle, bool allowEmpty,
                      bool requireFiniteValues)
    : array_(toDoubleArray(obj, name)) {
  const std::string expected = std::string("(N, ") + std::to_string(D) + ")" +
                               (allowSingle ? " or (" + std::to_string(D) + ",)" : "");
  if (array_.ndim() == 2 && array_.shape(1) == D) {
    rows_ = array_.shape(0);
  } else if (allowSingle && array_.ndim() == 1 && array_.shape(0) == D) {
    rows_ = 1;
    single_ = true;
  } else {
    throw py::value_error(std::string(name) + " must have shape " + expected + ", got shape " +
                          shapeString(array_));
  }
  if (!allowEmpty && rows_ == 0)
    throw py::value_error(std::string(name) + " must hold at least one point, got shape " +
                          shapeString(array_));
  if (requireFiniteValues) requireFinite(array_, name);
}

template class PointsIn<2>;
template class PointsIn<3>;

template <int D>
Vec<D> toPoint(py::handle obj, const char* name) {
  DoubleArray a = toDoubleArray(obj, name);
  const bool ok = (a.ndim() == 1 && a.shape(0) == D) ||
                  (a.ndim() == 2 && a.shape(0) == 1 && a.shape(1) == D);
  if (!ok)
    throw py::value_error(std::string(name) + " must have shape (" + std::to_string(D) +
                          ",), got shape " + shapeString(a));
  requireFinite(a, name);
  Vec<D> x;
  for (int i = 0; i < D; ++i) x[i] = a.data()[i];
  return x;
}

template Vec<2> toPoint<2>(py::handle, const char*);
template Vec<3> toPoint<3>(py::handle, const char*);

template <int D>
Eigen::Matrix<double, D, D> toSquare(py::handle obj, const char* name) {
  DoubleArray a = toDoubleArray(obj, name);
  if (a.ndim() != 2 || a.shape(0) != D || a.shape(1) != D)
    throw py::value_error(std::string(name) + " must have shape (" + std::to_string(D) + ", " +
                          std::to_string(D) + "), got shape " + shapeString(a));
  requireFinite(a, name);
  return Eigen::Map<const Eigen::Matrix<double, D, D, Eigen::RowMajor>>(a.data());
}

template Eigen::Matrix<double, 2, 2> toSquare<2>(py::handle, const char*);
template Eigen::Matrix<double, 3, 3> toSquare<3>(py::handle, const char*);

Eigen::VectorXd toVector(py::handle obj, const char* name, Eigen::Index size,
                         bool requireFiniteValues) {
  DoubleArray a = toDoubleArray(obj, name);
  if (a.ndim() != 1 || (size >= 0 && a.shape(0) != size))
    throw py::value_error(std::string(name) + " must have shape (" +
                          (size >= 0 ? std::to_string(size) : std::string("N")) +
                          ",), got shape " + shapeString(a));
  if (requireFiniteValues) requireFinite(a, name);
  return Eigen::Map<const Eigen::VectorXd>(a.data(), a.shape(0));
}

Eigen::VectorXi toIntVector(py::handle obj, const char* name, Eigen::Index size) {
  Eigen::VectorXd v = toVector(obj, name, size);
  Eigen::VectorXi out(v.size());
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (v[i] != std::round(v[i]) || std::abs(v[i]) > 2147483647.0)
      throw py::value_error(std::string(name) + "[" + std::to_string(i) + "] is " +
                            numberString(v[i]) + " (expected an integer)");
    out[i] = static_cast<int>(v[i]);
  }
  return out;
}

Eigen::VectorXi toLabels(py::handle obj, const char* name, Eigen::Index size) {
  DoubleArray a = toDoubleArray(obj, name);
  if (a.ndim() != 1 || a.shape(0) != size)
    throw py::value_error(std::string(name) + " must have shape (" + std::to_string(size) +
                          ",) to match the points, got shape " + shapeString(a));
  Eigen::VectorXi out(size);
  for (Eigen::Index i = 0; i < size; ++i) {
    const double v = a.data()[i];
    if (v == 1.0) {
      out[i] = 1;
    } else if (v == 0.0 || v == -1.0) {
      out[i] = 0;
    } else {
      throw py::value_error(std::string(name) + "[" + std::to_string(i) + "] is " +
                            numberString(v) + " (labels must be 1 = occupied, 0 or -1 = free)");
    }
  }
  return out;
}

template <int D>
LabelledPoints<D> toDataset(py::handle points, py::handle labels, py::handle scan) {
  if (py::isinstance<LabelledPoints<D>>(points)) {
    if (!labels.is_none() || !scan.is_none())
      throw py::value_error("labels and scan must be None when a dataset is given");
    return py::cast<LabelledPoints<D>>(points);
  }
  if (labels.is_none())
    throw py::value_error("labels are required with a points array (or pass a " +
                          dimName("Dataset", D) + ")");
  PointsIn<D> in(points, "points");
  LabelledPoints<D> data;
  data.points = in.copy();
  data.labels = toLabels(labels, "labels", in.rows());
  if (scan.is_none())
    data.scan = Eigen::VectorXi::Constant(in.rows(), -1);
  else
    data.scan = toIntVector(scan, "scan", in.rows());
  return data;
}

template LabelledPoints<2> toDataset<2>(py::handle, py::handle, py::handle);
template LabelledPoints<3> toDataset<3>(py::handle, py::handle, py::handle);

py::array_t<std::int32_t> toNumpy(const Eigen::VectorXi& v) {
  py::array_t<std::int32_t> out(static_cast<py::ssize_t>(v.size()));
  std::copy(v.data(), v.data() + v.size(), out.mutable_data());
  return out;
}

py::array_t<double> newVector(Eigen::Index n) {
  return py::array_t<double>(static_cast<py::ssize_t>(n));
}

py::array_t<double> newMatrix(Eigen::Index n, Eigen::Index cols) {
  return py::array_t<double>({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(cols)});
}

std::string toPath(py::handle obj, const char* name) {
  py::object path;
  try {
    path = py::module_::import("os").attr("fspath")(obj);
  } catch (py::error_already_set&) {
    throw py::type_error(std::string(name) + " must be a str, bytes or os.PathLike, got " +
                         py::cast<std::string>(py::type::of(obj).attr("__name__")));
  }
  if (py::isinstance<py::bytes>(path)) return py::cast<std::string>(path);
  return py::cast<std::string>(path);
}

std::string inputPath(py::handle obj, const char* name) {
  const std::string path = toPath(obj, name);
  try {
    return io::resolveInput(path);
  } catch (const io::InputNotFound& e) {
    py::object args = py::make_tuple(ENOENT, std::string(e.what()), path);
    PyErr_SetObject(PyExc_FileNotFoundError, args.ptr());
    throw py::error_already_set();
  }
}

void registerFormatError(py::module_& m) {
  formatError = PyErr_NewExceptionWithDoc(
      "sfgmp._core.FormatError",
      "A file exists and could be read, but its content is malformed (truncated, corrupt, "
      "another format or dimension, a bad line). A subclass of ValueError; the message names "
      "the file (and line).",
      PyExc_ValueError, nullptr);
  if (!formatError) throw py::error_already_set();
  m.add_object("FormatError", py::handle(formatError));
}

void raiseFileError(const std::runtime_error& error, const std::string& path,
                    FileAccess access) {
  namespace fs = std::filesystem;
  const std::string message = error.what();
  auto raise = [&](PyObject* type, int code) {
    py::object args = py::make_tuple(code, message, path);
    PyErr_SetObject(type, args.ptr());
    throw py::error_already_set();
  };
  std::error_code ec;
  if (access == FileAccess::Read) {
    const auto status = fs::status(path, ec);
    if (ec || !fs::exists(status)) raise(PyExc_FileNotFoundError, ENOENT);
    if (fs::is_directory(status)) raise(PyExc_IsADirectoryError, EISDIR);
    if (::access(path.c_str(), R_OK) != 0) raise(PyExc_PermissionError, EACCES);
    PyErr_SetString(formatError ? formatError : PyExc_ValueError, message.c_str());
    throw py::error_already_set();
  }
  // Writing: the folder must exist and be writable; anything else is still an OS failure.
  const fs::path parent = fs::path(path).has_parent_path() ? fs::path(path).parent_path()
                                                           : fs::path(".");
  if (!fs::exists(parent, ec)) raise(PyExc_FileNotFoundError, ENOENT);
  if (fs::is_directory(path, ec)) raise(PyExc_IsADirectoryError, EISDIR);
  if (::access(parent.c_str(), W_OK) != 0) raise(PyExc_PermissionError, EACCES);
  PyErr_SetString(PyExc_OSError, message.c_str());
  throw py::error_already_set();
}

}  // namespace sfgmp::python
