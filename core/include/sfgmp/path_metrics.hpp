#pragma once
/// \file path_metrics.hpp
/// \brief The figures every planner is judged by (the paper's Table I), one implementation.

#include "sfgmp/occupancy_field.hpp"
#include "sfgmp/option_table.hpp"

#include <functional>
#include <limits>

namespace sfgmp {

/// \brief Signed distance to the nearest obstacle boundary (m, negative inside), when geometry
/// is known (simulated worlds).
template <int D>
using SignedDistance = std::function<double(const Vec<D>&)>;

/// \brief How a path is measured (fields: OptionTable<PathMetricsOptions>).
struct PathMetricsOptions {
  double spacing = 0.0;
  double successThreshold = 0.5;
  double endpointTolerance = 1e-3;
};

/// \brief The fields of PathMetricsOptions.
template <>
struct OptionTable<PathMetricsOptions> {
  static constexpr const char* name = "PathMetricsOptions";
  template <class V>
  static void visit(V&& v) {
    using O = PathMetricsOptions;
    v(field("spacing", &O::spacing, "m",
            "sampling spacing along the path; 0: min(0.02, resolution / 2) of the field")
          .nonNegative());
    v(field("successThreshold", &O::successThreshold, "",
            "success needs the max occupancy along the path below this")
          .inLeftOpenRange(0, 1));
    v(field("endpointTolerance", &O::endpointTolerance, "m",
            "success needs the ends within this of start and goal")
          .nonNegative());
  }
};

/// \brief Figures of one path.
struct PathMetrics {
  double maxOccupancy = 0;  ///< max of p(x) over the densely sampled path
  double length = 0;        ///< polyline length (m)
  bool success = false;     ///< maxOccupancy < threshold and endpoints at start and goal
  double startError = 0;    ///< distance of the first vertex to the start (m)
  double goalError = 0;     ///< distance of the last vertex to the goal (m)
  /// Minimum signed distance to obstacles along the path (m); NaN when geometry is unknown.
  double minClearance = std::numeric_limits<double>::quiet_NaN();
  long samples = 0;         ///< number of points at which the field was queried
};

/// \brief The polyline resampled so that consecutive points are at most `spacing` apart
/// (vertices kept).
template <int D>
PointSet<D> densify(const PointSet<D>& polyline, double spacing);

/// \brief Polyline length (m).
template <int D>
double pathLength(const PointSet<D>& polyline);

/// \brief Measures a polyline path (N x D, N >= 2) on a field. Throws InvalidArgument on an
/// empty path, non-finite coordinates or a non-positive spacing.
template <int D>
PathMetrics evaluatePath(const OccupancyField<D>& field, const PointSet<D>& polyline,
                         const Vec<D>& start, const Vec<D>& goal,
                         const PathMetricsOptions& options = {},
                         const SignedDistance<D>& signedDistance = {});

}  // namespace sfgmp
