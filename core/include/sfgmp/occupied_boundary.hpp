#pragma once
/// \file occupied_boundary.hpp
/// \brief The boundary of the occupied region of a 2D occupancy field as points: what scan
/// matchers (ICP) match laser returns against.

#include "sfgmp/occupancy_field.hpp"

namespace sfgmp {

/// \brief How occupiedBoundary samples the field.
struct BoundaryOptions {
  double step = 0.0;               ///< lattice step (m); 0: half the field's resolution()
  /// The occupied region is p > this. Above 0.5 by default: a wall's returns outweigh the free
  /// samples near it, so a Hilbert map's p = 0.5 contour lies up to a kernel width into free
  /// space, and a higher level set lies closer to where the returns were.
  double occupiedThreshold = 0.7;
  /// A boundary point must face space the field knows to be free (p below this), so that the
  /// edge of what was observed (p -> 0.5 where no data reached) gives none.
  double freeThreshold = 0.3;

  /// \brief Throws InvalidArgument naming the first option out of range.
  void validate() const;
};

/// \brief Points on the level set p = occupiedThreshold that separates the occupied region from
/// known free space: on every edge of a lattice of the given step over field.bounds() whose one
/// end has p > occupiedThreshold and the other p < occupiedThreshold, and whose free side is
/// known free (p < freeThreshold at the free end or within 3 resolution() beyond it along the
/// edge), the point where p
/// crosses occupiedThreshold on the edge (bisection down to step / 256, then linear
/// interpolation). Row-major lattice order (x fastest,
/// horizontal edges before vertical ones at each node), so the result is deterministic.
/// Throws InvalidArgument on bad options, ResourceLimit when the lattice would exceed the memory
/// budget.
PointSet<2> occupiedBoundary(const OccupancyField<2>& field, const BoundaryOptions& options = {});

}  // namespace sfgmp
