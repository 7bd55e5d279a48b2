/// \file bind_dataset.cpp
/// \brief Bindings of dataset.hpp: labelled points (Dataset2D / 3D), laser scans and how scans
/// become labelled points, block hold-out.

#include "bind_common.hpp"
#include "bind_options.hpp"
#include "bind_modules.hpp"

#include "sfgmp/dataset.hpp"

namespace sfgmp::python {

namespace {

py::array_t<double> vectorToNumpy(const std::vector<double>& v) {
  auto out = newVector(static_cast<Eigen::Index>(v.size()));
  std::copy(v.begin(), v.end(), out.mutable_data());
  return out;
}

std::vector<double> numpyToVector(py::handle obj, const char* name) {
  Eigen::VectorXd v = toVector(obj, name, -1, /*requireFiniteValues=*/false);
  return {v.data(), v.data() + v.size()};
}

template <int D>
void bindLabelledPoints(py::module_& m) {
  using Data = LabelledPoints<D>;
  const std::string name = dimName("Dataset", D);
  py::class_<Data> cls(m, name.c_str(), R"doc(Labelled occupancy observations {x_i, y_i} (the paper's §III-A) with the scan each came from.

Parameters
----------
points : array_like, shape (N, D)
    Positions (m).
labels : array_like, shape (N,)
    1 = occupied, 0 or -1 = free (bool accepted); stored as 1 / 0.
scan : array_like of int, shape (N,), optional
    Scan index of each point (0-based, log order); -1 (the default) when not from a scan.

Notes
-----
The arrays returned by `points`, `labels` and `scan` are copies.
)doc");
  cls.def(py::init([](ArrayLike p, ArrayLike l, ArrayLike s) {
            if (py::isinstance<Data>(p)) throw py::value_error("points must be an array");
            return toDataset<D>(p, l, s);
          }),
          py::arg("points"), py::arg("labels"),
          py::arg("scan") = py::none())
      .def_property_readonly("points", [](const Data& d) { return toNumpy<D>(d.points); },
                             "Positions (N, D), m.")
      .def_property_readonly("labels", [](const Data& d) { return toNumpy(d.labels); },
                             "Labels (N,) int32: 1 occupied, 0 free.")
      .def_property_readonly("scan", [](const Data& d) { return toNumpy(d.scan); },
                             "Scan ids (N,) int32; -1 when not from a scan.")
      .def("__len__", [](const Data& d) { return d.size(); }, "Number of observations N.")
      .def_property_readonly_static("dimension", [](py::handle) { return D; }, "D.")
      .def(
          "append", [](Data& d, const Data& other) { d.append(other); }, py::arg("other"),
          "Appends all observations of `other` (in place).")
      .def(
          "select",
          [](const Data& d, ArrayLike mask) {
            py::array_t<bool, py::array::c_style | py::array::forcecast> a =
                py::array_t<bool, py::array::c_style | py::array::forcecast>::ensure(mask);
            if (!a || a.ndim() != 1 || a.shape(0) != d.size()) {
              PyErr_Clear();
              throw py::value_error("mask must be a boolean array of shape (" +
                                    std::to_string(d.size()) + ",)");
            }
            std::vector<bool> keep(a.data(), a.data() + a.shape(0));
            return d.select(keep);
          },
          py::arg("mask"), "The observations whose mask entry is true (a new dataset).")
      .def(
          "validate", [](const Data& d) { d.validate("dataset"); },
          "Raises ValueError when sizes disagree, a label is not 0/1 or a coordinate is not "
          "finite.")
      .def_property_readonly("bounds", &Data::bounds,
                             "Bounding box of the points (BoxND), a property as on maps; "
                             "ValueError when empty.")
      .def(
          "split_by_scan_blocks",
          [](const Data& d, int blockSize, int every) {
            Data train, test;
            {
              py::gil_scoped_release release;
              splitByScanBlocks(d, blockSize, every, train, test);
            }
            return py::make_tuple(train, test);
          },
          py::arg("block_size") = 10, py::arg("every") = 10,
          R"doc(Splits by scan blocks: scan i is held out when floor(i / block_size) mod every == every - 1.

Points without a scan (id -1) train.

Returns
-------
train, test : DatasetND
)doc")
      .def("copy", [](const Data& d) { return Data(d); }, "An independent copy.")
      .def("__copy__", [](const Data& d) { return Data(d); })
      .def("__deepcopy__", [](const Data& d, py::handle) { return Data(d); }, py::arg("memo"))
      .def("__repr__",
           [name](const Data& d) {
             const long occupied = d.labels.size() ? static_cast<long>(d.labels.sum()) : 0;
             return name + "(n=" + std::to_string(d.size()) + ", occupied=" +
                    std::to_string(occupied) + ", free=" + std::to_string(d.size() - occupied) +
                    ")";
           })
      .def(py::pickle(
          [](const Data& d) {
            return py::make_tuple(toNumpy<D>(d.points), toNumpy(d.labels), toNumpy(d.scan));
          },
          [](const py::tuple& t) { return toDataset<D>(t[0], t[1], t[2]); }));
}

}  // namespace

void bindDataset(py::module_& m) {
  bindLabelledPoints<2>(m);
  bindLabelledPoints<3>(m);

  OptionsBinder<LaserScan>(m, "LaserScan",
                           "One planar laser scan: a sensor pose in the world and its beams.")
      .field("x", &LaserScan::x, "sensor x in the world (m)")
      .field("y", &LaserScan::y, "sensor y in the world (m)")
      .field("theta", &LaserScan::theta, "sensor heading (rad)")
      .property(
          "angles", [](const LaserScan& s) { return vectorToNumpy(s.angles); },
          [](LaserScan& s, ArrayLike v) { s.angles = numpyToVector(v, "angles"); },
          "beam angles relative to theta (rad), shape (n,)")
      .property(
          "ranges", [](const LaserScan& s) { return vectorToNumpy(s.ranges); },
          [](LaserScan& s, ArrayLike v) { s.ranges = numpyToVector(v, "ranges"); },
          "measured ranges (m), shape (n,)")
      .field("max_range", &LaserScan::maxRange, "a range >= max_range means no return (m)")
      .field("timestamp", &LaserScan::timestamp, "time of the scan (s)")
      .finish();

  bindOptions<ScanSamplingOptions>(m, "ScanSamplingOptions",
                        R"doc(How scans are turned into labelled points (scans_to_points).

For each beam of range d (sensor at s, unit direction u): a return (d < max_range) gives one
occupied point at s + d u and max(1, floor(d * free_per_metre)) free points at s + r u,
r ~ U(0, d) (with the default 0.5 per metre, the reference pipeline's max(1, floor(d / 2)));
returns beyond range_limit are dropped; no-return beams give free points on (0,
no_return_cutoff) when that is > 0. Free points stay free_margin before the return.)doc");

  m.def(
      "scans_to_points",
      [](const std::vector<LaserScan>& scans, const std::optional<ScanSamplingOptions>& options) {
        py::gil_scoped_release release;
        return scansToPoints(scans, options.value_or(ScanSamplingOptions{}));
      },
      py::arg("scans"), py::arg("options") = py::none(),
      R"doc(Labelled points from laser scans (see ScanSamplingOptions); scan i gets scan id i.

Parameters
----------
scans : list of LaserScan
options : ScanSamplingOptions, optional

Returns
-------
Dataset2D

Raises
------
ValueError
    On NaN in a scan, or angles and ranges of different lengths (the message names the scan).
)doc");

  m.def("is_held_out", &isHeldOut, py::arg("scan"), py::arg("block_size") = 10,
        py::arg("every") = 10,
        "Block hold-out: scan i is held out when floor(i / block_size) mod every == every - 1.");
}

}  // namespace sfgmp::python
