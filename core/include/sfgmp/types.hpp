#pragma once
/// \file types.hpp
/// \brief Basic fixed-size types shared by every sfgmp component.

#include <Eigen/Core>

#include <cstdint>
#include <stdexcept>
#include <string>

namespace sfgmp {

/// \brief A point (or vector) in R^D.
template <int D>
using Vec = Eigen::Matrix<double, D, 1>;

/// \brief N points in R^D, one per row (row-major, so a C-contiguous numpy (N, D) array maps onto it).
template <int D>
using PointSet = Eigen::Matrix<double, Eigen::Dynamic, D, Eigen::RowMajor>;

/// \brief An axis-aligned box [lo, hi] in R^D.
template <int D>
struct Box {
  Vec<D> lo = Vec<D>::Zero();  ///< lower corner (m)
  Vec<D> hi = Vec<D>::Zero();  ///< upper corner (m)

  /// \brief True when x lies inside the box (boundary included).
  bool contains(const Vec<D>& x) const {
    return (x.array() >= lo.array()).all() && (x.array() <= hi.array()).all();
  }
  /// \brief Edge lengths hi - lo.
  Vec<D> size() const { return hi - lo; }
};

/// \brief One planning query: a start and a goal (the rows of a pairs file, sfgmp/io/csv.hpp).
template <int D>
struct StartGoal {
  Vec<D> start = Vec<D>::Zero();  ///< start (m)
  Vec<D> goal = Vec<D>::Zero();   ///< goal (m)
};

/// \brief Thrown when an argument, an option or an input is invalid; the message names it.
class InvalidArgument : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace sfgmp
