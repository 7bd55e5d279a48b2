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

namespace sfgmp::mrpt {

/// \brief Plans with sfgmp::SfgmpPlanner<2> on the occupancy of a CHilbertMap, shaped like
/// mrpt::nav::PlannerSimple2D (computePath(map, origin, target, path, notFound)).
///
/// The returned path runs from the origin to the target through points of SFGMP's dense path,
/// at least minStepInReturnedPath apart (closer where a straight step between kept points would
/// reach occupancy >= occupancyThreshold); like PlannerSimple2D, it is empty when notFound.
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
    double occupancyThreshold = 0.5;   ///< a path is collision-free when p stays below this
    double minStepInReturnedPath = 0.4;  ///< spacing of the returned points (m)
    double robotRadius = 0.0;          ///< disc robot radius (m); 0: a point robot
    int bodyPoints = 8;                ///< points on the disc's rim when robotRadius > 0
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

  /// \brief The SfgmpOptions<2> the options describe, for the origin and target given.
  SfgmpOptions<2> sfgmpOptions(const mrpt::poses::CPose2D& origin,
                               const mrpt::poses::CPose2D& target) const;

  /// \brief Plans from origin to target on `map` (PlannerSimple2D's signature).
  ///
  /// notFound is set when SFGMP gives no collision-free path (see requireCollisionFree), when
  /// origin or target is occupied, or when maxSearchPathLength > 0 and the path (or the
  /// straight line, checked first) is longer than it (m); `path` is then empty.
  /// Throws InvalidArgument when origin or target is not finite or outside the map's bounds.
  void computePath(const CHilbertMap& map, const mrpt::poses::CPose2D& origin,
                   const mrpt::poses::CPose2D& target, std::deque<mrpt::math::TPoint2D>& path,
                   bool& notFound, float maxSearchPathLength = -1) const;

  /// \brief computePath on any occupancy field, also returning SFGMP's full result (status,
  /// dense path, metrics, trace) in `result` when given.
  void computePath(const OccupancyField<2>& field, const mrpt::poses::CPose2D& origin,
                   const mrpt::poses::CPose2D& target, std::deque<mrpt::math::TPoint2D>& path,
                   bool& notFound, float maxSearchPathLength, SfgmpResult<2>* result) const;

  /// \brief The path as waypoints for CWaypointsNavigator::navigateWaypoints: every point but
  /// the origin, each with waypointAllowedDistance and waypointSpeedRatio; intermediate ones
  /// skippable when waypointAllowSkip, the last never, with `finalHeading` (rad) when given.
  mrpt::nav::TWaypointSequence toWaypointSequence(
      const std::deque<mrpt::math::TPoint2D>& path,
      const std::optional<double>& finalHeading = std::nullopt) const;
};

}  // namespace sfgmp::mrpt
