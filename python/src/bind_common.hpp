#pragma once
/// \file bind_common.hpp
/// \brief What every bind_*.cpp shares: numpy conversion with argument checks, file-error
/// mapping, and a binder for options structs (keyword constructor, repr, dict, pickling).
///
/// Conventions of the whole module:
///  - points are (N, D) float64 C-contiguous arrays; anything else numpy can turn into numbers
///    (lists, float32, Fortran order, ints) is converted with a copy; a wrong shape or a
///    non-finite value raises ValueError naming the argument and the shape / row;
///  - sfgmp::InvalidArgument (a std::invalid_argument) becomes ValueError;
///  - file errors: a missing / unreadable / unwritable file raises OSError (FileNotFoundError,
///    PermissionError, IsADirectoryError where they apply); a file that exists but whose content
///    is malformed (truncated, corrupt, wrong dimension, bad line) raises sfgmp.FormatError, a
///    subclass of ValueError;
///  - the GIL is released around every computation that does not touch Python objects.

#include "sfgmp/dataset.hpp"
#include "sfgmp/names.hpp"
#include "sfgmp/types.hpp"

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace sfgmp::python {

namespace py = pybind11;

/// \brief Any Python object, taken as is and converted by the function (PointsIn, toPoint, ...);
/// only its name in signatures differs by Tag (what help() shows, e.g. numpy.typing.ArrayLike).
template <typename Tag>
struct Typed {
  py::object obj;  ///< the argument

  Typed() = default;
  /// \brief Wraps a handle (new reference).
  Typed(py::handle h) : obj(py::reinterpret_borrow<py::object>(h)) {}  // NOLINT: implicit
  /// \brief The wrapped object as a handle.
  operator py::handle() const { return obj; }  // NOLINT: implicit
  /// \brief True for None.
  bool is_none() const { return obj.is_none(); }
  /// \brief The raw pointer.
  PyObject* ptr() const { return obj.ptr(); }
};

/// \brief Signature name of array arguments.
struct ArrayTag {
  static constexpr const char name[] = "numpy.typing.ArrayLike";
};
/// \brief Signature name of file-system path arguments.
struct PathTag {
  static constexpr const char name[] = "os.PathLike";
};
/// \brief Signature name of callback arguments.
struct CallableTag {
  static constexpr const char name[] = "Callable";
};
/// \brief Signature name of "enum or its name" arguments.
struct EnumTag {
  static constexpr const char name[] = "str";
};
/// \brief An array-like argument (numpy array, list, ...).
using ArrayLike = Typed<ArrayTag>;
/// \brief A str / bytes / os.PathLike argument.
using PathLike = Typed<PathTag>;
/// \brief A callable argument (or None).
using Callback = Typed<CallableTag>;
/// \brief An enum value or its name.
using EnumName = Typed<EnumTag>;

/// \brief A float64 C-contiguous numpy array (what every numeric input is converted to).
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// \brief "Name2D" / "Name3D".
std::string dimName(const char* base, int dim);

/// \brief "(5, 3)" for a numpy array's shape.
std::string shapeString(const py::array& array);

/// \brief Converts `obj` to a float64 C-contiguous array (a copy only when needed); raises
/// ValueError naming `name` when numpy cannot make numbers of it (None included).
DoubleArray toDoubleArray(py::handle obj, const char* name);

/// \brief Raises ValueError naming `name` and the index when a value is not finite.
void requireFinite(const DoubleArray& array, const char* name);

/// \brief (N, D) points from a Python object, kept alive while the view is used.
template <int D>
class PointsIn {
 public:
  /// \brief Converts and checks `obj`: shape (N, D) (N may be 0 when allowEmpty), finite values.
  /// With allowSingle, a (D,) array is accepted as one point (single() is then true).
  PointsIn(py::handle obj, const char* name, bool allowSingle = false, bool allowEmpty = true,
           bool requireFiniteValues = true);

  /// \brief Number of points N.
  Eigen::Index rows() const { return rows_; }
  /// \brief True when the input was a single (D,) point.
  bool single() const { return single_; }
  /// \brief A read-only Eigen view of the points (no copy).
  Eigen::Map<const PointSet<D>> view() const { return {array_.data(), rows_, D}; }
  /// \brief An owned copy of the points.
  PointSet<D> copy() const { return view(); }

 private:
  DoubleArray array_;
  Eigen::Index rows_ = 0;
  bool single_ = false;
};

/// \brief One finite point of shape (D,) (a (1, D) array is accepted too).
template <int D>
Vec<D> toPoint(py::handle obj, const char* name);

/// \brief A finite D x D matrix.
template <int D>
Eigen::Matrix<double, D, D> toSquare(py::handle obj, const char* name);

/// \brief A 1-D finite float vector; `size` >= 0 requires that length.
Eigen::VectorXd toVector(py::handle obj, const char* name, Eigen::Index size = -1,
                         bool requireFiniteValues = true);

/// \brief A 1-D vector of integers (values must be integral); `size` >= 0 requires that length.
Eigen::VectorXi toIntVector(py::handle obj, const char* name, Eigen::Index size = -1);

/// \brief Occupancy labels of length `size`: 1 occupied, 0 or -1 free (returned as 1 / 0);
/// booleans are accepted. Anything else raises ValueError naming the entry.
Eigen::VectorXi toLabels(py::handle obj, const char* name, Eigen::Index size);

/// \brief Labelled points from (points, labels[, scan]) arrays, or `points` itself when it is
/// already a DatasetND (then `labels` and `scan` must be None).
template <int D>
LabelledPoints<D> toDataset(py::handle points, py::handle labels, py::handle scan);

/// \brief An int32 numpy copy of an integer vector.
py::array_t<std::int32_t> toNumpy(const Eigen::VectorXi& v);

/// \brief A new float64 array of shape (n,).
py::array_t<double> newVector(Eigen::Index n);
/// \brief A new float64 array of shape (n, cols).
py::array_t<double> newMatrix(Eigen::Index n, Eigen::Index cols);
/// \brief A writable Eigen view of a vector made by newVector.
inline Eigen::Map<Eigen::VectorXd> mapVector(py::array_t<double>& a) {
  return {a.mutable_data(), static_cast<Eigen::Index>(a.shape(0))};
}
/// \brief A writable Eigen view of an (n, D) array made by newMatrix.
template <int D>
Eigen::Map<PointSet<D>> mapPoints(py::array_t<double>& a) {
  return {a.mutable_data(), static_cast<Eigen::Index>(a.shape(0)), D};
}
/// \brief An (N, D) numpy copy of a point set.
template <int D>
py::array_t<double> toNumpy(const PointSet<D>& points) {
  auto out = newMatrix(points.rows(), D);
  mapPoints<D>(out) = points;
  return out;
}
/// \brief A (D,) numpy copy of a point.
template <int D>
py::array_t<double> toNumpy(const Vec<D>& x) {
  auto out = newVector(D);
  mapVector(out) = x;
  return out;
}

/// \brief A file-system path from str, bytes or os.PathLike.
std::string toPath(py::handle obj, const char* name = "path");

/// \brief An input file's path from str, bytes or os.PathLike, found by the rule of every face
/// (io::resolveInput: as given when it exists, else in sfgmp.data_dir(), else in the source
/// tree); raises FileNotFoundError naming every place tried.
std::string inputPath(py::handle obj, const char* name = "path");

/// \brief Whether a failed file operation was reading or writing (decides the error type).
enum class FileAccess { Read, Write };

/// \brief Raises the Python error for a std::runtime_error thrown while accessing `path`:
/// OSError subclasses when the file system is at fault, sfgmp.FormatError (a ValueError) when
/// a file that could be read is malformed.
[[noreturn]] void raiseFileError(const std::runtime_error& error, const std::string& path,
                                 FileAccess access);

/// \brief Runs `f` with the GIL released; maps std::runtime_error to the file errors above.
/// InvalidArgument passes through (ValueError).
template <typename F>
auto withFile(const std::string& path, FileAccess access, F&& f) -> decltype(f()) {
  try {
    py::gil_scoped_release release;
    return f();
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::runtime_error& e) {
    raiseFileError(e, path, access);
  }
}

/// \brief A Python callable wrapped for C++ callbacks that run with the GIL released: copies
/// share one reference (no Python refcounting without the GIL), each call takes the GIL, and
/// the reference is dropped with the GIL held.
class PyCallback {
 public:
  /// \brief Wraps `fn`; raises TypeError naming `what` when it is not callable.
  PyCallback(py::handle fn, const char* what) {
    if (!PyCallable_Check(fn.ptr()))
      throw py::type_error(std::string(what) + " must be callable");
    fn_ = std::shared_ptr<py::object>(new py::object(py::reinterpret_borrow<py::object>(fn)),
                                      [](py::object* o) {
                                        py::gil_scoped_acquire acquire;
                                        delete o;
                                      });
  }
  /// \brief Calls the function with the GIL held (arguments are converted to Python).
  template <typename... Args>
  void operator()(Args&&... args) const {
    py::gil_scoped_acquire acquire;
    (*fn_)(std::forward<Args>(args)...);
  }

 private:
  std::shared_ptr<py::object> fn_;
};

/// \brief For one solve(): installs a Python per-iteration callback (record, path) on an
/// iterative planner (SfgmpPlanner: path a GPPath; RkhsPlanner: a PointSet), or none when
/// `callback` is None, and removes it again on destruction, exceptions included. The record and
/// the path are copied for the callee, who may keep them.
template <typename Planner, typename Path>
class ScopedPlannerCallback {
 public:
  ScopedPlannerCallback(Planner& planner, py::handle callback, const char* what)
      : planner_(planner) {
    if (callback.is_none()) {
      planner.setCallback({});
      return;
    }
    PyCallback fn(callback, what);
    planner.setCallback([fn](const auto& record, const Path& path) {
      fn(std::decay_t<decltype(record)>(record), Path(path));
    });
  }
  ~ScopedPlannerCallback() { planner_.setCallback({}); }
  ScopedPlannerCallback(const ScopedPlannerCallback&) = delete;
  ScopedPlannerCallback& operator=(const ScopedPlannerCallback&) = delete;

 private:
  Planner& planner_;
};

/// \brief Creates sfgmp.FormatError in module `m` (call once, first).
void registerFormatError(py::module_& m);

/// \brief An enum value from the enum itself or its name (parsed by `parse`, which throws
/// InvalidArgument, i.e. ValueError, naming an unknown name).
template <typename E, typename Parse>
E toEnum(py::handle v, Parse parse) {
  if (py::isinstance<py::str>(v)) return parse(py::cast<std::string>(v));
  return py::cast<E>(v);
}

/// \brief True when T has a const validate() member.
template <typename T, typename = void>
struct HasValidate : std::false_type {};
template <typename T>
struct HasValidate<T, std::void_t<decltype(std::declval<const T&>().validate())>>
    : std::true_type {};

/// \brief Binds an options struct: fields by name with their documentation, then finish()
/// adds `__init__(**fields)`, `__repr__`, `to_dict()`, `copy()`, `__copy__`, `__deepcopy__`,
/// `__eq__` and pickling, and writes a numpy-style "Parameters" section listing every field
/// with its default into the class docstring.
template <typename T>
class OptionsBinder {
 public:
  /// \brief Starts `class name` in `scope` with the summary `doc`.
  OptionsBinder(py::handle scope, const std::string& name, std::string doc)
      : cls_(scope, name.c_str()), name_(name), doc_(std::move(doc)),
        fields_(std::make_shared<std::vector<Field>>()) {}

  /// \brief A plain field (number, bool, string, enum, registered class).
  template <typename M>
  OptionsBinder& field(const char* name, M T::*member, const char* doc) {
    cls_.def_readwrite(name, member, doc);
    fields_->push_back({name, doc});
    return *this;
  }

  /// \brief An enum field that also accepts its name as a string (parsed by `parse`, which
  /// raises ValueError naming an unknown value).
  template <typename E, typename Parse>
  OptionsBinder& enumField(const char* name, E T::*member, Parse parse, const char* doc) {
    return property(
        name, [member](const T& o) { return o.*member; },
        [member, parse](T& o, py::handle v) { o.*member = toEnum<E>(v, parse); },
        doc);
  }

  /// \brief A field with custom conversion (numpy arrays and the like).
  template <typename Getter, typename Setter>
  OptionsBinder& property(const char* name, Getter getter, Setter setter, const char* doc) {
    cls_.def_property(name, std::move(getter), std::move(setter), doc);
    fields_->push_back({name, doc});
    return *this;
  }

  /// \brief A Vec<D> field: get a (D,) array copy, set from any finite (D,) array-like.
  template <int D>
  OptionsBinder& vecField(const char* name, Vec<D> T::*member, const char* doc) {
    return property(
        name, [member](const T& o) { return toNumpy<D>(o.*member); },
        [member, name](T& o, py::handle v) { o.*member = toPoint<D>(v, name); }, doc);
  }

  /// \brief A D x D matrix field.
  template <int D>
  OptionsBinder& squareField(const char* name, Eigen::Matrix<double, D, D> T::*member,
                             const char* doc) {
    return property(
        name,
        [member](const T& o) {
          auto out = newMatrix(D, D);
          Eigen::Map<Eigen::Matrix<double, D, D, Eigen::RowMajor>>(out.mutable_data()) =
              o.*member;
          return out;
        },
        [member, name](T& o, py::handle v) { o.*member = toSquare<D>(v, name); }, doc);
  }

  /// \brief A std::vector<Vec<D>> field, seen as a (K, D) array.
  template <int D>
  OptionsBinder& pointListField(const char* name, std::vector<Vec<D>> T::*member,
                                const char* doc) {
    return property(
        name,
        [member](const T& o) {
          const auto& list = o.*member;
          auto out = newMatrix(static_cast<Eigen::Index>(list.size()), D);
          auto view = mapPoints<D>(out);
          for (std::size_t i = 0; i < list.size(); ++i)
            view.row(static_cast<Eigen::Index>(i)) = list[i].transpose();
          return out;
        },
        [member, name](T& o, py::handle v) {
          PointsIn<D> in(v, name, /*allowSingle=*/true);
          std::vector<Vec<D>> list(static_cast<std::size_t>(in.rows()));
          for (Eigen::Index i = 0; i < in.rows(); ++i)
            list[static_cast<std::size_t>(i)] = in.view().row(i).transpose();
          o.*member = std::move(list);
        },
        doc);
  }

  /// \brief A PointSet<D> field, seen as a (K, D) array.
  template <int D>
  OptionsBinder& pointSetField(const char* name, PointSet<D> T::*member, const char* doc) {
    return property(
        name, [member](const T& o) { return toNumpy<D>(o.*member); },
        [member, name](T& o, py::handle v) {
          o.*member = PointsIn<D>(v, name, /*allowSingle=*/true).copy();
        },
        doc);
  }

  /// \brief A std::optional<Vec<D>> field: None or a (D,) array.
  template <int D>
  OptionsBinder& optionalVecField(const char* name, std::optional<Vec<D>> T::*member,
                                  const char* doc) {
    return property(
        name,
        [member](const T& o) -> py::object {
          if (!(o.*member)) return py::none();
          return toNumpy<D>(*(o.*member));
        },
        [member, name](T& o, py::handle v) {
          if (v.is_none())
            (o.*member).reset();
          else
            o.*member = toPoint<D>(v, name);
        },
        doc);
  }

  /// \brief Adds the generic methods and the docstring; returns the class for more defs.
  py::class_<T>& finish(const char* validateDoc = nullptr) {
    auto fields = fields_;
    const std::string name = name_;
    cls_.def(py::init([fields, name](const py::kwargs& kwargs) {
               py::object obj = py::cast(T{});
               for (auto item : kwargs) {
                 const auto key = py::cast<std::string>(item.first);
                 std::vector<std::string> names;
                 for (const auto& f : *fields) names.push_back(f.name);
                 if (std::find(names.begin(), names.end(), key) == names.end()) {
                   std::string valid;
                   for (const auto& n : names) valid += (valid.empty() ? "" : ", ") + n;
                   throw py::type_error(name + "() got an unexpected keyword argument '" + key +
                                        "'" + didYouMean(key, names) + "; valid keywords: " +
                                        valid);
                 }
                 py::setattr(obj, key.c_str(), item.second);
               }
               return py::cast<T>(obj);
             }),
             "Options with the documented defaults; any field may be given by keyword.");
    cls_.def("to_dict", [fields](const py::object& self) {
      py::dict d;
      for (const auto& f : *fields) d[py::str(f.name)] = self.attr(f.name.c_str());
      return d;
    }, "The fields as a dict (name -> value).");
    cls_.def("copy", [](const T& self) { return T(self); }, "An independent copy.");
    cls_.def("__copy__", [](const T& self) { return T(self); });
    cls_.def("__deepcopy__", [](const T& self, py::handle) { return T(self); }, py::arg("memo"));
    cls_.def("__repr__", [fields, name](const py::object& self) {
      std::string s = name + "(";
      bool first = true;
      for (const auto& f : *fields) {
        if (!first) s += ", ";
        first = false;
        py::object v = self.attr(f.name.c_str());
        if (py::hasattr(v, "tolist") && py::isinstance<py::array>(v)) v = v.attr("tolist")();
        s += f.name + "=" + py::cast<std::string>(py::repr(v));
      }
      return s + ")";
    });
    cls_.def("__eq__", [fields](const py::object& self, const py::object& other) {
      if (!py::isinstance(other, py::type::of(self))) return false;
      auto np = py::module_::import("numpy");
      for (const auto& f : *fields) {
        py::object a = self.attr(f.name.c_str()), b = other.attr(f.name.c_str());
        if (py::isinstance<py::array>(a) || py::isinstance<py::array>(b)) {
          if (!py::cast<bool>(np.attr("array_equal")(a, b))) return false;
        } else if (!a.equal(b)) {
          return false;
        }
      }
      return true;
    });
    cls_.attr("__hash__") = py::none();
    cls_.def(py::pickle(
        [fields](const py::object& self) {
          py::dict d;
          for (const auto& f : *fields) d[py::str(f.name)] = self.attr(f.name.c_str());
          return d;
        },
        [](const py::dict& d) {
          py::object obj = py::cast(T{});
          for (auto item : d) py::setattr(obj, item.first, item.second);
          return py::cast<T>(obj);
        }));
    if constexpr (HasValidate<T>::value) {
      cls_.def("validate", &T::validate,
               validateDoc ? validateDoc : "Raises ValueError naming the first field out of range.");
    }

    // The docstring: summary, then every field with its type and default.
    py::object defaults = py::cast(T{});
    std::string doc = doc_ + "\n\nParameters\n----------\n";
    for (const auto& f : *fields) {
      py::object v = defaults.attr(f.name.c_str());
      std::string type = py::cast<std::string>(py::type::of(v).attr("__name__"));
      if (py::isinstance<py::array>(v)) type = "numpy.ndarray";
      if (v.is_none()) type = "optional";
      if (py::isinstance<py::array>(v)) v = v.attr("tolist")();
      doc += f.name + " : " + type + ", default " + py::cast<std::string>(py::repr(v)) + "\n    " +
             f.doc + "\n";
    }
    cls_.attr("__doc__") = doc;
    return cls_;
  }

  /// \brief The class being bound.
  py::class_<T>& cls() { return cls_; }

 private:
  struct Field {
    std::string name;
    std::string doc;
  };
  py::class_<T> cls_;
  std::string name_;
  std::string doc_;
  std::shared_ptr<std::vector<Field>> fields_;
};

/// \brief Makes `name` (str) convertible to the enum through `parse` wherever the enum is
/// expected, adds __str__ / __repr__ "Enum.name".
template <typename E, typename Parse>
void enumFromString(py::enum_<E>& e, Parse parse) {
  e.def(py::init([parse](const std::string& s) { return parse(s); }), py::arg("name"),
        "The value named `name` (the names the CLI uses).");
  py::implicitly_convertible<py::str, E>();
  // Replaces (does not overload) pybind11's "<Enum.name: value>": the repr evaluates in sfgmp.
  e.attr("__repr__") = py::cpp_function(
      [](const py::object& self) {
        return py::cast<std::string>(py::type::of(self).attr("__name__")) + "." +
               py::cast<std::string>(self.attr("name"));
      },
      py::name("__repr__"), py::is_method(e));
}

}  // namespace sfgmp::python

namespace pybind11::detail {

/// \brief Accepts any object for sfgmp::python::Typed<Tag>; the signature shows Tag::name.
template <typename Tag>
struct type_caster<sfgmp::python::Typed<Tag>> {
  PYBIND11_TYPE_CASTER(sfgmp::python::Typed<Tag>, const_name(Tag::name));
  bool load(handle src, bool) {
    if (!src) return false;
    value.obj = reinterpret_borrow<object>(src);
    return true;
  }
  static handle cast(const sfgmp::python::Typed<Tag>& v, return_value_policy, handle) {
    return v.obj.inc_ref();
  }
};

}  // namespace pybind11::detail
