#pragma once
/// \file cost_field.hpp
/// \brief The precomputed distance-based cost field of the paper's Eq. (19) (after CHOMP,
/// Ratliff et al. 2009), for worlds with known geometry, as an OccupancyField.

#include "sfgmp/occupancy_field.hpp"
#include "sfgmp/option_table.hpp"
#include "sfgmp/world.hpp"

namespace sfgmp {

/// \brief Options of DistanceCostField.
struct CostFieldOptions {
  double epsilon = 0.5;
  double resolution = 0.0;
};

/// \brief The fields of CostFieldOptions.
template <>
struct OptionTable<CostFieldOptions> {
  static constexpr const char* name = "CostFieldOptions";
  template <class V>
  static void visit(V&& v) {
    v(field("epsilon", &CostFieldOptions::epsilon, "m", "the safety buffer epsilon of Eq. (19)")
          .positive());
    v(field("resolution", &CostFieldOptions::resolution, "m",
            "resolution() reported to planners and metrics; 0: epsilon / 4")
          .nonNegative());
  }
};

/// \brief c(x) from the signed distance d(x) (Eq. (19)):
///   c = -d + epsilon / 2           for d < 0,
///   c = (d - epsilon)^2 / (2 eps)  for 0 <= d <= epsilon,
///   c = 0                          otherwise;
/// continuously differentiable, gradient c'(d) grad d in closed form. The values are a cost,
/// not a probability: they exceed 1 deep inside obstacles.
template <int D>
class DistanceCostField final : public OccupancyField<D> {
 public:
  using Point = Vec<D>;

  /// \brief The cost field of `world` (copied). Throws InvalidArgument on epsilon <= 0.
  explicit DistanceCostField(World<D> world, const CostFieldOptions& options = {});

  double occupancy(const Point& x) const override;
  double occupancy(const Point& x, Point& gradient) const override;
  using OccupancyField<D>::occupancyBatch;
  Box<D> bounds() const override { return world_.bounds; }
  double resolution() const override { return resolution_; }

  /// \brief c as a function of the signed distance d (Eq. (19)); writes dc/dd when given.
  static double cost(double d, double epsilon, double* derivative = nullptr);
  /// \brief The world.
  const World<D>& world() const { return world_; }
  /// \brief The options.
  const CostFieldOptions& options() const { return options_; }

 private:
  World<D> world_;
  CostFieldOptions options_;
  double resolution_;
};

extern template class DistanceCostField<2>;
extern template class DistanceCostField<3>;

}  // namespace sfgmp
