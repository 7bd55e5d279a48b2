#pragma once
/// \file raycast.hpp
/// \brief Ray casting through a continuous occupancy field: where a ray first reaches an
/// occupancy threshold (a simulated range sensor on a Hilbert map, visibility checks).

#include "sfgmp/occupancy_field.hpp"

#include <vector>

namespace sfgmp {

/// \brief How castRay marches along a ray.
struct RayCastOptions {
  double threshold = 0.5;  ///< the ray stops where p(x) first reaches this
  double maxRange = 10.0;  ///< longest range looked at (m)
  /// Marching step (m); 0: half the field's resolution(). Never more than resolution(): a
  /// continuous field varies on that scale, so a step of at most it cannot jump over an
  /// obstacle at least resolution() thick (thinner ones can be missed; that is the price of
  /// sampling a field that has no cells).
  double step = 0.0;
  double tolerance = 1e-4;  ///< bisection ends when the bracket is shorter than this (m)

  /// \brief Throws InvalidArgument naming the first option out of range.
  void validate() const;
};

/// \brief Where a ray ended.
struct RayHit {
  bool hit = false;  ///< p reached the threshold within maxRange and the field's bounds
  /// Distance from the origin (m): to the crossing when hit (within tolerance); otherwise
  /// maxRange, or the distance at which the ray left the field's bounds when that is shorter.
  double range = 0.0;
};

/// \brief The first crossing of options.threshold along origin + r direction, r in
/// [0, maxRange]: marches in steps of at most resolution() until p >= threshold, then bisects
/// the last step down to options.tolerance. A ray whose origin already has p >= threshold hits
/// at range 0. `direction` need not be unit length (it is normalised); outside the field's
/// bounds space is unknown and the ray ends there without a hit. Throws InvalidArgument on a
/// non-finite origin, a zero or non-finite direction, or bad options.
template <int D>
RayHit castRay(const OccupancyField<D>& field, const Vec<D>& origin, const Vec<D>& direction,
               const RayCastOptions& options = {});

/// \brief castRay for every row of `directions` (N x D) from one origin, into `hits` (resized
/// to N); parallel over rays.
template <int D>
void castRays(const OccupancyField<D>& field, const Vec<D>& origin,
              const Eigen::Ref<const PointSet<D>>& directions, const RayCastOptions& options,
              std::vector<RayHit>& hits);

extern template RayHit castRay<2>(const OccupancyField<2>&, const Vec<2>&, const Vec<2>&,
                                  const RayCastOptions&);
extern template RayHit castRay<3>(const OccupancyField<3>&, const Vec<3>&, const Vec<3>&,
                                  const RayCastOptions&);
extern template void castRays<2>(const OccupancyField<2>&, const Vec<2>&,
                                 const Eigen::Ref<const PointSet<2>>&, const RayCastOptions&,
                                 std::vector<RayHit>&);
extern template void castRays<3>(const OccupancyField<3>&, const Vec<3>&,
                                 const Eigen::Ref<const PointSet<3>>&, const RayCastOptions&,
                                 std::vector<RayHit>&);

}  // namespace sfgmp
