/// \file raycast.cpp
/// \brief March-then-bisect ray casting through an occupancy field.

#include "sfgmp/raycast.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace sfgmp {
namespace {

// Distance along the unit ray o + r u at which it leaves `box` (0 when o is outside it).
template <int D>
double exitDistance(const Box<D>& box, const Vec<D>& o, const Vec<D>& u) {
  if (!box.contains(o)) return 0.0;
  double r = std::numeric_limits<double>::infinity();
  for (int k = 0; k < D; ++k) {
    if (u[k] > 0) r = std::min(r, (box.hi[k] - o[k]) / u[k]);
    if (u[k] < 0) r = std::min(r, (box.lo[k] - o[k]) / u[k]);
  }
  return r;
}

}  // namespace

void RayCastOptions::validate() const {
  if (!std::isfinite(threshold))
    throw InvalidArgument("RayCastOptions::threshold must be finite, got " +
                          std::to_string(threshold));
  if (!(maxRange > 0) || !std::isfinite(maxRange))
    throw InvalidArgument("RayCastOptions::maxRange must be positive, got " +
                          std::to_string(maxRange));
  if (!(step >= 0) || !std::isfinite(step))
    throw InvalidArgument("RayCastOptions::step must be >= 0, got " + std::to_string(step));
  if (!(tolerance > 0) || !std::isfinite(tolerance))
    throw InvalidArgument("RayCastOptions::tolerance must be positive, got " +
                          std::to_string(tolerance));
}

template <int D>
RayHit castRay(const OccupancyField<D>& field, const Vec<D>& origin, const Vec<D>& direction,
               const RayCastOptions& options) {
  options.validate();
  if (!origin.allFinite()) throw InvalidArgument("castRay: the origin is not finite");
  const double norm = direction.norm();
  if (!(norm > 0) || !std::isfinite(norm))
    throw InvalidArgument("castRay: the direction must be finite and non-zero");
  const Vec<D> u = direction / norm;
  const double resolution = field.resolution();
  const double step = options.step > 0 ? std::min(options.step, resolution) : 0.5 * resolution;
  const double end = std::min(options.maxRange, exitDistance(field.bounds(), origin, u));

  RayHit out;
  const auto p = [&](double r) { return field.occupancy(Vec<D>(origin + r * u)); };
  if (p(0.0) >= options.threshold) {
    out.hit = true;
    return out;
  }
  double lo = 0.0;  // p(lo) < threshold throughout
  while (lo < end) {
    const double hi = std::min(lo + step, end);
    if (p(hi) >= options.threshold) {
      // The first crossing lies in (lo, hi]: bisect it, keeping p(a) < threshold <= p(b).
      double a = lo, b = hi;
      while (b - a > options.tolerance) {
        const double m = 0.5 * (a + b);
        (p(m) >= options.threshold ? b : a) = m;
      }
      out.hit = true;
      out.range = b;
      return out;
    }
    lo = hi;
  }
  out.range = end;
  return out;
}

template <int D>
void castRays(const OccupancyField<D>& field, const Vec<D>& origin,
              const Eigen::Ref<const PointSet<D>>& directions, const RayCastOptions& options,
              std::vector<RayHit>& hits) {
  options.validate();
  const Eigen::Index n = directions.rows();
  hits.assign(static_cast<std::size_t>(n), RayHit{});
  // Validate up front so that no exception leaves the parallel region.
  if (!origin.allFinite()) throw InvalidArgument("castRays: the origin is not finite");
  for (Eigen::Index i = 0; i < n; ++i) {
    const double norm = directions.row(i).norm();
    if (!(norm > 0) || !std::isfinite(norm))
      throw InvalidArgument("castRays: direction " + std::to_string(i) +
                            " must be finite and non-zero");
  }
#pragma omp parallel for schedule(dynamic, 8) if (n > 16)
  for (Eigen::Index i = 0; i < n; ++i)
    hits[static_cast<std::size_t>(i)] =
        castRay<D>(field, origin, Vec<D>(directions.row(i).transpose()), options);
}

template RayHit castRay<2>(const OccupancyField<2>&, const Vec<2>&, const Vec<2>&,
                           const RayCastOptions&);
template RayHit castRay<3>(const OccupancyField<3>&, const Vec<3>&, const Vec<3>&,
                           const RayCastOptions&);
template void castRays<2>(const OccupancyField<2>&, const Vec<2>&,
                          const Eigen::Ref<const PointSet<2>>&, const RayCastOptions&,
                          std::vector<RayHit>&);
template void castRays<3>(const OccupancyField<3>&, const Vec<3>&,
                          const Eigen::Ref<const PointSet<3>>&, const RayCastOptions&,
                          std::vector<RayHit>&);

}  // namespace sfgmp
