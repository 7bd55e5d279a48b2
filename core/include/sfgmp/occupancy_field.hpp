#pragma once
/// \file occupancy_field.hpp
/// \brief The one interface through which every planner sees a map.

#include "sfgmp/types.hpp"

#include <cstdint>
#include <vector>

namespace sfgmp {

namespace detail {
/// \brief A process-wide fresh revision stamp (never 0, never returned twice).
std::uint64_t nextFieldRevision() noexcept;
}  // namespace detail

/// \brief A continuous occupancy field p : R^D -> [0, 1] with a spatial gradient.
///
/// Hilbert maps (HilbertMap) and the distance-based cost field of the paper's Eq. (19)
/// implement it; SfgmpPlanner, RkhsPlanner and the OMPL baselines only ever use this interface.
/// Implementations must be safe to query concurrently from several threads (queries are const
/// and use no shared mutable state) and should not allocate per query.
///
/// Revision: every field carries a stamp drawn from one process-wide counter, fresh for every
/// new field (copies and moved-to objects included) and renewed by the implementation
/// (bumpRevision()) whenever its values change. Equal stamps therefore mean the same field with
/// the same values, so caches built from a field (the global stage's lattice) key on it.
template <int D>
class OccupancyField {
 public:
  using Point = Vec<D>;

  virtual ~OccupancyField() = default;

  /// \brief The field's revision stamp (see the class comment); changes whenever its values do.
  virtual std::uint64_t revision() const { return revision_.value(); }

  /// \brief When this field is the largest occupancy of another one under body points,
  /// q(x) = max_u base(x + u) (FootprintField), returns the base and writes the body points
  /// into `body`, so that a consumer sampling a grid (the global stage) samples the base once
  /// and applies the body by offsets; nullptr (the default) otherwise.
  virtual const OccupancyField<D>* footprintBase(std::vector<Vec<D>>* body) const {
    (void)body;
    return nullptr;
  }

  /// \brief Occupancy probability (or cost) at x.
  virtual double occupancy(const Point& x) const = 0;

  /// \brief Occupancy at x; writes its spatial gradient d p / d x into `gradient`.
  virtual double occupancy(const Point& x, Point& gradient) const = 0;

  /// \brief Occupancy of every row of `x` into `p` (size N); parallel over rows.
  virtual void occupancyBatch(const Eigen::Ref<const PointSet<D>>& x,
                              Eigen::Ref<Eigen::VectorXd> p) const;

  /// \brief Occupancy and gradient of every row of `x` into `p` (N) and `gradient` (N x D).
  virtual void occupancyBatch(const Eigen::Ref<const PointSet<D>>& x,
                              Eigen::Ref<Eigen::VectorXd> p,
                              Eigen::Ref<PointSet<D>> gradient) const;

  /// \brief Region where the field is defined (m); outside it a planner treats space as unknown.
  virtual Box<D> bounds() const = 0;

  /// \brief Smallest length scale on which the field varies (m), e.g. the feature spacing.
  ///
  /// Dense path checks (path metrics, OMPL motion validation) sample at most half of this apart.
  virtual double resolution() const = 0;

 protected:
  /// \brief Renews the stamp; implementations call it whenever their values change.
  void bumpRevision() { revision_.renew(); }

 private:
  // A stamp that is fresh in every new object: copying or moving a field gives the new object
  // its own stamp, and assigning to one renews the target's.
  class Stamp {
   public:
    Stamp() = default;
    Stamp(const Stamp&) noexcept {}
    Stamp& operator=(const Stamp&) noexcept {
      renew();
      return *this;
    }
    void renew() noexcept { value_ = detail::nextFieldRevision(); }
    std::uint64_t value() const { return value_; }

   private:
    std::uint64_t value_ = detail::nextFieldRevision();
  };
  Stamp revision_;
};

extern template class OccupancyField<2>;
extern template class OccupancyField<3>;

}  // namespace sfgmp
