#pragma once
/// \file export.hpp
/// \brief A 3D Hilbert map written back as an OctoMap tree (octomap::OcTree), so that octovis,
/// ROS (octomap_server, RViz) and other OctoMap tools can show and use it.
///
/// Every leaf of a regular grid of edge `resolution` (OctoMap's own keys, so leaf centres are
/// OctoMap's) over the map's bounds gets the map's log-odds at its centre,
/// log(p / (1 - p)) = w^T phi(x) (Eq. (2)), clamped to +-kMaxLogOdds; leaves whose occupancy is
/// within `unknownBand` of 0.5 stay unknown (unobserved space, where the map is its prior).
/// A `.ot` file keeps each leaf's log-odds (as a float); a `.bt` file keeps OctoMap's maximum
/// likelihood view only: a leaf is occupied when p >= 0.5, else free (read back, OctoMap gives
/// them its clamping probabilities 0.971 / 0.1192).

#include "sfgmp/hilbert_map.hpp"
#include "sfgmp/option_table.hpp"

#include <cstdint>
#include <string>

namespace sfgmp::octomap {

/// \brief Log-odds beyond +-30 (p within 1e-13 of 0 or 1) are clamped: OctoMap's clamping
/// thresholds are probabilities, which cannot say more.
constexpr double kMaxLogOdds = 30.0;

/// \brief How a Hilbert map becomes an OcTree (exportOcTree). Fields: OptionTable below.
struct OctomapExportOptions {
  double resolution = 0.0;
  double unknownBand = 0.0;

  /// \brief Throws InvalidArgument naming the first option out of range.
  void validate() const;
};

}  // namespace sfgmp::octomap

namespace sfgmp {

/// \brief The fields of OctomapExportOptions: meaning, unit and range.
template <>
struct OptionTable<octomap::OctomapExportOptions> {
  static constexpr const char* name = "OctomapExportOptions";
  template <class V>
  static void visit(V&& v) {
    using O = octomap::OctomapExportOptions;
    v(field("resolution", &O::resolution, "m",
            "leaf edge of the tree (0: the map's resolution, e.g. the sparse feature spacing)")
          .positive()
          .orZero());
    v(field("unknownBand", &O::unknownBand, "",
            "leaves with |p - 0.5| <= this stay unknown (0: only those exactly at the prior)")
          .inRightOpenRange(0, 0.5));
  }
};

}  // namespace sfgmp

namespace sfgmp::octomap {

/// \brief What exportOcTree wrote.
struct OctomapExportReport {
  double resolution = 0;             ///< leaf edge (m)
  std::int64_t gridLeaves = 0;       ///< leaves of the grid over the bounds
  std::int64_t occupiedLeaves = 0;   ///< leaves with p >= 0.5 written
  std::int64_t freeLeaves = 0;       ///< leaves with p < 0.5 written
  std::int64_t unknownLeaves = 0;    ///< leaves left unknown (|p - 0.5| <= unknownBand)
  std::int64_t treeNodes = 0;        ///< nodes of the tree written (after pruning for .bt)
  Box<3> bounds;                     ///< the box the leaves cover (m): the map's bounds, snapped
                                     ///< outwards to the leaf grid
  bool binary = false;               ///< .bt (maximum likelihood) rather than .ot (log-odds)
};

/// \brief The tree as the bytes of a `.bt` (binary = true) or `.ot` file.
std::string encodeOcTree(const HilbertMap<3>& map, bool binary,
                         const OctomapExportOptions& options = {},
                         OctomapExportReport* report = nullptr);

/// \brief Writes the map as an OcTree to `path` (atomically); the format follows the
/// extension, `.bt` or `.ot` (anything else throws InvalidArgument naming the path).
OctomapExportReport exportOcTree(const HilbertMap<3>& map, const std::string& path,
                                 const OctomapExportOptions& options = {});

}  // namespace sfgmp::octomap
