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
/// - the initial path is SfgmpOptions::init (`init` in the `.ini`): by default auto, the
///   straight line when it is collision-free for the footprint, else the global stage's
///   corridors (sfgmp::GlobalPlanner on a lattice of the footprint field), each refined by SFGMP
///   and the best kept; replan() goes through sfgmp::SfgmpPlanner::replan (warm start);
/// - no path is `notFound` with `path` empty, never an exception: no collision-free path,
///   origin or target occupied (for the footprint) or outside the map's bounds, or a path
///   longer than maxSearchPathLength. Misuse still throws (a non-finite origin or target).
class CSfgmpPathPlanner {
 public:
  /// \brief Planner options, loadable from an .ini section (keys named as the fields; every
  /// field in OptionTable<CSfgmpPathPlanner::TOptions>): PlannerSimple2D's, then every field of
  /// the SfgmpOptions<2> the options derive from (the same keys as everywhere else, nested ones
  /// dotted, e.g. `path.kernel.lengthScale`), then the waypoints'. The robot is a disc of
  /// robotRadius (rimPoints on its rim plus the centre) applied through the field; the
  /// SfgmpOptions bodyPoints are evaluated on that field, so robotRadius 0 with a polygon of
  /// bodyPoints plans for a polygonal robot. metrics.successThreshold is set from
  /// occupancyThreshold.
  class TOptions : public mrpt::config::CLoadableOptions, public SfgmpOptions<2> {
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

    double occupancyThreshold = 0.5;
    double minStepInReturnedPath = 0.4;
    double robotRadius = 0.35;
    int rimPoints = 0;
    bool useHeadings = false;
    bool requireCollisionFree = true;
    double waypointAllowedDistance = 0.4;
    bool waypointAllowSkip = true;
    double waypointSpeedRatio = 1.0;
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

  /// \brief The global stage's lattice spacing on a field of `resolution` (m):
  /// globalStage.cellSize when set (> 0); else, for a disc robot, resolution / 4 (the lattice
  /// rounds the disc's rim points to node offsets, up to h / sqrt(2) outside the disc: at the
  /// core's default resolution / 2 that narrowed doors the exact footprint passes); else 0 (the
  /// core's default).
  double latticeSpacing(double resolution) const;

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

  /// \brief computePath warm-started from an earlier result (sfgmp::SfgmpPlanner::replan): the
  /// rest of `previous`'s GP path from its point nearest the origin is SFGMP's prior mean on the
  /// field as it is now; where that prior is blocked or its refinement ends in collision, the
  /// init option's global corridors (init auto or global) are refined as well and the best is
  /// kept. `changed`, when given, bounds where the field changed since the previous plan: the
  /// global stage's lattice is then updated there only. Same conventions and outcome as
  /// computePath. Throws InvalidArgument when `previous` has no path.
  void replan(const OccupancyField<2>& field, const mrpt::poses::CPose2D& origin,
              const mrpt::poses::CPose2D& target, const SfgmpResult<2>& previous,
              std::deque<mrpt::math::TPoint2D>& path, bool& notFound,
              SfgmpResult<2>* result = nullptr,
              const std::optional<Box<2>>& changed = std::nullopt) const;

  /// \brief The path as waypoints for CWaypointsNavigator::navigateWaypoints: every point (the
  /// path holds no origin), each with waypointAllowedDistance and waypointSpeedRatio;
  /// intermediate ones skippable when waypointAllowSkip, the last never, with `finalHeading`
  /// (rad) when given.
  mrpt::nav::TWaypointSequence toWaypointSequence(
      const std::deque<mrpt::math::TPoint2D>& path,
      const std::optional<double>& finalHeading = std::nullopt) const;

 private:
  void plan(const OccupancyField<2>& field, const mrpt::poses::CPose2D& origin,
            const mrpt::poses::CPose2D& target, const SfgmpResult<2>* previous,
            const std::optional<Box<2>>& changed, std::deque<mrpt::math::TPoint2D>& path,
            bool& notFound, float maxSearchPathLength, SfgmpResult<2>* result) const;
};

}  // namespace sfgmp::mrpt

namespace sfgmp {

/// \brief The fields of CSfgmpPathPlanner::TOptions.
template <>
struct OptionTable<mrpt::CSfgmpPathPlanner::TOptions> {
  static constexpr const char* name = "CSfgmpPathPlanner::TOptions";
  template <class V>
  static void visit(V&& v) {
    using O = mrpt::CSfgmpPathPlanner::TOptions;
    // As mrpt::nav::PlannerSimple2D.
    v(field("occupancyThreshold", &O::occupancyThreshold, "",
            "free where the probability of being free, 1 - p, exceeds this (PlannerSimple2D's "
            "reading on a grid): a path is collision-free when p < 1 - occupancyThreshold "
            "under the footprint")
          .inOpenRange(0, 1));
    v(field("minStepInReturnedPath", &O::minStepInReturnedPath, "m",
            "least spacing of the returned points")
          .nonNegative());
    v(field("robotRadius", &O::robotRadius, "m", "disc robot radius; 0: a point robot")
          .nonNegative());
    v(field("rimPoints", &O::rimPoints, "",
            "points on the disc's rim besides its centre; 0: enough to be at most half the "
            "field's resolution apart")
          .atLeast(3)
          .orZero());
    OptionTable<SfgmpOptions<2>>::visit(v);
    v(field("useHeadings", &O::useHeadings, "",
            "hold the origin's and the target's headings as path derivatives at t = 0, 1 "
            "(magnitude the straight-line distance); PlannerSimple2D ignores headings"));
    v(field("requireCollisionFree", &O::requireCollisionFree, "",
            "notFound unless SFGMP's path is collision-free and ends at origin and target; "
            "false: any path SFGMP returns counts as found"));
    v(field("waypointAllowedDistance", &O::waypointAllowedDistance, "m",
            "TWaypoint::allowed_distance of every waypoint")
          .positive());
    v(field("waypointAllowSkip", &O::waypointAllowSkip, "",
            "TWaypoint::allow_skip of the intermediate waypoints"));
    v(field("waypointSpeedRatio", &O::waypointSpeedRatio, "", "TWaypoint::speed_ratio")
          .inLeftOpenRange(0, 1));
  }
};

}  // namespace sfgmp

