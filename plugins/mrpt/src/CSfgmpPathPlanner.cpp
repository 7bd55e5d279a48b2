/// \file CSfgmpPathPlanner.cpp
/// \brief SFGMP behind mrpt::nav::PlannerSimple2D's interface.

#include "sfgmp/mrpt/CSfgmpPathPlanner.h"

#include "config_fields.hpp"
#include "sfgmp/footprint_field.hpp"

#include <algorithm>
#include <cmath>
#include <ostream>
#include <string>

namespace sfgmp::mrpt {
namespace {

using namespace detail;  // strict .ini readers

// True when p < threshold along the segment a -> b, sampled `spacing` apart.
bool segmentFree(const OccupancyField<2>& field, const Vec<2>& a, const Vec<2>& b,
                 double threshold, double spacing) {
  const double length = (b - a).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(length / spacing)));
  for (int i = 0; i <= n; ++i)
    if (!(field.occupancy(Vec<2>(a + (b - a) * (static_cast<double>(i) / n))) < threshold))
      return false;
  return true;
}

}  // namespace

// ============================== TOptions ==============================

void CSfgmpPathPlanner::TOptions::loadFromConfigFile(const mrpt::config::CConfigFileBase& s,
                                                     const std::string& sec) {
  loadFields(s, sec, *this);
  inSection(sec, [&] { validate(); });
}

void CSfgmpPathPlanner::TOptions::saveToConfigFile(mrpt::config::CConfigFileBase& t,
                                                   const std::string& sec) const {
  saveFields(t, sec, *this);
}

void CSfgmpPathPlanner::TOptions::dumpToTextStream(std::ostream& out) const {
  out << "\n----------- [CSfgmpPathPlanner::TOptions] ------------\n\n";
  dumpFields(out, *this);
}

void CSfgmpPathPlanner::TOptions::validate() const {
  validateFields(*this);
  // The SFGMP fields' own checks (headings do not change validity).
  CSfgmpPathPlanner probe;
  probe.options = *this;
  probe.options.useHeadings = false;
  probe.sfgmpOptions(mrpt::poses::CPose2D(), mrpt::poses::CPose2D(1, 0, 0)).validate();
}

// ============================== planner ==============================

CSfgmpPathPlanner::CSfgmpPathPlanner(const TOptions& o) : options(o) { options.validate(); }

SfgmpOptions<2> CSfgmpPathPlanner::sfgmpOptions(const mrpt::poses::CPose2D& origin,
                                                const mrpt::poses::CPose2D& target) const {
  SfgmpOptions<2> s = options;
  // PlannerSimple2D: free where P(free) = 1 - p > occupancyThreshold.
  s.metrics.successThreshold = 1.0 - options.occupancyThreshold;
  if (options.useHeadings) {
    const double d = std::hypot(target.x() - origin.x(), target.y() - origin.y());
    s.startHeading = Vec<2>(d * std::cos(origin.phi()), d * std::sin(origin.phi()));
    s.goalHeading = Vec<2>(d * std::cos(target.phi()), d * std::sin(target.phi()));
  }
  return s;
}

void CSfgmpPathPlanner::computePath(const CHilbertMap& map, const mrpt::poses::CPose2D& origin,
                                    const mrpt::poses::CPose2D& target,
                                    std::deque<mrpt::math::TPoint2D>& path, bool& notFound,
                                    float maxSearchPathLength) const {
  computePath(map.occupancyField(), origin, target, path, notFound, maxSearchPathLength, nullptr);
}

std::vector<Vec<2>> CSfgmpPathPlanner::footprint(double resolution) const {
  if (options.robotRadius <= 0) return {Vec<2>::Zero()};
  if (options.rimPoints > 0) return discFootprint<2>(options.robotRadius, options.rimPoints);
  return discBody<2>(options.robotRadius, 0.5 * resolution);
}

double CSfgmpPathPlanner::latticeSpacing(double resolution) const {
  if (options.globalStage.cellSize > 0 || options.robotRadius <= 0)
    return options.globalStage.cellSize;
  // The lattice rounds every body point to a node offset, so its rim lies up to h / sqrt(2)
  // outside the disc: at the core's default h = resolution / 2 (5 cm on a 0.1 m map) the
  // lattice's robot is up to 3.5 cm wider than the footprint SFGMP's path is checked with, which
  // closed two Intel-Lab doors that a 0.35 m disc passes (bench/navigation). A quarter of the
  // resolution halves that (1.8 cm) for 4 times the nodes, built once per map.
  if (!(std::isfinite(resolution) && resolution > 0)) return 0.0;
  return 0.25 * resolution;
}

void CSfgmpPathPlanner::computePath(const OccupancyField<2>& field,
                                    const mrpt::poses::CPose2D& origin,
                                    const mrpt::poses::CPose2D& target,
                                    std::deque<mrpt::math::TPoint2D>& path, bool& notFound,
                                    float maxSearchPathLength, SfgmpResult<2>* result) const {
  plan(field, origin, target, nullptr, std::nullopt, path, notFound, maxSearchPathLength, result);
}

void CSfgmpPathPlanner::replan(const OccupancyField<2>& field, const mrpt::poses::CPose2D& origin,
                               const mrpt::poses::CPose2D& target, const SfgmpResult<2>& previous,
                               std::deque<mrpt::math::TPoint2D>& path, bool& notFound,
                               SfgmpResult<2>* result, const std::optional<Box<2>>& changed) const {
  if (previous.path.rows() < 2)
    throw InvalidArgument("CSfgmpPathPlanner::replan: the previous result has no path (status " +
                          toString(previous.status) + ")");
  plan(field, origin, target, &previous, changed, path, notFound, -1, result);
}

void CSfgmpPathPlanner::plan(const OccupancyField<2>& field, const mrpt::poses::CPose2D& origin,
                             const mrpt::poses::CPose2D& target, const SfgmpResult<2>* previous,
                             const std::optional<Box<2>>& changed,
                             std::deque<mrpt::math::TPoint2D>& path, bool& notFound,
                             float maxSearchPathLength, SfgmpResult<2>* result) const {
  path.clear();
  notFound = true;
  const Vec<2> start(origin.x(), origin.y()), goal(target.x(), target.y());
  if (!start.allFinite() || !goal.allFinite() || !std::isfinite(origin.phi()) ||
      !std::isfinite(target.phi()))
    throw InvalidArgument("CSfgmpPathPlanner::computePath: origin or target is not finite");
  // PlannerSimple2D: "If either the origin or the target are out of the gridmap extensions,
  // notFound will be returned as true".
  const Box<2> bounds = field.bounds();
  if (!bounds.contains(start) || !bounds.contains(goal)) {
    if (result != nullptr) *result = SfgmpResult<2>{};
    return;
  }
  if (maxSearchPathLength > 0 && (goal - start).norm() > maxSearchPathLength) return;

  // The footprint is applied through the field, so that SFGMP's own success test (and the
  // occupied start / goal test) covers the whole body.
  const FootprintField<2> body(field, footprint(field.resolution()));
  const OccupancyField<2>& planField =
      body.body().size() == 1 ? field : static_cast<const OccupancyField<2>&>(body);
  SfgmpOptions<2> so = sfgmpOptions(origin, target);
  so.globalStage.cellSize = latticeSpacing(field.resolution());
  SfgmpPlanner<2> planner(planField, so);
  SfgmpResult<2> r = previous ? planner.replan(*previous, start, goal, changed)
                             : planner.solve(start, goal);

  const bool usable = options.requireCollisionFree ? r.status == PlannerStatus::ExactSolution
                                                   : hasPath(r.status);
  if (usable && r.path.rows() >= 2) {
    // PlannerSimple2D's subsampling: from the origin, keep the first dense point more than
    // minStep from the last kept one, but back off to an earlier dense point where the straight
    // step to it would not be free (consecutive dense points are: SFGMP checked them densely).
    const double spacing = std::min(0.02, 0.5 * field.resolution());
    const double threshold = so.metrics.successThreshold;
    const double minStep = options.minStepInReturnedPath;
    const Eigen::Index n = r.path.rows();
    const auto row = [&](Eigen::Index i) { return Vec<2>(r.path.row(i).transpose()); };
    double length = 0;
    Eigen::Index i = 0;
    while (i < n - 1) {
      Eigen::Index j = i + 1;
      while (j < n - 1 && (row(j) - row(i)).norm() <= minStep) ++j;
      while (j > i + 1 && !segmentFree(planField, row(i), row(j), threshold, spacing)) --j;
      const Vec<2> p = j == n - 1 ? goal : row(j);  // the target itself, as PlannerSimple2D
      length += (p - row(i)).norm();
      path.emplace_back(p.x(), p.y());
      i = j;
    }
    notFound = maxSearchPathLength > 0 && length > maxSearchPathLength;
    if (notFound) path.clear();
  }
  if (result != nullptr) *result = std::move(r);
}

mrpt::nav::TWaypointSequence CSfgmpPathPlanner::toWaypointSequence(
    const std::deque<mrpt::math::TPoint2D>& path, const std::optional<double>& finalHeading) const {
  mrpt::nav::TWaypointSequence seq;
  for (size_t i = 0; i < path.size(); ++i) {
    const bool last = i + 1 == path.size();
    seq.waypoints.emplace_back(path[i].x, path[i].y, options.waypointAllowedDistance,
                               last ? false : options.waypointAllowSkip,
                               last ? finalHeading : std::nullopt, options.waypointSpeedRatio);
  }
  return seq;
}

}  // namespace sfgmp::mrpt
