/// \file CSfgmpPathPlanner.cpp
/// \brief SFGMP behind mrpt::nav::PlannerSimple2D's interface.

#include "sfgmp/mrpt/CSfgmpPathPlanner.h"

#include "config_parsing.hpp"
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
  occupancyThreshold = readDouble(s, sec, "occupancyThreshold", occupancyThreshold);
  minStepInReturnedPath = readDouble(s, sec, "minStepInReturnedPath", minStepInReturnedPath);
  robotRadius = readDouble(s, sec, "robotRadius", robotRadius);
  bodyPoints = readInt(s, sec, "bodyPoints", bodyPoints);
  batchSize = readInt(s, sec, "batchSize", batchSize);
  sequential = readBool(s, sec, "sequential", sequential);
  stepSize = readDouble(s, sec, "stepSize", stepSize);
  maxStep = readDouble(s, sec, "maxStep", maxStep);
  stepDecay = readDouble(s, sec, "stepDecay", stepDecay);
  stepDecayPower = readDouble(s, sec, "stepDecayPower", stepDecayPower);
  lambda = readDouble(s, sec, "lambda", lambda);
  normalizeLambda = readBool(s, sec, "normalizeLambda", normalizeLambda);
  safeThreshold = readDouble(s, sec, "safeThreshold", safeThreshold);
  maxIterations = readInt(s, sec, "maxIterations", maxIterations);
  tolerance = readDouble(s, sec, "tolerance", tolerance);
  toleranceIterations = readInt(s, sec, "toleranceIterations", toleranceIterations);
  timeBudget = readDouble(s, sec, "timeBudget", timeBudget);
  seed = readSeed(s, sec, "seed", seed);
  observationNoise = readDouble(s, sec, "observationNoise", observationNoise);
  kernelLengthScale = readDouble(s, sec, "kernelLengthScale", kernelLengthScale);
  kernelVariance = readDouble(s, sec, "kernelVariance", kernelVariance);
  useHeadings = readBool(s, sec, "useHeadings", useHeadings);
  requireCollisionFree = readBool(s, sec, "requireCollisionFree", requireCollisionFree);
  waypointAllowedDistance =
      readDouble(s, sec, "waypointAllowedDistance", waypointAllowedDistance);
  waypointAllowSkip = readBool(s, sec, "waypointAllowSkip", waypointAllowSkip);
  waypointSpeedRatio = readDouble(s, sec, "waypointSpeedRatio", waypointSpeedRatio);
  inSection(sec, [&] { validate(); });
}

void CSfgmpPathPlanner::TOptions::saveToConfigFile(mrpt::config::CConfigFileBase& t,
                                                   const std::string& sec) const {
  t.write(sec, "occupancyThreshold", occupancyThreshold, -1, -1,
          "free where 1 - p exceeds this (PlannerSimple2D)");
  t.write(sec, "minStepInReturnedPath", minStepInReturnedPath, -1, -1,
          "spacing of returned points (m)");
  t.write(sec, "robotRadius", robotRadius, -1, -1, "disc robot radius (m), 0 = point");
  t.write(sec, "bodyPoints", bodyPoints, -1, -1, "points on the disc rim, 0 = automatic");
  t.write(sec, "batchSize", batchSize, -1, -1, "SFGMP mini-batch size");
  t.write(sec, "sequential", sequential, -1, -1, "condition the GP after each sample");
  t.write(sec, "maxStep", maxStep, -1, -1, "largest move of one sample (m), 0 = any");
  t.write(sec, "stepSize", stepSize, -1, -1, "SFGMP step size eta_0");
  t.write(sec, "stepDecay", stepDecay, -1, -1, "step-size decay horizon, 0 = constant");
  t.write(sec, "stepDecayPower", stepDecayPower, -1, -1, "step-size decay exponent");
  t.write(sec, "lambda", lambda, -1, -1, "weight of the smoothness term");
  t.write(sec, "normalizeLambda", normalizeLambda, -1, -1, "lambda / (initial path length)^2");
  t.write(sec, "safeThreshold", safeThreshold, -1, -1, "P_safe");
  t.write(sec, "maxIterations", maxIterations, -1, -1, "iteration cap");
  t.write(sec, "tolerance", tolerance, -1, -1, "convergence tolerance (m)");
  t.write(sec, "toleranceIterations", toleranceIterations, -1, -1,
          "iterations the tolerance must hold");
  t.write(sec, "timeBudget", timeBudget, -1, -1, "wall-time budget (s), 0 = none");
  t.write(sec, "seed", std::to_string(seed), -1, -1, "mini-batch sampler seed");
  t.write(sec, "observationNoise", observationNoise, -1, -1, "moved-point noise variance (m^2)");
  t.write(sec, "kernelLengthScale", kernelLengthScale, -1, -1, "GP kernel length scale");
  t.write(sec, "kernelVariance", kernelVariance, -1, -1, "GP kernel variance (m^2)");
  t.write(sec, "useHeadings", useHeadings, -1, -1, "hold origin/target headings");
  t.write(sec, "requireCollisionFree", requireCollisionFree, -1, -1,
          "notFound unless collision-free");
  t.write(sec, "waypointAllowedDistance", waypointAllowedDistance, -1, -1,
          "waypoint allowed distance (m)");
  t.write(sec, "waypointAllowSkip", waypointAllowSkip, -1, -1, "intermediate waypoints skippable");
  t.write(sec, "waypointSpeedRatio", waypointSpeedRatio, -1, -1, "waypoint speed ratio");
}

void CSfgmpPathPlanner::TOptions::dumpToTextStream(std::ostream& out) const {
  out << "\n----------- [CSfgmpPathPlanner::TOptions] ------------\n\n"
      << "occupancyThreshold                      = " << occupancyThreshold << "\n"
      << "minStepInReturnedPath                   = " << minStepInReturnedPath << "\n"
      << "robotRadius                             = " << robotRadius << "\n"
      << "bodyPoints                              = " << bodyPoints << "\n"
      << "batchSize                               = " << batchSize << "\n"
      << "sequential                              = " << (sequential ? "true" : "false") << "\n"
      << "maxStep                                 = " << maxStep << "\n"
      << "stepSize                                = " << stepSize << "\n"
      << "stepDecay                               = " << stepDecay << "\n"
      << "stepDecayPower                          = " << stepDecayPower << "\n"
      << "lambda                                  = " << lambda << "\n"
      << "normalizeLambda                         = " << (normalizeLambda ? "true" : "false")
      << "\n"
      << "safeThreshold                           = " << safeThreshold << "\n"
      << "maxIterations                           = " << maxIterations << "\n"
      << "tolerance                               = " << tolerance << "\n"
      << "toleranceIterations                     = " << toleranceIterations << "\n"
      << "timeBudget                              = " << timeBudget << "\n"
      << "seed                                    = " << seed << "\n"
      << "observationNoise                        = " << observationNoise << "\n"
      << "kernelLengthScale                       = " << kernelLengthScale << "\n"
      << "kernelVariance                          = " << kernelVariance << "\n"
      << "useHeadings                             = " << (useHeadings ? "true" : "false") << "\n"
      << "requireCollisionFree                    = " << (requireCollisionFree ? "true" : "false")
      << "\n"
      << "waypointAllowedDistance                 = " << waypointAllowedDistance << "\n"
      << "waypointAllowSkip                       = " << (waypointAllowSkip ? "true" : "false")
      << "\n"
      << "waypointSpeedRatio                      = " << waypointSpeedRatio << "\n";
}

void CSfgmpPathPlanner::TOptions::validate() const {
  if (!(occupancyThreshold > 0 && occupancyThreshold < 1))
    throw InvalidArgument("occupancyThreshold must lie in (0, 1), got " +
                          std::to_string(occupancyThreshold));
  if (!(minStepInReturnedPath >= 0))
    throw InvalidArgument("minStepInReturnedPath must be >= 0, got " +
                          std::to_string(minStepInReturnedPath));
  if (!(robotRadius >= 0))
    throw InvalidArgument("robotRadius must be >= 0, got " + std::to_string(robotRadius));
  if (bodyPoints != 0 && bodyPoints < 3)
    throw InvalidArgument("bodyPoints must be 0 (automatic) or >= 3, got " +
                          std::to_string(bodyPoints));
  if (!(waypointAllowedDistance > 0))
    throw InvalidArgument("waypointAllowedDistance must be > 0, got " +
                          std::to_string(waypointAllowedDistance));
  if (!(waypointSpeedRatio > 0 && waypointSpeedRatio <= 1))
    throw InvalidArgument("waypointSpeedRatio must lie in (0, 1], got " +
                          std::to_string(waypointSpeedRatio));
  // The SFGMP fields are checked by SfgmpOptions::validate (headings do not change validity).
  TOptions copy = *this;
  copy.useHeadings = false;
  CSfgmpPathPlanner probe;
  probe.options = copy;
  probe.sfgmpOptions(mrpt::poses::CPose2D(), mrpt::poses::CPose2D(1, 0, 0)).validate();
}

// ============================== planner ==============================

CSfgmpPathPlanner::CSfgmpPathPlanner(const TOptions& o) : options(o) { options.validate(); }

SfgmpOptions<2> CSfgmpPathPlanner::sfgmpOptions(const mrpt::poses::CPose2D& origin,
                                                const mrpt::poses::CPose2D& target) const {
  SfgmpOptions<2> s;
  s.batchSize = options.batchSize;
  s.sequential = options.sequential;
  s.maxStep = options.maxStep;
  s.stepSize = options.stepSize;
  s.stepDecay = options.stepDecay;
  s.stepDecayPower = options.stepDecayPower;
  s.lambda = options.lambda;
  s.normalizeLambda = options.normalizeLambda;
  s.safeThreshold = options.safeThreshold;
  s.maxIterations = options.maxIterations;
  s.tolerance = options.tolerance;
  s.toleranceIterations = options.toleranceIterations;
  s.timeBudget = options.timeBudget;
  s.seed = options.seed;
  s.observationNoise = options.observationNoise;
  s.path.kernel.lengthScale = options.kernelLengthScale;
  s.path.kernel.variance = options.kernelVariance;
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
  if (options.bodyPoints > 0) return discFootprint<2>(options.robotRadius, options.bodyPoints);
  return discBody<2>(options.robotRadius, 0.5 * resolution);
}

void CSfgmpPathPlanner::computePath(const OccupancyField<2>& field,
                                    const mrpt::poses::CPose2D& origin,
                                    const mrpt::poses::CPose2D& target,
                                    std::deque<mrpt::math::TPoint2D>& path, bool& notFound,
                                    float maxSearchPathLength, SfgmpResult<2>* result) const {
  plan(field, origin, target, nullptr, path, notFound, maxSearchPathLength, result);
}

void CSfgmpPathPlanner::replan(const OccupancyField<2>& field, const mrpt::poses::CPose2D& origin,
                               const mrpt::poses::CPose2D& target, const PointSet<2>& previous,
                               std::deque<mrpt::math::TPoint2D>& path, bool& notFound,
                               SfgmpResult<2>* result) const {
  if (previous.rows() < 2 || !previous.allFinite())
    throw InvalidArgument("CSfgmpPathPlanner::replan: the previous path needs at least 2 finite "
                          "vertices, got " + std::to_string(previous.rows()));
  plan(field, origin, target, &previous, path, notFound, -1, result);
}

void CSfgmpPathPlanner::plan(const OccupancyField<2>& field, const mrpt::poses::CPose2D& origin,
                             const mrpt::poses::CPose2D& target, const PointSet<2>* initial,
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
  const SfgmpOptions<2> so = sfgmpOptions(origin, target);
  SfgmpPlanner<2> planner(planField, so);
  SfgmpResult<2> r = initial ? planner.solve(start, goal, *initial) : planner.solve(start, goal);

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
