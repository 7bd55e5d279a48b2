/// \file tree_points.cpp
/// \brief OctoMap trees to labelled 3D points and their summary (see import.hpp).

#include "import_detail.hpp"

#include "sfgmp/memory_budget.hpp"
#include "sfgmp/octomap/import.hpp"
#include "sfgmp/random.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace sfgmp::octomap {
namespace {

using detail::fail;

// --- leaves to points ---------------------------------------------------------------------

// Index range [first, last) of voxel centres lo + (j + 0.5) res, j < k, inside [cropLo, cropHi].
void axisRange(double lo, double res, std::int64_t k, double cropLo, double cropHi,
               std::int64_t& first, std::int64_t& last) {
  const double a = std::ceil((cropLo - lo) / res - 0.5);
  const double b = std::floor((cropHi - lo) / res - 0.5) + 1;
  first = static_cast<std::int64_t>(std::clamp(a, 0.0, static_cast<double>(k)));
  last = static_cast<std::int64_t>(std::clamp(b, 0.0, static_cast<double>(k)));
  if (last < first) last = first;
}

// Visits the candidate points of every leaf: visit(label, centre, leafMin, voxel, k, ranges).
template <class Tree, class Visit>
void forEachLeafBlock(const Tree& tree, const OctomapImportOptions& o, Visit&& visit) {
  const double res = tree.getResolution();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const int label = tree.isNodeOccupied(*it) ? 1 : 0;
    const double size = it.getSize();
    const auto c = it.getCoordinate();
    const Vec<3> centre(c.x(), c.y(), c.z());
    std::int64_t k = 1;
    double voxel = size;
    if (o.subdividePruned) {
      k = std::max<std::int64_t>(1, std::llround(size / res));
      voxel = size / static_cast<double>(k);
    }
    const Vec<3> lo = centre - Vec<3>::Constant(size / 2);
    std::array<std::int64_t, 3> first{}, last{};
    for (int d = 0; d < 3; ++d) {
      if (o.crop)
        axisRange(lo[d], voxel, k, o.crop->lo[d], o.crop->hi[d], first[static_cast<std::size_t>(d)],
                  last[static_cast<std::size_t>(d)]);
      else
        first[static_cast<std::size_t>(d)] = 0, last[static_cast<std::size_t>(d)] = k;
    }
    visit(label, lo, voxel, first, last);
  }
}

template <class Tree>
LabelledPoints<3> treeToPoints(const Tree& tree, const OctomapImportOptions& o,
                               const std::string& path) {
  // Pass 1: candidate counts per class.
  std::array<std::uint64_t, 2> candidates{0, 0};
  forEachLeafBlock(tree, o,
                   [&](int label, const Vec<3>&, double, const auto& first, const auto& last) {
                     std::uint64_t n = 1;
                     for (int d = 0; d < 3; ++d)
                       n *= static_cast<std::uint64_t>(last[static_cast<std::size_t>(d)] -
                                                       first[static_cast<std::size_t>(d)]);
                     candidates[static_cast<std::size_t>(label)] += n;
                   });
  const std::uint64_t total = candidates[0] + candidates[1];
  if (total > static_cast<std::uint64_t>(o.maxCandidates))
    fail(path, "the tree expands to " + std::to_string(total) +
                   " candidate voxels, more than maxCandidates = " +
                   std::to_string(o.maxCandidates) + " (crop it, or turn off subdividePruned)");

  // Kept per class: round(fraction * candidates), then scaled to maxPoints in total.
  const std::array<double, 2> fraction{o.freeFraction, o.occupiedFraction};
  std::array<std::uint64_t, 2> keep{};
  for (std::size_t c = 0; c < 2; ++c)
    keep[c] = std::min<std::uint64_t>(
        candidates[c],
        static_cast<std::uint64_t>(std::llround(fraction[c] * static_cast<double>(candidates[c]))));
  const std::uint64_t kept = keep[0] + keep[1];
  if (o.maxPoints > 0 && kept > static_cast<std::uint64_t>(o.maxPoints)) {
    const double scale = static_cast<double>(o.maxPoints) / static_cast<double>(kept);
    keep[1] = static_cast<std::uint64_t>(std::llround(static_cast<double>(keep[1]) * scale));
    keep[1] = std::min<std::uint64_t>(keep[1], static_cast<std::uint64_t>(o.maxPoints));
    keep[0] = static_cast<std::uint64_t>(o.maxPoints) - keep[1];
  }

  // Pass 2: selection sampling (Knuth's Algorithm S) per class, in leaf order.
  checkMemory(static_cast<double>(keep[0] + keep[1]), 3 * 8 + 2 * 4,
              path + ": " + std::to_string(keep[0] + keep[1]) +
                  " labelled points (set maxPoints, crop the tree or turn off subdividePruned)");
  LabelledPoints<3> out;
  const auto n = static_cast<Eigen::Index>(keep[0] + keep[1]);
  out.points.resize(n, 3);
  out.labels.resize(n);
  out.scan.setConstant(n, -1);
  out.resolution = tree.getResolution();  // the points are leaf (or voxel) centres
  Rng rng = Rng::unmixed(o.seed);
  std::array<std::uint64_t, 2> seen{0, 0}, chosen{0, 0};
  Eigen::Index row = 0;
  forEachLeafBlock(
      tree, o, [&](int label, const Vec<3>& lo, double voxel, const auto& first, const auto& last) {
        const auto c = static_cast<std::size_t>(label);
        for (std::int64_t iz = first[2]; iz < last[2]; ++iz)
          for (std::int64_t iy = first[1]; iy < last[1]; ++iy)
            for (std::int64_t ix = first[0]; ix < last[0]; ++ix) {
              const std::uint64_t left = candidates[c] - seen[c];
              const std::uint64_t need = keep[c] - chosen[c];
              ++seen[c];
              if (need == 0) continue;
              const bool take = need == left || rng.uniform() * static_cast<double>(left) <
                                                    static_cast<double>(need);
              if (!take) continue;
              ++chosen[c];
              out.points(row, 0) = lo[0] + (static_cast<double>(ix) + 0.5) * voxel;
              out.points(row, 1) = lo[1] + (static_cast<double>(iy) + 0.5) * voxel;
              out.points(row, 2) = lo[2] + (static_cast<double>(iz) + 0.5) * voxel;
              out.labels[row] = label;
              ++row;
            }
      });
  if (row != n)
    fail(path,
         "internal error: sampled " + std::to_string(row) + " of " + std::to_string(n) + " points");
  return out;
}

template <class Tree>
OctomapInfo treeInfo(const Tree& tree) {
  OctomapInfo info;
  info.resolution = tree.getResolution();
  info.nodes = static_cast<std::int64_t>(tree.size());
  bool any = false;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    (tree.isNodeOccupied(*it) ? info.occupiedLeaves : info.freeLeaves)++;
    const auto c = it.getCoordinate();
    const Vec<3> centre(c.x(), c.y(), c.z());
    const Vec<3> half = Vec<3>::Constant(it.getSize() / 2);
    if (!any) {
      info.bounds.lo = centre - half;
      info.bounds.hi = centre + half;
      any = true;
    } else {
      info.bounds.lo = info.bounds.lo.cwiseMin(centre - half);
      info.bounds.hi = info.bounds.hi.cwiseMax(centre + half);
    }
  }
  return info;
}

}  // namespace

LabelledPoints<3> octomapToPoints(const std::string& path, const OctomapImportOptions& options) {
  options.validate();
  const detail::LoadedTree tree = detail::loadTree(path);
  return tree.ocTree ? treeToPoints(*tree.ocTree, options, path)
                     : treeToPoints(*tree.colorTree, options, path);
}

OctomapInfo octomapInfo(const std::string& path) {
  const detail::LoadedTree tree = detail::loadTree(path);
  OctomapInfo info = tree.ocTree ? treeInfo(*tree.ocTree) : treeInfo(*tree.colorTree);
  info.treeType = tree.id;
  return info;
}

}  // namespace sfgmp::octomap
