#pragma once
/// \file planner_common.hpp
/// \brief Private helpers shared by the planners in core/src (validation).

#include "sfgmp/occupancy_field.hpp"
#include "sfgmp/path_metrics.hpp"
#include "sfgmp/planner_status.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

namespace sfgmp::detail {

/// \brief Throws InvalidArgument unless m is finite, symmetric and positive definite.
template <int D>
void checkSpd(const Eigen::Matrix<double, D, D>& m, const char* what) {
  if (!m.allFinite()) throw InvalidArgument(std::string(what) + " has non-finite entries");
  if ((m - m.transpose()).cwiseAbs().maxCoeff() > 1e-12 * std::max(1.0, m.cwiseAbs().maxCoeff()))
    throw InvalidArgument(std::string(what) + " must be symmetric");
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, D, D>> eig(m);
  if (!(eig.eigenvalues().minCoeff() > 0)) {
    std::ostringstream msg;
    msg << what << " must be positive definite (eigenvalues " << eig.eigenvalues().transpose()
        << ")";
    throw InvalidArgument(msg.str());
  }
}

/// \brief Throws InvalidArgument on an empty or non-finite body-point set.
template <int D>
void checkBodyPoints(const std::vector<Vec<D>>& u, const char* what) {
  if (u.empty()) throw InvalidArgument(std::string(what) + " is empty (use {0} for a point robot)");
  for (std::size_t i = 0; i < u.size(); ++i)
    if (!u[i].allFinite())
      throw InvalidArgument(std::string(what) + "[" + std::to_string(i) + "] is not finite");
}

/// \brief Throws InvalidArgument on a nonsensical success criterion.
inline void checkMetricsOptions(const PathMetricsOptions& m, const char* what) {
  validateFields(m, what);
}

/// \brief Throws InvalidArgument when p is not finite or outside the field's bounds.
template <int D>
void checkEndpoint(const OccupancyField<D>& field, const Vec<D>& p, const char* what) {
  std::ostringstream text;
  const Eigen::IOFormat full(Eigen::FullPrecision, Eigen::DontAlignCols, ", ");
  text << "(" << p.transpose().format(full) << ")";
  if (!p.allFinite())
    throw InvalidArgument(std::string(what) + " " + text.str() + " is not finite");
  const Box<D> b = field.bounds();
  if (!b.contains(p)) {
    std::ostringstream msg;
    msg << what << " " << text.str() << " is outside the map bounds ["
        << b.lo.transpose().format(Eigen::IOFormat(4, Eigen::DontAlignCols, ", ")) << "] .. ["
        << b.hi.transpose().format(Eigen::IOFormat(4, Eigen::DontAlignCols, ", ")) << "]";
    throw InvalidArgument(msg.str());
  }
}

/// \brief Rows of an output polyline: `requested`, or enough for a spacing of at most
/// min(0.02, resolution / 2) along a path whose samples are `coarse`.
template <int D>
int outputRows(const OccupancyField<D>& field, int requested, const PointSet<D>& coarse) {
  if (requested >= 2) return requested;
  const double res = field.resolution();
  const double spacing = (std::isfinite(res) && res > 0) ? std::min(0.02, 0.5 * res) : 0.02;
  const double len = pathLength<D>(coarse);
  const double n = std::ceil(len / spacing) + 1.0;
  return static_cast<int>(std::clamp(n, 2.0, 200000.0));
}

/// \brief ExactSolution on success, else Timeout when the budget ended the run, else
/// ApproximateSolution.
inline PlannerStatus finalStatus(bool success, bool timedOut) {
  if (success) return PlannerStatus::ExactSolution;
  return timedOut ? PlannerStatus::Timeout : PlannerStatus::ApproximateSolution;
}

/// \brief When an iterative planner stops: the path moved less than `tolerance` for
/// `iterations` consecutive iterations (converged), or the time budget ran out.
class StopRule {
 public:
  StopRule(double tolerance, int iterations, double budget)
      : tolerance_(tolerance), iterations_(iterations), budget_(budget) {}
  /// \brief Records one iteration's path change (m) and elapsed time (s); true: stop now.
  bool update(double change, double elapsedSeconds) {
    calm_ = change < tolerance_ ? calm_ + 1 : 0;
    converged_ = calm_ >= iterations_;
    timedOut_ = !converged_ && budget_ > 0 && elapsedSeconds >= budget_;
    return converged_ || timedOut_;
  }
  /// \brief The tolerance held long enough.
  bool converged() const { return converged_; }
  /// \brief The budget ended the run.
  bool timedOut() const { return timedOut_; }

 private:
  double tolerance_;
  int iterations_;
  double budget_;
  int calm_ = 0;
  bool converged_ = false, timedOut_ = false;
};

}  // namespace sfgmp::detail
