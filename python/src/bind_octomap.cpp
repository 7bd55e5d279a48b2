/// \file bind_octomap.cpp
/// \brief Bindings of plugins/octomap_import (sfgmp/octomap/import.hpp): labelled 3D points from
/// OctoMap trees (.bt / .ot) and scan graphs. Empty without the plugin (sfgmp.HAVE_OCTOMAP is
/// then False).

#include "bind_common.hpp"
#include "bind_modules.hpp"
#include "bind_options.hpp"

#ifdef SFGMP_HAVE_OCTOMAP
#include "sfgmp/octomap/import.hpp"
#endif

namespace sfgmp::python {

#ifdef SFGMP_HAVE_OCTOMAP

void bindOctomap(py::module_& m) {
  using O = octomap::OctomapImportOptions;
  bindOptions<O>(m, "OctomapImportOptions",
                 R"doc(How an OctoMap tree becomes labelled points (octomap_to_points).

Occupied leaves give occupied points, free leaves free points, unknown space none. With
subdivide_pruned a pruned leaf gives one candidate per voxel of the full resolution; each
candidate is kept with probability occupied_fraction / free_fraction (seeded), then at most
max_points are kept (a seeded uniform subsample).)doc");

  py::class_<octomap::OctomapInfo>(m, "OctomapInfo", "Summary of an OctoMap tree file.")
      .def_readonly("tree_type", &octomap::OctomapInfo::treeType, "'OcTree' or 'ColorOcTree'")
      .def_readonly("resolution", &octomap::OctomapInfo::resolution,
                    "leaf edge at full depth (m)")
      .def_readonly("nodes", &octomap::OctomapInfo::nodes, "nodes in the tree")
      .def_readonly("occupied_leaves", &octomap::OctomapInfo::occupiedLeaves, "occupied leaves")
      .def_readonly("free_leaves", &octomap::OctomapInfo::freeLeaves, "free leaves")
      .def_readonly("bounds", &octomap::OctomapInfo::bounds,
                    "bounding box of all known leaves (Box3D, m)")
      .def("__repr__", [](const octomap::OctomapInfo& i) {
        return "OctomapInfo(tree_type='" + i.treeType + "', resolution=" +
               py::cast<std::string>(py::repr(py::float_(i.resolution))) +
               ", nodes=" + std::to_string(i.nodes) + ", occupied_leaves=" +
               std::to_string(i.occupiedLeaves) + ", free_leaves=" +
               std::to_string(i.freeLeaves) + ")";
      });

  using S = octomap::ScanGraphImportOptions;
  bindOptions<S>(m, "ScanGraphImportOptions",
                 "How a raw OctoMap scan graph becomes labelled points (scan_graph_to_points): "
                 "an occupied point per end point, max(1, floor(d * free_per_metre)) free "
                 "points along its ray, as scans_to_points does in 2D.");

  constexpr const char* errors = R"doc(
Raises
------
OSError
    When the file is missing or unreadable.
sfgmp.FormatError
    (a ValueError) When it is truncated, corrupt or not an OctoMap file (checked before
    liboctomap reads it).
)doc";
  m.def(
      "octomap_to_points",
      [](PathLike path, const std::optional<O>& options) {
        const std::string p = inputPath(path);
        const O o = options.value_or(O{});
        return withFile(p, FileAccess::Read, [&] { return octomap::octomapToPoints(p, o); });
      },
      py::arg("path"), py::arg("options") = py::none(),
      (std::string("Reads an OctoMap tree (.bt binary or .ot full format, OcTree or ColorOcTree) "
                   "and turns its leaves into labelled points (Dataset3D, scan ids -1); see "
                   "OctomapImportOptions.\n") + errors).c_str());
  m.def(
      "octomap_info",
      [](PathLike path) {
        const std::string p = inputPath(path);
        return withFile(p, FileAccess::Read, [&] { return octomap::octomapInfo(p); });
      },
      py::arg("path"),
      (std::string("Reads an OctoMap tree and summarises it (OctomapInfo).\n") + errors).c_str());
  m.def(
      "scan_graph_to_points",
      [](PathLike path, const std::optional<S>& options) {
        const std::string p = inputPath(path);
        const S o = options.value_or(S{});
        return withFile(p, FileAccess::Read, [&] { return octomap::scanGraphToPoints(p, o); });
      },
      py::arg("path"), py::arg("options") = py::none(),
      (std::string("Reads an OctoMap binary ScanGraph (e.g. spherical_scan.graph) and turns its "
                   "scans into labelled points (Dataset3D; scan s gets id s); see "
                   "ScanGraphImportOptions.\n") + errors).c_str());
}

#else

void bindOctomap(py::module_&) {}

#endif

}  // namespace sfgmp::python
