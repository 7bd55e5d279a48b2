/// \file occupancy_field.cpp
/// \brief Default (parallel) batch queries of OccupancyField; its revision stamps.

#include "sfgmp/occupancy_field.hpp"

#include <atomic>

namespace sfgmp {

std::uint64_t detail::nextFieldRevision() noexcept {
  static std::atomic<std::uint64_t> counter{0};
  return counter.fetch_add(1, std::memory_order_relaxed) + 1;
}

template <int D>
void OccupancyField<D>::occupancyBatch(const Eigen::Ref<const PointSet<D>>& x,
                                       Eigen::Ref<Eigen::VectorXd> p) const {
  if (p.size() != x.rows())
    throw InvalidArgument("occupancyBatch: output has " + std::to_string(p.size()) +
                          " entries for " + std::to_string(x.rows()) + " points");
  const Eigen::Index n = x.rows();
#pragma omp parallel for schedule(static) if (n > 256)
  for (Eigen::Index i = 0; i < n; ++i) p[i] = occupancy(Point(x.row(i).transpose()));
}

template <int D>
void OccupancyField<D>::occupancyBatch(const Eigen::Ref<const PointSet<D>>& x,
                                       Eigen::Ref<Eigen::VectorXd> p,
                                       Eigen::Ref<PointSet<D>> gradient) const {
  if (p.size() != x.rows() || gradient.rows() != x.rows())
    throw InvalidArgument("occupancyBatch: outputs have " + std::to_string(p.size()) + " and " +
                          std::to_string(gradient.rows()) + " rows for " +
                          std::to_string(x.rows()) + " points");
  const Eigen::Index n = x.rows();
#pragma omp parallel for schedule(static) if (n > 256)
  for (Eigen::Index i = 0; i < n; ++i) {
    Point g;
    p[i] = occupancy(Point(x.row(i).transpose()), g);
    gradient.row(i) = g.transpose();
  }
}

template class OccupancyField<2>;
template class OccupancyField<3>;

}  // namespace sfgmp
