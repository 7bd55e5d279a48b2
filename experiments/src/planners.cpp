/// \file planners.cpp
/// \brief Every planner by its name (see planners.hpp).

#include "sfgmp/experiments/planners.hpp"

#include <algorithm>
#include <array>

namespace sfgmp::experiments {
namespace {

constexpr std::array<PlannerId, 5> kAll = {PlannerId::Sfgmp, PlannerId::Rkhs, PlannerId::RrtStar,
                                           PlannerId::PrmStar, PlannerId::RrtConnect};

std::string joinNames(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i)
    out += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return out;
}

#ifdef SFGMP_EXPERIMENTS_WITH_OMPL
ompl::PlannerKind omplKind(PlannerId planner) {
  return planner == PlannerId::RrtStar   ? ompl::PlannerKind::RrtStar
         : planner == PlannerId::PrmStar ? ompl::PlannerKind::PrmStar
                                         : ompl::PlannerKind::RrtConnect;
}
#endif

}  // namespace

std::string toString(PlannerId planner) {
  switch (planner) {
    case PlannerId::Sfgmp: return "sfgmp";
    case PlannerId::Rkhs: return "rkhs";
    case PlannerId::RrtStar: return "rrtstar";
    case PlannerId::PrmStar: return "prmstar";
    case PlannerId::RrtConnect: return "rrtconnect";
  }
  return "unknown";
}

std::string displayName(PlannerId planner) {
  switch (planner) {
    case PlannerId::Sfgmp: return "SFGMP";
    case PlannerId::Rkhs: return "RKHS";
    case PlannerId::RrtStar: return "RRT*";
    case PlannerId::PrmStar: return "PRM*";
    case PlannerId::RrtConnect: return "RRT-Connect";
  }
  return "unknown";
}

bool isOmpl(PlannerId planner) {
  return planner == PlannerId::RrtStar || planner == PlannerId::PrmStar ||
         planner == PlannerId::RrtConnect;
}

bool available(PlannerId planner) {
#ifdef SFGMP_EXPERIMENTS_WITH_OMPL
  (void)planner;
  return true;
#else
  return !isOmpl(planner);
#endif
}

const std::vector<std::string>& plannerNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (PlannerId p : kAll) out.push_back(toString(p));
    return out;
  }();
  return names;
}

const std::vector<std::string>& availablePlanners() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (PlannerId p : kAll)
      if (available(p)) out.push_back(toString(p));
    return out;
  }();
  return names;
}

PlannerId plannerFromName(const std::string& name) {
  for (PlannerId p : kAll) {
    if (toString(p) != name) continue;
    if (!available(p))
      throw InvalidArgument("planner '" + name + "' needs the OMPL plugin, which was not built");
    return p;
  }
  throw InvalidArgument("unknown planner '" + name + "' (expected " + joinNames(plannerNames()) +
                        ")");
}

template <int D>
PlanOutcome<D> plan(PlannerId planner, const OccupancyField<D>& field, const Vec<D>& start,
                    const Vec<D>& goal, const PlannerOptions<D>& options) {
  if (!available(planner))
    throw InvalidArgument("planner '" + toString(planner) +
                          "' needs the OMPL plugin, which was not built");
  PlanOutcome<D> out;
  out.planner = planner;
  if (planner == PlannerId::Sfgmp) {
    SfgmpPlanner<D> sfgmp(field, options.sfgmp);
#ifdef SFGMP_EXPERIMENTS_WITH_OMPL
    if (options.sfgmp.init == Initialisation::Coarse)
      sfgmp.setCoarsePlanner(ompl::coarsePlanner<D>(field, options.coarse));
#endif
    SfgmpResult<D> r = options.initialPath.rows() > 0
                           ? sfgmp.solve(start, goal, options.initialPath)
                           : sfgmp.solve(start, goal);
    out.result = r;
    out.sfgmp = std::move(r);
  } else if (planner == PlannerId::Rkhs) {
    RkhsPlanner<D> rkhs(field, options.rkhs);
    RkhsResult<D> r = rkhs.solve(start, goal);
    out.result = r;
    out.rkhs = std::move(r);
  } else {
#ifdef SFGMP_EXPERIMENTS_WITH_OMPL
    ompl::OmplPlanner<D> sampler(field, omplKind(planner), options.ompl);
    out.result = sampler.solve(start, goal);
#endif
  }
  return out;
}

template PlanOutcome<2> plan<2>(PlannerId, const OccupancyField<2>&, const Vec<2>&, const Vec<2>&,
                                const PlannerOptions<2>&);
template PlanOutcome<3> plan<3>(PlannerId, const OccupancyField<3>&, const Vec<3>&, const Vec<3>&,
                                const PlannerOptions<3>&);

}  // namespace sfgmp::experiments
