#pragma once
/// \file occupied_boundary.hpp
/// \brief The boundary of the occupied region of a 2D occupancy field as points: what scan
/// matchers (ICP) match laser returns against.

#include "sfgmp/occupancy_field.hpp"
#include "sfgmp/option_table.hpp"

namespace sfgmp {

/// \brief How occupiedBoundary samples the field (fields: OptionTable<BoundaryOptions>).
///
/// The default occupiedThreshold is above 0.5: a wall's returns outweigh the free samples near
/// it, so a Hilbert map's p = 0.5 contour lies up to a kernel width into free space, and a higher
/// level set lies closer to where the returns were. freeThreshold keeps the edge of what was
/// observed (where p tends to 0.5 from above) from giving boundary points.
struct BoundaryOptions {
  double step = 0.0;
  double occupiedThreshold = 0.7;
  double freeThreshold = 0.3;

  /// \brief Throws InvalidArgument naming the first option out of range.
  void validate() const;
};

/// \brief The fields of BoundaryOptions.
template <>
struct OptionTable<BoundaryOptions> {
  static constexpr const char* name = "BoundaryOptions";
  template <class V>
  static void visit(V&& v) {
    using O = BoundaryOptions;
    v(field("step", &O::step, "m", "lattice step; 0: half the field's resolution()")
          .nonNegative());
    v(field("occupiedThreshold", &O::occupiedThreshold, "", "the occupied region is p > this")
          .inOpenRange(0, 1));
    v(field("freeThreshold", &O::freeThreshold, "",
            "a boundary point faces space known free, p below this (<= occupiedThreshold)")
          .inOpenRange(0, 1));
  }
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
