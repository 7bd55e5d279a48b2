#pragma once
/// \file import.hpp
/// \brief Labelled 3D occupancy observations from OctoMap files: trees (.bt, .ot) and raw
/// scan graphs (.graph), for fitting 3D Hilbert maps.
///
/// Files are validated before liboctomap sees them (OctoMap's own readers trust their input:
/// a truncated tree or a garbage count can make them recurse or allocate without bound), so a
/// truncated, corrupt or foreign file throws std::runtime_error naming the path and the problem.

#include "sfgmp/dataset.hpp"
#include "sfgmp/option_table.hpp"

#include <cstdint>
#include <optional>
#include <string>

namespace sfgmp::octomap {

/// \brief How an OctoMap tree becomes labelled points (octomapToPoints).
///
/// Each occupied leaf gives occupied points, each free leaf free points; unknown space gives
/// none. A pruned leaf of edge s stands for (s / resolution)^3 voxels; with subdividePruned each
/// of those voxels is a candidate point at its centre (so big free regions are sampled in
/// proportion to their volume), otherwise the leaf gives one candidate at its centre. A
/// candidate is kept with probability occupiedFraction / freeFraction (seeded Bernoulli draws;
/// with fraction 1 no random numbers are used), then, when more than maxPoints remain, a seeded
/// uniform subsample of exactly maxPoints is kept. Points come out in the tree's leaf order.
/// Fields: OptionTable<octomap::OctomapImportOptions> below.
struct OctomapImportOptions {
  bool subdividePruned = true;
  double occupiedFraction = 1.0;
  double freeFraction = 1.0;
  std::int64_t maxPoints = 0;
  std::optional<Box<3>> crop;
  std::uint64_t seed = 0;
  std::int64_t maxCandidates = 200'000'000;

  /// \brief Throws InvalidArgument naming the first option out of range.
  void validate() const;
};

/// \brief Summary of a tree file, from its header and a pass over its leaves.
struct OctomapInfo {
  std::string treeType;    ///< "OcTree" or "ColorOcTree"
  double resolution = 0;   ///< leaf edge at full depth (m)
  std::int64_t nodes = 0;  ///< nodes in the tree
  std::int64_t occupiedLeaves = 0;
  std::int64_t freeLeaves = 0;
  Box<3> bounds;  ///< bounding box of all known leaves (m)
};

/// \brief Reads the tree at `path` (.bt binary or .ot full format, OcTree or ColorOcTree) and
/// turns its leaves into labelled points (scan id -1, resolution the tree's), see
/// OctomapImportOptions.
LabelledPoints<3> octomapToPoints(const std::string& path,
                                  const OctomapImportOptions& options = {});

/// \brief Reads the tree at `path` and summarises it.
OctomapInfo octomapInfo(const std::string& path);

/// \brief How a raw scan graph becomes labelled points (scanGraphToPoints).
///
/// Scan s (0-based, file order) gets scan id s. Its points are in the sensor frame and are
/// moved into the world by the node's pose; the sensor origin is the pose's translation. Each
/// end point at range d <= maxRange (0: no limit) is an occupied point; free points are drawn
/// along its ray at s + r u, r ~ U(0, d - freeMargin), their number max(1, floor(d * freePerMetre))
/// (the same scheme as sfgmp::scansToPoints). Points farther than maxRange are dropped.
/// Fields: OptionTable<octomap::ScanGraphImportOptions> below.
struct ScanGraphImportOptions {
  double maxRange = 0.0;
  double freePerMetre = 0.5;
  double freeMargin = 0.0;
  std::optional<Box<3>> crop;
  std::uint64_t seed = 0;

  /// \brief Throws InvalidArgument naming the first option out of range.
  void validate() const;
};

}  // namespace sfgmp::octomap

namespace sfgmp {

/// \brief The fields of octomap::OctomapImportOptions.
template <>
struct OptionTable<octomap::OctomapImportOptions> {
  static constexpr const char* name = "OctomapImportOptions";
  template <class V>
  static void visit(V&& v) {
    using O = octomap::OctomapImportOptions;
    v(field("subdividePruned", &O::subdividePruned, "",
            "sample pruned leaves per voxel (volume-proportional)"));
    v(field("occupiedFraction", &O::occupiedFraction, "",
            "probability of keeping each occupied candidate")
          .inRange(0, 1));
    v(field("freeFraction", &O::freeFraction, "", "probability of keeping each free candidate")
          .inRange(0, 1));
    v(field("maxPoints", &O::maxPoints, "", "cap on the number of points; 0: no cap")
          .nonNegative());
    v(field("crop", &O::crop, "m", "keep only candidates inside this box; none: all"));
    v(field("seed", &O::seed, "", "seeds every random choice"));
    v(field("maxCandidates", &O::maxCandidates, "",
            "refuse trees that expand beyond this many voxels")
          .positive());
  }
};

/// \brief The fields of octomap::ScanGraphImportOptions.
template <>
struct OptionTable<octomap::ScanGraphImportOptions> {
  static constexpr const char* name = "ScanGraphImportOptions";
  template <class V>
  static void visit(V&& v) {
    using O = octomap::ScanGraphImportOptions;
    v(field("maxRange", &O::maxRange, "m",
            "drop end points farther than this from the sensor; 0: none")
          .nonNegative());
    v(field("freePerMetre", &O::freePerMetre, "1/m",
            "free samples per metre of ray; at least one per ray")
          .nonNegative());
    v(field("freeMargin", &O::freeMargin, "m",
            "keep free samples at least this far before the end point")
          .nonNegative());
    v(field("crop", &O::crop, "m", "keep only points inside this box; none: all"));
    v(field("seed", &O::seed, "", "seeds the free-point sampler"));
  }
};

}  // namespace sfgmp

namespace sfgmp::octomap {

inline void OctomapImportOptions::validate() const { validateFields(*this); }
inline void ScanGraphImportOptions::validate() const { validateFields(*this); }

/// \brief Reads an OctoMap binary ScanGraph (e.g. spherical_scan.graph) and turns its scans into
/// labelled points, see ScanGraphImportOptions.
LabelledPoints<3> scanGraphToPoints(const std::string& path,
                                    const ScanGraphImportOptions& options = {});

}  // namespace sfgmp::octomap
