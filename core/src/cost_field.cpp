/// \file cost_field.cpp
/// \brief The distance-based cost field of Eq. (19).

#include "sfgmp/cost_field.hpp"

#include <cmath>

namespace sfgmp {

template <int D>
DistanceCostField<D>::DistanceCostField(World<D> world, const CostFieldOptions& options)
    : world_(std::move(world)), options_(options) {
  world_.validate();
  validateFields(options_);
  resolution_ = options_.resolution > 0 ? options_.resolution : 0.25 * options_.epsilon;
}

template <int D>
double DistanceCostField<D>::cost(double d, double epsilon, double* derivative) {
  // Eq. (19).
  if (d < 0) {
    if (derivative) *derivative = -1.0;
    return -d + 0.5 * epsilon;
  }
  if (d <= epsilon) {
    if (derivative) *derivative = (d - epsilon) / epsilon;
    return (d - epsilon) * (d - epsilon) / (2.0 * epsilon);
  }
  if (derivative) *derivative = 0.0;
  return 0.0;
}

template <int D>
double DistanceCostField<D>::occupancy(const Point& x) const {
  return cost(world_.signedDistance(x), options_.epsilon);
}

template <int D>
double DistanceCostField<D>::occupancy(const Point& x, Point& gradient) const {
  Point g;
  const double d = world_.signedDistance(x, g);
  double dc = 0;
  const double c = cost(d, options_.epsilon, &dc);
  gradient = dc * g;
  return c;
}

template class DistanceCostField<2>;
template class DistanceCostField<3>;

}  // namespace sfgmp
