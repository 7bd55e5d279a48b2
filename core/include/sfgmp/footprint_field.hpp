#pragma once
/// \file footprint_field.hpp
/// \brief The occupancy a robot body meets: the field seen through a footprint, so that a
/// planner or a collision check for a point applies to the whole body.

#include "sfgmp/occupancy_field.hpp"

#include <vector>

namespace sfgmp {

/// \brief q(x) = max over body points u of p(x + u): the largest occupancy under a robot whose
/// reference point is at x (a configuration-space field for a robot that does not turn, or a
/// disc, which looks the same at any heading).
///
/// The gradient is that of the body point attaining the maximum (a subgradient where several
/// tie). Bounds and resolution are the wrapped field's. Body points on the boundary of a convex
/// footprint suffice for a body that moves continuously from free space (an obstacle must cross
/// the boundary first), provided they are no farther apart than the field's resolution.
template <int D>
class FootprintField final : public OccupancyField<D> {
 public:
  using Point = Vec<D>;

  /// \brief `field` (kept by reference: it must outlive this) seen through `body` (offsets, m).
  /// Throws InvalidArgument on an empty or non-finite body.
  FootprintField(const OccupancyField<D>& field, std::vector<Point> body);

  double occupancy(const Point& x) const override;
  double occupancy(const Point& x, Point& gradient) const override;
  using OccupancyField<D>::occupancyBatch;
  Box<D> bounds() const override { return field_.bounds(); }
  double resolution() const override { return field_.resolution(); }
  /// \brief Follows the wrapped field's revision; equal for equal bodies over the same field
  /// (so caches keyed on it survive a new FootprintField per query).
  std::uint64_t revision() const override;
  /// \brief The wrapped field and the body (see OccupancyField::footprintBase).
  const OccupancyField<D>* footprintBase(std::vector<Point>* body) const override;

  /// \brief The body points.
  const std::vector<Point>& body() const { return body_; }
  /// \brief The wrapped field.
  const OccupancyField<D>& field() const { return field_; }

 private:
  const OccupancyField<D>& field_;
  std::vector<Point> body_;
};

/// \brief A disc (D = 2) or ball (D = 3) of `radius` (m) as body points: its centre and points
/// on its boundary at most `spacing` (m) apart (discFootprint with enough points).
template <int D>
std::vector<Vec<D>> discBody(double radius, double spacing);

extern template class FootprintField<2>;
extern template class FootprintField<3>;

}  // namespace sfgmp
