/// \file bind_io.cpp
/// \brief Bindings of sfgmp/io: map files (.hmap), dataset files (native .hds and CSV) and the
/// CARMEN log reader. Missing / unreadable / unwritable files raise OSError; malformed content
/// raises sfgmp.FormatError (a ValueError) naming the file (and line).

#include "bind_common.hpp"
#include "bind_options.hpp"
#include "bind_modules.hpp"
#include "map_guard.hpp"

#include "sfgmp/io/carmen.hpp"
#include "sfgmp/io/dataset_file.hpp"
#include "sfgmp/io/map_file.hpp"
#include "sfgmp/io/paths.hpp"

namespace sfgmp::python {

namespace {

constexpr const char* kFileErrors = R"doc(
Raises
------
OSError
    When the file is missing (FileNotFoundError), a directory, or not readable.
sfgmp.FormatError
    (a ValueError) When the content is malformed: truncated, corrupt (checksum), another
    format, version or dimension. The message names the file.
)doc";

template <int D>
void addMapFileMethods(py::module_& m) {
  using Map = GuardedHilbertMap<D>;
  auto cls = py::reinterpret_borrow<py::class_<Map>>(m.attr(dimName("HilbertMap", D).c_str()));
  cls.def(
      "save",
      [](const Map& map, PathLike path) {
        const std::string p = toPath(path);
        withFile(p, FileAccess::Write, [&] {  // runs with the GIL released
          const ReadLock lock(map);
          io::saveMap<D>(map, p);
        });
      },
      py::arg("path"),
      R"doc(Writes the map to a versioned, checksummed binary file (.hmap), atomically (a
temporary file in the same folder, then a rename: an existing file is never left half-written).

Raises
------
OSError
    When the file cannot be written (missing folder, permissions, disk full).
)doc");
  const std::string loadDoc =
      std::string("Reads a map written by save(); it must be ") + std::to_string(D) +
      "D (sfgmp.load_map reads either).\n" + kFileErrors;
  cls.def_static(
      "load",
      [](PathLike path) {
        const std::string p = inputPath(path);
        return withFile(p, FileAccess::Read, [&] { return Map(io::loadMapAs<D>(p)); });
      },
      py::arg("path"), loadDoc.c_str());
  // Pickling (python/sfgmp/_estimator.py): a fitted map travels as its .hmap bytes.
  cls.def(
      "_to_bytes",
      [](const Map& map) {
        std::string bytes;
        {
          py::gil_scoped_release release;
          const ReadLock lock(map);
          bytes = io::encodeMap<D>(map);
        }
        return py::bytes(bytes);
      },
      "The bytes of the map's .hmap file (what save() writes).");
  py::object formatError = m.attr("FormatError");
  cls.def(
      "_load_bytes",
      [formatError](Map& map, const py::bytes& data) {
        const std::string bytes = data;
        try {
          py::gil_scoped_release release;
          HilbertMap<D> decoded = io::decodeMapAs<D>(bytes, "pickled HilbertMap");
          const WriteLock lock(map);
          map.replace(std::move(decoded));
        } catch (const std::invalid_argument&) {
          throw;
        } catch (const std::runtime_error& e) {
          PyErr_SetString(formatError.ptr(), e.what());
          throw py::error_already_set();
        }
      },
      py::arg("data"), "Becomes the map whose .hmap file bytes are `data` (unpickling).");
}

template <int D>
void addDatasetFileMethods(py::module_& m) {
  using Data = LabelledPoints<D>;
  auto cls = py::reinterpret_borrow<py::class_<Data>>(m.attr(dimName("Dataset", D).c_str()));
  cls.def(
      "save",
      [](const Data& data, PathLike path) {
        const std::string p = toPath(path);
        withFile(p, FileAccess::Write, [&] { io::saveDataset<D>(data, p); });
      },
      py::arg("path"),
      "Writes the dataset atomically: CSV (header x,y[,z],label,scan) when the path ends in "
      ".csv, else the native binary format (.hds). OSError when it cannot be written.");
  const std::string loadDoc =
      std::string("Loads a ") + std::to_string(D) +
      "D dataset, native (.hds) or CSV (header naming x, y[, z], label and optionally scan; "
      "label 1 = occupied, 0 or -1 = free).\n" + kFileErrors;
  cls.def_static(
      "load",
      [](PathLike path) {
        const std::string p = inputPath(path);
        return withFile(p, FileAccess::Read, [&] { return io::loadDataset<D>(p); });
      },
      py::arg("path"), loadDoc.c_str());
}

}  // namespace

void bindIo(py::module_& m) {
  addMapFileMethods<2>(m);
  addMapFileMethods<3>(m);
  addDatasetFileMethods<2>(m);
  addDatasetFileMethods<3>(m);

  m.def(
      "load_map",
      [](PathLike path) -> py::object {
        const std::string p = inputPath(path);
        io::MapFile file = withFile(p, FileAccess::Read, [&] { return io::loadMap(p); });
        if (file.dimension == 2) return py::cast(GuardedHilbertMap<2>(std::move(*file.map2)));
        return py::cast(GuardedHilbertMap<3>(std::move(*file.map3)));
      },
      py::arg("path"),
      (std::string("Reads a map file written by HilbertMapND.save: a HilbertMap2D or HilbertMap3D, "
                   "as the file says.\n") + kFileErrors).c_str());

  m.def(
      "data_dir",
      [](const std::optional<PathLike>& explicitDir) {
        return io::dataDir(explicitDir ? toPath(*explicitDir, "explicit_dir") : std::string());
      },
      py::arg("explicit_dir") = py::none(),
      R"doc(The dataset directory, found as every sfgmp tool finds it: `explicit_dir` when given,
else $SFGMP_DATA when set, else ../shared/datasets beside the source tree sfgmp was built from
(when it exists), else ../shared/datasets relative to the working directory (a str; the folder
need not exist).)doc");
  m.def(
      "dataset_dimension",
      [](PathLike path) {
        const std::string p = inputPath(path);
        return withFile(p, FileAccess::Read, [&] { return io::datasetDimension(p); });
      },
      py::arg("path"), "The dimension (2 or 3) of a dataset file (native or CSV).");
  m.def(
      "load_dataset",
      [](PathLike path) -> py::object {
        const std::string p = inputPath(path);
        const int dim = withFile(p, FileAccess::Read, [&] { return io::datasetDimension(p); });
        if (dim == 2)
          return py::cast(withFile(p, FileAccess::Read, [&] { return io::loadDataset<2>(p); }));
        return py::cast(withFile(p, FileAccess::Read, [&] { return io::loadDataset<3>(p); }));
      },
      py::arg("path"),
      (std::string("Loads a dataset file (native .hds or CSV) as a Dataset2D or Dataset3D, as "
                   "the file says.\n") + kFileErrors).c_str());

  bindOptions<io::CarmenOptions>(m, "CarmenOptions",
                                 R"doc(How a CARMEN log is read (FLASER, ROBOTLASER1, PARAM; other messages skipped).

FLASER beam i points at theta - F / 2 + i * F / n with F the field of view (fov_degrees, else
the log's PARAM, else 180 degrees); a range >= the max range (max_range, else the log's, else
default_max_range) means no return. Intel-Lab (180 beams, no PARAM, 81.83 = no return) reads
correctly with the defaults.)doc");

  py::class_<io::CarmenLog>(m, "CarmenLog", "The scans of a CARMEN log and what was skipped.")
      .def_readonly("scans", &io::CarmenLog::scans,
                    "FLASER / ROBOTLASER1 scans in log order (list of LaserScan; a copy)",
                    py::return_value_policy::copy)
      .def_readonly("scan_lines", &io::CarmenLog::scanLines,
                    "1-based line number of each scan (list of int)", py::return_value_policy::copy)
      .def_readonly("skipped_lines", &io::CarmenLog::skippedLines,
                    "blank, comment and ignored-message lines")
      .def_readonly("malformed_lines", &io::CarmenLog::malformedLines,
                    "malformed lines skipped (lenient mode only)")
      .def_readonly("warnings", &io::CarmenLog::warnings,
                    "notes on what was skipped or assumed (list of str)",
                    py::return_value_policy::copy)
      .def_readonly("params", &io::CarmenLog::params, "last value of every PARAM seen (dict)",
                    py::return_value_policy::copy)
      .def("__len__", [](const io::CarmenLog& log) { return log.scans.size(); },
           "Number of scans.")
      .def(
          "to_dataset",
          [](const io::CarmenLog& log, const std::optional<ScanSamplingOptions>& options) {
            py::gil_scoped_release release;
            return scansToPoints(log.scans, options.value_or(ScanSamplingOptions{}));
          },
          py::arg("options") = py::none(),
          "scans_to_points(log.scans, options): the labelled points of every scan (Dataset2D).")
      .def("__repr__", [](const io::CarmenLog& log) {
        return "CarmenLog(scans=" + std::to_string(log.scans.size()) +
               ", skipped_lines=" + std::to_string(log.skippedLines) +
               ", malformed_lines=" + std::to_string(log.malformedLines) + ")";
      });

  m.def(
      "read_carmen_log",
      [](PathLike path, bool lenient, const std::optional<io::CarmenOptions>& options) {
        const std::string p = inputPath(path);
        io::CarmenOptions o = options.value_or(io::CarmenOptions{});
        o.lenient = o.lenient || lenient;
        return withFile(p, FileAccess::Read, [&] { return io::readCarmenLog(p, o); });
      },
      py::arg("path"), py::arg("lenient") = false, py::arg("options") = py::none(),
      "The compiled half of sfgmp.read_carmen_log (python/sfgmp/_keywords.py), which documents "
      "it and also takes the CarmenOptions fields by keyword.");
}

}  // namespace sfgmp::python
