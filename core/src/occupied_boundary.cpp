/// \file occupied_boundary.cpp
/// \brief occupiedBoundary: level-set crossings on the edges of a lattice.

#include "sfgmp/occupied_boundary.hpp"

#include "sfgmp/memory_budget.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace sfgmp {
namespace {

constexpr int kBisections = 8;      // a lattice step / 256
constexpr double kLookahead = 3.0;  // field resolutions searched for known free space

}  // namespace

void BoundaryOptions::validate() const {
  validateFields(*this);
  if (freeThreshold > occupiedThreshold)
    throw InvalidArgument("BoundaryOptions::freeThreshold must be <= occupiedThreshold (" +
                          std::to_string(occupiedThreshold) + "), got " +
                          std::to_string(freeThreshold));
}

PointSet<2> occupiedBoundary(const OccupancyField<2>& field, const BoundaryOptions& options) {
  options.validate();
  const double h = options.step > 0 ? options.step : 0.5 * field.resolution();
  if (!(h > 0) || !std::isfinite(h))
    throw InvalidArgument("occupiedBoundary: the field's resolution gives a lattice step of " +
                          std::to_string(h) + " m");
  const Box<2> b = field.bounds();
  if (!b.lo.allFinite() || !b.hi.allFinite() || !(b.hi.array() > b.lo.array()).all())
    throw InvalidArgument("occupiedBoundary: the field's bounds are empty or not finite");
  const double nxd = std::floor((b.hi.x() - b.lo.x()) / h) + 1;
  const double nyd = std::floor((b.hi.y() - b.lo.y()) / h) + 1;
  // Two rows of occupancies at a time, plus the points found (at most two per node).
  checkMemory(4 * nxd, sizeof(double), "occupiedBoundary: lattice rows (step " +
                                           std::to_string(h) + " m)");
  const Eigen::Index nx = static_cast<Eigen::Index>(nxd), ny = static_cast<Eigen::Index>(nyd);
  const double occ = options.occupiedThreshold, free = options.freeThreshold;

  PointSet<2> row(nx, 2);
  for (Eigen::Index i = 0; i < nx; ++i) row(i, 0) = b.lo.x() + static_cast<double>(i) * h;
  Eigen::VectorXd below(nx), current(nx);
  std::vector<Vec<2>> found;
  // The crossing of occ on the edge from a (occupancy pa) to c (pc), one end occupied and the
  // other not; the free side must be known free, at that end or within kLookahead resolutions
  // further on without crossing occupied space (a map blurs its walls over about its resolution). Past the edge of the data p
  // tends to 0.5 from above and never gets below it, so what was never observed gives no
  // boundary.
  const int lookahead = static_cast<int>(std::ceil(kLookahead * field.resolution() / h));
  // (The search stops at occupied space: free space behind another wall does not count.)
  const auto knownFree = [&](const Vec<2>& from, const Vec<2>& step, double pFrom) {
    if (pFrom < free) return true;
    for (int k = 1; k <= lookahead; ++k) {
      const double p = field.occupancy(Vec<2>(from + k * step));
      if (p < free) return true;
      if (p > occ) return false;
    }
    return false;
  };
  const auto edge = [&](const Vec<2>& a, double pa, const Vec<2>& c, double pc) {
    const bool aOccupied = pa > occ, cOccupied = pc > occ;
    if (aOccupied == cOccupied || std::max(pa, pc) <= occ || std::min(pa, pc) >= occ) return;
    const Vec<2>& freeEnd = aOccupied ? c : a;
    const Vec<2>& occupiedEnd = aOccupied ? a : c;
    const double pFree = aOccupied ? pc : pa;
    if (!knownFree(freeEnd, freeEnd - occupiedEnd, pFree)) return;
    // Bisection on the edge, then linear interpolation in the last bracket: the point is on the
    // level set to a fraction of a millimetre whatever the lattice step.
    Vec<2> in = occupiedEnd, out = freeEnd;
    double pIn = aOccupied ? pa : pc, pOut = pFree;
    for (int k = 0; k < kBisections; ++k) {
      const Vec<2> mid = 0.5 * (in + out);
      const double pm = field.occupancy(mid);
      if (pm > occ)
        in = mid, pIn = pm;
      else
        out = mid, pOut = pm;
    }
    const double t = (pIn - occ) / (pIn - pOut);
    found.push_back(in + t * (out - in));
  };
  for (Eigen::Index j = 0; j < ny; ++j) {
    const double y = b.lo.y() + static_cast<double>(j) * h;
    row.col(1).setConstant(y);
    field.occupancyBatch(row, current);
    for (Eigen::Index i = 0; i < nx; ++i) {
      const Vec<2> at(row(i, 0), y);
      if (i + 1 < nx) edge(at, current[i], Vec<2>(row(i + 1, 0), y), current[i + 1]);
      if (j > 0) edge(at, current[i], Vec<2>(row(i, 0), y - h), below[i]);
    }
    std::swap(below, current);
  }
  checkMemory(static_cast<double>(found.size()), 2 * sizeof(double), "occupiedBoundary: points");
  PointSet<2> out(static_cast<Eigen::Index>(found.size()), 2);
  for (std::size_t k = 0; k < found.size(); ++k) out.row(static_cast<Eigen::Index>(k)) = found[k].transpose();
  return out;
}

}  // namespace sfgmp
