#pragma once
/// \file CSfgmpPathPlanner.h
/// \brief SFGMP (Francis, Ott & Ramos, ICRA 2017, Algorithm 1) for MRPT navigation: the
/// interface of mrpt::nav::PlannerSimple2D on a CHilbertMap, and the path as waypoints for
/// mrpt::nav::CWaypointsNavigator::navigateWaypoints.

#include "sfgmp/mrpt/CHilbertMap.h"
#include "sfgmp/mrpt/mrpt_namespace.hpp"
#include "sfgmp/sfgmp_planner.hpp"

#include <mrpt/config/CLoadableOptions.h>
#include <mrpt/math/TPoint2D.h>
#include <mrpt/nav/reactive/TWaypoint.h>
#include <mrpt/poses/CPose2D.h>

#include <cstdint>
#include <deque>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace sfgmp::mrpt {

/// \brief Plans with sfgmp::SfgmpPlanner<2> on the occupancy of a CHilbertMap, with
/// mrpt::nav::PlannerSimple2D's interface and conventions (MRPT 2.5):
///
/// - the robot is a disc of robotRadius (0.35 m by default, as PlannerSimple2D's), applied as a
///   footprint: SFGMP plans on sfgmp::FootprintField, the largest occupancy under the disc, so
///   the collision test of the path covers the whole body;
/// - occupancyThreshold is read as PlannerSimple2D reads it on a grid, on the probability of
///   being free: a location is free when 1 - p > occupancyThreshold, i.e. p < 1 -
///   occupancyThreshold (the same at the default 0.5);
/// - the returned path does not contain the origin: it holds the points of SFGMP's dense path
///   that are more than minStepInReturnedPath from the point kept before them (the origin for
///   the first), closer only where the straight step would not be free, and ends with the
///   target itself; a target within minStepInReturnedPath of the origin gives just the target;
/// - no path is `notFound` with `path` empty, never an exception: no collision-free path,
///   origin or target occupied (for the footprint) or outside the map's bounds, or a path
///   longer than maxSearchPathLength. Misuse still throws (a non-finite origin or target).
class CSfgmpPathPlanner {
 public:
  /// \brief Planner options, loadable from an .ini section (keys named as the fields).
  ///
  /// The SFGMP fields map one to one onto sfgmp::SfgmpOptions<2> (see there for their meaning);
  /// the robot is a disc of robotRadius (bodyPoints points on its rim plus the centre), or a
  /// point when robotRadius = 0.
  class TOptions : public mrpt::config::CLoadableOptions {
   public:
    /// \brief Reads the fields present in `section`; throws InvalidArgument naming section,
    /// key and value on a malformed or out-of-range value.
    void loadFromConfigFile(const mrpt::config::CConfigFileBase& source,
                            const std::string& section) override;
    /// \brief Writes every field to `section`.
    void saveToConfigFile(mrpt::config::CConfigFileBase& target,
                          const std::string& section) const override;
    /// \brief Prints every field.
    void dumpToTextStream(std::ostream& out) const override;
    /// \brief Throws InvalidArgument naming the first field out of range.
    void validate() const;

    // --- as mrpt::nav::PlannerSimple2D ---
    /// Free where the probability of being free, 1 - p, exceeds this (PlannerSimple2D's reading
    /// on a grid); a path is collision-free when p < 1 - occupancyThreshold under the footprint.
    double occupancyThreshold = 0.5;
    double minStepInReturnedPath = 0.4;  ///< least spacing of the returned points (m)
    double robotRadius = 0.35;         ///< disc robot radius (m); 0: a point robot
    /// Points on the disc's rim (besides its centre); 0: enough to be at most half the field's
    /// resolution apart.
    int bodyPoints = 0;
    // --- SFGMP (sfgmp::SfgmpOptions<2>) ---
    // Defaults are SfgmpOptions<2>'s, so the adapter plans exactly like the core planner.
    int batchSize = SfgmpOptions<2>{}.batchSize;        ///< (t*, u*) samples per iteration
    bool sequential = SfgmpOptions<2>{}.sequential;     ///< condition after each sample (Alg. 1)
    double stepSize = SfgmpOptions<2>{}.stepSize;       ///< eta_0 of Eq. (14)
    double stepDecay = SfgmpOptions<2>{}.stepDecay;     ///< decay horizon (iterations); 0: constant
    double stepDecayPower = SfgmpOptions<2>{}.stepDecayPower;  ///< exponent of the decay
    double lambda = SfgmpOptions<2>{}.lambda;           ///< weight of U_dyn (Eq. (4))
    /// lambda per unit path length (SfgmpOptions::normalizeLambda)
    bool normalizeLambda = SfgmpOptions<2>{}.normalizeLambda;
    double maxStep = SfgmpOptions<2>{}.maxStep;         ///< largest move of one sample (m); 0: any
    double safeThreshold = SfgmpOptions<2>{}.safeThreshold;  ///< P_safe
    int maxIterations = SfgmpOptions<2>{}.maxIterations;     ///< iteration cap
    double tolerance = SfgmpOptions<2>{}.tolerance;          ///< convergence tolerance (m)
    int toleranceIterations = SfgmpOptions<2>{}.toleranceIterations;  ///< iterations it must hold
    double timeBudget = 0.0;           ///< wall-time budget (s); 0: none
    std::uint64_t seed = 0;            ///< seeds the mini-batch sampler
    double observationNoise = 1e-4;    ///< noise variance of moved-point observations (m^2)
    double kernelLengthScale = 0.1;    ///< GP path kernel length scale (path-time units)
    double kernelVariance = 1.0;       ///< GP path kernel variance (m^2)
    /// Hold the origin's and the target's headings as path derivatives at t = 0, 1 (their
    /// magnitude the straight-line distance); PlannerSimple2D ignores headings, so off by default.
    bool useHeadings = false;
    /// notFound unless SFGMP's status is ExactSolution (collision-free, ends at origin and
    /// target); when false, any path SFGMP returns counts as found.
    bool requireCollisionFree = true;
    // --- waypoints (toWaypointSequence) ---
    double waypointAllowedDistance = 0.4;  ///< TWaypoint::allowed_distance (m)
    bool waypointAllowSkip = true;         ///< TWaypoint::allow_skip of intermediate waypoints
    double waypointSpeedRatio = 1.0;       ///< TWaypoint::speed_ratio
  };

  /// \brief The options used by computePath and toWaypointSequence.
  TOptions options;

  /// \brief Default options.
  CSfgmpPathPlanner() = default;
  /// \brief Given options (validated).
  explicit CSfgmpPathPlanner(const TOptions& o);

  /// \brief The SfgmpOptions<2> the options describe, for the origin and target given (the
  /// footprint is not among them: it is applied through the field, see footprint()).
  SfgmpOptions<2> sfgmpOptions(const mrpt::poses::CPose2D& origin,
                               const mrpt::poses::CPose2D& target) const;

  /// \brief The robot's body points for a field of `resolution` (m): {0} for a point robot,
  /// else the disc's centre and rim (bodyPoints, or enough for resolution / 2 apart).
  std::vector<Vec<2>> footprint(double resolution) const;

  /// \brief Plans from origin to target on `map` (PlannerSimple2D's signature and conventions,
  /// see the class). notFound is set when SFGMP gives no collision-free path (see
  /// requireCollisionFree), when origin or target is occupied under the footprint or outside
  /// the map's bounds, or when maxSearchPathLength > 0 and the path (or the straight line,
  /// checked first) is longer than it (m); `path` is then empty.
  /// Throws InvalidArgument when origin or target is not finite.
  void computePath(const CHilbertMap& map, const mrpt::poses::CPose2D& origin,
                   const mrpt::poses::CPose2D& target, std::deque<mrpt::math::TPoint2D>& path,
                   bool& notFound, float maxSearchPathLength = -1) const;

  /// \brief computePath on any occupancy field, also returning SFGMP's full result (status,
  /// dense path, metrics, trace) in `result` when given.
  void computePath(const OccupancyField<2>& field, const mrpt::poses::CPose2D& origin,
                   const mrpt::poses::CPose2D& target, std::deque<mrpt::math::TPoint2D>& path,
                   bool& notFound, float maxSearchPathLength, SfgmpResult<2>* result) const;

  /// \brief computePath warm-started from `previous` (N x 2, N >= 2, e.g. the rest of an
  /// earlier path from the robot's position on): SFGMP's prior mean is that polyline, its ends
  /// moved to origin and target by the boundary conditions, instead of the default
  /// initialisation. Same conventions and outcome as computePath.
  void replan(const OccupancyField<2>& field, const mrpt::poses::CPose2D& origin,
              const mrpt::poses::CPose2D& target, const PointSet<2>& previous,
              std::deque<mrpt::math::TPoint2D>& path, bool& notFound,
              SfgmpResult<2>* result = nullptr) const;

  /// \brief The path as waypoints for CWaypointsNavigator::navigateWaypoints: every point (the
  /// path holds no origin), each with waypointAllowedDistance and waypointSpeedRatio;
  /// intermediate ones skippable when waypointAllowSkip, the last never, with `finalHeading`
  /// (rad) when given.
  mrpt::nav::TWaypointSequence toWaypointSequence(
      const std::deque<mrpt::math::TPoint2D>& path,
      const std::optional<double>& finalHeading = std::nullopt) const;

 private:
  void plan(const OccupancyField<2>& field, const mrpt::poses::CPose2D& origin,
            const mrpt::poses::CPose2D& target, const PointSet<2>* initial,
            std::deque<mrpt::math::TPoint2D>& path, bool& notFound, float maxSearchPathLength,
            SfgmpResult<2>* result) const;
};

}  // namespace sfgmp::mrpt
