#pragma once
/// \file planners.hpp
/// \brief Every planner by its name, in one place: the names the CLI (`--planner`), Python
/// (`sfgmp.plan(planner=...)`) and the Table I comparison accept, the error for any other, and
/// one query run by name. SFGMP and RKHS are always built; RRT*, PRM* and RRT-Connect need the
/// OMPL plugin (SFGMP_EXPERIMENTS_WITH_OMPL is defined for consumers when it was built).

#include "sfgmp/occupancy_field.hpp"
#include "sfgmp/planner_status.hpp"
#include "sfgmp/rkhs_planner.hpp"
#include "sfgmp/sfgmp_planner.hpp"
#ifdef SFGMP_EXPERIMENTS_WITH_OMPL
#include "sfgmp/ompl/baselines.hpp"
#endif

#include <optional>
#include <string>
#include <vector>

namespace sfgmp::experiments {

/// \brief The planners, in report order.
enum class PlannerId { Sfgmp, Rkhs, RrtStar, PrmStar, RrtConnect };

/// \brief "sfgmp", "rkhs", "rrtstar", "prmstar", "rrtconnect".
std::string toString(PlannerId planner);

/// \brief The name in reports and figures: "SFGMP", "RKHS", "RRT*", "PRM*", "RRT-Connect".
std::string displayName(PlannerId planner);

/// \brief True for RRT*, PRM* and RRT-Connect (OMPL's).
bool isOmpl(PlannerId planner);

/// \brief True when the planner is built in (the OMPL ones need the OMPL plugin).
bool available(PlannerId planner);

/// \brief Every planner's name, in PlannerId order (built in or not).
const std::vector<std::string>& plannerNames();

/// \brief The names of the planners that are built in, in PlannerId order.
const std::vector<std::string>& availablePlanners();

/// \brief Parses a name toString gives. Throws InvalidArgument naming the value and the known
/// names when it is unknown, or saying that it needs the OMPL plugin when that was not built.
PlannerId plannerFromName(const std::string& name);

/// \brief The options of every planner for one query by name; each planner reads its own.
template <int D>
struct PlannerOptions {
  /// SFGMP's options; its prior mean when `initialPath` is empty is sfgmp.init's (auto: the
  /// straight line when collision-free, else the global stage's corridors; coarse: the OMPL
  /// plugin's coarse RRT-Connect path with `coarse`, the line when it fails).
  SfgmpOptions<D> sfgmp;
  RkhsOptions<D> rkhs;    ///< the RKHS planner's options
  /// SFGMP: an initial polyline (>= 2 vertices) as the prior mean; empty: by sfgmp.init.
  PointSet<D> initialPath;
#ifdef SFGMP_EXPERIMENTS_WITH_OMPL
  ::sfgmp::ompl::OmplOptions<D> ompl;             ///< RRT*, PRM*, RRT-Connect
  ::sfgmp::ompl::CoarsePathOptions<D> coarse;     ///< SFGMP's coarse initial path
#endif
};

/// \brief What one query by name gives.
template <int D>
struct PlanOutcome {
  PlannerId planner = PlannerId::Sfgmp;  ///< who planned
  /// Status, path, metrics, iterations and trace of the planner; SFGMP's planSeconds include
  /// obtaining its initial path (global stage query, coarse path) but not a lattice build.
  PlannerResult<D> result;
  /// SFGMP's full result: its `init` says where it started and what that cost.
  std::optional<SfgmpResult<D>> sfgmp;
  std::optional<RkhsResult<D>> rkhs;    ///< the RKHS planner's full result
};

/// \brief Plans from start to goal with the named planner. Bad options, a start or goal that is
/// not finite or outside the field's bounds throw InvalidArgument; an occupied start or goal is
/// a status (InvalidStart / InvalidGoal).
template <int D>
PlanOutcome<D> plan(PlannerId planner, const OccupancyField<D>& field, const Vec<D>& start,
                    const Vec<D>& goal, const PlannerOptions<D>& options = {});

}  // namespace sfgmp::experiments
