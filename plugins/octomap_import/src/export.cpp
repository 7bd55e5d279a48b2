/// \file export.cpp
/// \brief A 3D Hilbert map as an OctoMap OcTree (see export.hpp).

#include "sfgmp/octomap/export.hpp"

#include "sfgmp/io/atomic_file.hpp"
#include "sfgmp/memory_budget.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <vector>

namespace sfgmp::octomap {
namespace {

// Heap per written leaf: the node (value + children pointer) and its share of the parents'
// child arrays (8 pointers per inner node; at most one inner node per leaf in sparse trees).
constexpr double kBytesPerLeaf = 16.0 + 64.0;

std::string lowerExtension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  for (auto& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

}  // namespace

void OctomapExportOptions::validate() const { validateFields(*this); }

std::string encodeOcTree(const HilbertMap<3>& map, bool binary,
                         const OctomapExportOptions& options, OctomapExportReport* report) {
  options.validate();
  const double resolution = options.resolution > 0 ? options.resolution : map.resolution();
  if (!(resolution > 0) || !std::isfinite(resolution))
    throw InvalidArgument("export: the map's resolution " + std::to_string(resolution) +
                          " is not a valid leaf edge; give a resolution");
  ::octomap::OcTree tree(resolution);
  // The tree's clamping thresholds bound what setNodeValue stores: open them to the log-odds
  // range we write, so that every leaf keeps the map's value.
  const double pMax = 1.0 / (1.0 + std::exp(-kMaxLogOdds));
  tree.setClampingThresMax(pMax);
  tree.setClampingThresMin(1.0 - pMax);

  const Box<3> bounds = map.bounds();
  ::octomap::OcTreeKey lo, hi;
  if (!tree.coordToKeyChecked(bounds.lo[0], bounds.lo[1], bounds.lo[2], lo) ||
      !tree.coordToKeyChecked(bounds.hi[0], bounds.hi[1], bounds.hi[2], hi))
    throw InvalidArgument("export: the map's bounds exceed what an OcTree of resolution " +
                          std::to_string(resolution) + " m can address (+-" +
                          std::to_string(32768 * resolution) + " m); give a coarser resolution");
  std::int64_t n[3];
  for (int a = 0; a < 3; ++a) n[a] = static_cast<std::int64_t>(hi[a]) - lo[a] + 1;
  const double leaves = static_cast<double>(n[0]) * static_cast<double>(n[1]) * static_cast<double>(n[2]);
  checkMemory(leaves, kBytesPerLeaf,
              "export: " + std::to_string(n[0]) + " x " + std::to_string(n[1]) + " x " +
                  std::to_string(n[2]) + " leaves at resolution " + std::to_string(resolution) +
                  " m (give a coarser --resolution)");

  OctomapExportReport r;
  r.resolution = resolution;
  r.gridLeaves = static_cast<std::int64_t>(leaves);
  r.binary = binary;
  for (int a = 0; a < 3; ++a) {
    r.bounds.lo[a] = tree.keyToCoord(lo[a]) - 0.5 * resolution;
    r.bounds.hi[a] = tree.keyToCoord(hi[a]) + 0.5 * resolution;
  }
  // |p - 0.5| <= band  <=>  |z| <= logit(0.5 + band); band 0 keeps every leaf off the prior.
  const double zBand = options.unknownBand > 0
                           ? std::log((0.5 + options.unknownBand) / (0.5 - options.unknownBand))
                           : 0.0;
  // One slab of constant x key at a time: its logits in parallel, then into the tree in key
  // order (the tree is not thread-safe).
  const std::int64_t slab = n[1] * n[2];
  std::vector<double> z(static_cast<std::size_t>(slab));
  for (std::int64_t i = 0; i < n[0]; ++i) {
    const auto kx = static_cast<::octomap::key_type>(lo[0] + i);
    const double x = tree.keyToCoord(kx);
#pragma omp parallel for schedule(static)
    for (std::int64_t jk = 0; jk < slab; ++jk) {
      const auto ky = static_cast<::octomap::key_type>(lo[1] + jk / n[2]);
      const auto kz = static_cast<::octomap::key_type>(lo[2] + jk % n[2]);
      const Vec<3> c(x, tree.keyToCoord(ky), tree.keyToCoord(kz));
      z[static_cast<std::size_t>(jk)] = map.logit(c);
    }
    for (std::int64_t jk = 0; jk < slab; ++jk) {
      const double v = z[static_cast<std::size_t>(jk)];
      if (std::abs(v) <= zBand) {
        ++r.unknownLeaves;
        continue;
      }
      const ::octomap::OcTreeKey key(kx, static_cast<::octomap::key_type>(lo[1] + jk / n[2]),
                                     static_cast<::octomap::key_type>(lo[2] + jk % n[2]));
      tree.setNodeValue(key, static_cast<float>(std::clamp(v, -kMaxLogOdds, kMaxLogOdds)), true);
      ++(v >= 0 ? r.occupiedLeaves : r.freeLeaves);
    }
  }
  tree.updateInnerOccupancy();
  std::ostringstream out(std::ios::binary);
  const bool ok = binary ? tree.writeBinary(out) : tree.write(out);
  if (!ok) throw std::runtime_error("export: liboctomap failed to encode the tree");
  r.treeNodes = static_cast<std::int64_t>(tree.size());
  if (report) *report = r;
  return std::move(out).str();
}

OctomapExportReport exportOcTree(const HilbertMap<3>& map, const std::string& path,
                                 const OctomapExportOptions& options) {
  const std::string ext = lowerExtension(path);
  if (ext != ".bt" && ext != ".ot")
    throw InvalidArgument("export: '" + path +
                          "': the output must end in .bt (binary, occupied / free) or .ot "
                          "(full, log-odds per leaf)");
  OctomapExportReport report;
  const std::string bytes = encodeOcTree(map, ext == ".bt", options, &report);
  io::writeFileAtomic(path, bytes);
  return report;
}

}  // namespace sfgmp::octomap
