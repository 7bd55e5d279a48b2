/// \file cmd_plan.cpp
/// \brief `sfgmp plan`: one planning query on a map with SFGMP (or a baseline: RKHS, and with
/// the OMPL plugin RRT*, PRM*, RRT-Connect), the planner chosen by name (experiments/planners.hpp).

#include "command.hpp"
#include "option_args.hpp"

#include "sfgmp/io/csv.hpp"
#include "sfgmp/io/paths.hpp"
#include "sfgmp/names.hpp"
#include "sfgmp/io/map_file.hpp"
#include "sfgmp/io/render.hpp"
#include "sfgmp/experiments/planners.hpp"
#include "sfgmp/footprint_field.hpp"

#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

namespace sfgmp::cli {
namespace {

struct PlanOptions {
  CommonOptions common;
  std::string map, start, goal, planner = "sfgmp", init = "auto", output, png;
  double radius = 0;
  OptionArgs planners;  // every SfgmpOptions field, and every RkhsOptions field as --rkhs.*
};

/// A point of D coordinates from "x,y[,z]"; a malformed or non-finite point, or one of the
/// wrong dimension, is a command-line error (exit 2); a point outside the map or in an obstacle
/// is an input error (exit 1).
template <int D>
Vec<D> point(const std::string& text, const std::string& what) {
  const std::vector<double> v = parsePoint(text, what);
  if (static_cast<int>(v.size()) != D)
    throw CLI::ValidationError(what, "'" + text + "' has " + std::to_string(v.size()) +
                                         " coordinates but the map is " + std::to_string(D) + "D");
  Vec<D> p;
  for (int i = 0; i < D; ++i) p[i] = v[static_cast<std::size_t>(i)];
  return p;
}

// The file of --init FILE. A missing file whose name is close to an initialisation's is a
// mistyped name (a command-line error); otherwise it is a missing input, every place named.
std::string initialPathFile(const PlanOptions& o) {
  try {
    return resolveInput(o.init, o.common);
  } catch (const io::InputNotFound& e) {
    const std::vector<std::string> names{"auto", "straight", "global", "coarse"};
    if (!closestName(o.init, names).empty())
      throw CLI::ValidationError("--init", "'" + o.init +
                                               "' is neither auto, straight, global, coarse nor "
                                               "a file" + didYouMean(o.init, names));
    throw std::runtime_error("--init: " + std::string(e.what()));
  }
}

// The map raster around the path with the path and the start (star) and goal (pentagon).
void writeImage(const OccupancyField<2>& map, const PointSet<2>& path, const Vec<2>& start,
                const Vec<2>& goal, const std::string& file) {
  // The window around the path, start and goal (2 m margin), clipped to the map.
  Box<2> w;
  w.lo = path.colwise().minCoeff().transpose().cwiseMin(start).cwiseMin(goal).array() - 2.0;
  w.hi = path.colwise().maxCoeff().transpose().cwiseMax(start).cwiseMax(goal).array() + 2.0;
  w.lo = w.lo.cwiseMax(map.bounds().lo);
  w.hi = w.hi.cwiseMin(map.bounds().hi);
  io::RenderOptions ro;
  ro.pixelSize = std::max(0.02, std::max(w.size()[0], w.size()[1]) / 1200.0);
  io::MapImage image = io::renderOccupancy(map, w, ro);
  io::drawPolyline(image, path, {0, 255, 255}, 2.5);
  io::drawMarker(image, start, io::Marker::Star, {255, 0, 0}, 13);
  io::drawMarker(image, goal, io::Marker::Pentagon, {255, 0, 0}, 13);
  io::writePng(image.image, file);
}

/// The initialisation report as JSON: which initial path was used and what it cost.
nlohmann::json initJson(const InitialisationReport& r) {
  nlohmann::json starts = nlohmann::json::array();
  for (const RefinedStart& s : r.starts)
    starts.push_back({{"start_length", s.startLength},
                      {"start_max_occupancy", s.startMaxOccupancy},
                      {"length", s.length},
                      {"max_occupancy", s.maxOccupancy},
                      {"objective", s.objective},
                      {"success", s.success},
                      {"iterations", s.iterations}});
  nlohmann::json j = {{"requested", toString(r.requested)},
                      {"used", toString(r.used)},
                      {"seconds", r.seconds},
                      {"build_seconds", r.buildSeconds},
                      {"start_length", r.startLength},
                      {"start_max_occupancy", r.startMaxOccupancy},
                      {"chosen", r.chosen},
                      {"starts", starts}};
  if (!r.message.empty()) j["message"] = r.message;
  return j;
}

template <int D>
void plan(const PlanOptions& o, const HilbertMap<D>& hilbertMap) {
  const Vec<D> start = point<D>(o.start, "--start");
  const Vec<D> goal = point<D>(o.goal, "--goal");
  // A disc (2D) or ball (3D) robot: every planner plans its centre on the largest occupancy
  // under the body, and the path is measured there too.
  std::unique_ptr<FootprintField<D>> robot;
  if (o.radius > 0)
    robot = std::make_unique<FootprintField<D>>(
        hilbertMap, discBody<D>(o.radius, hilbertMap.resolution()));
  const OccupancyField<D>& map = robot ? static_cast<const OccupancyField<D>&>(*robot)
                                       : static_cast<const OccupancyField<D>&>(hilbertMap);

  if (o.init != "straight" && o.init != "auto" && o.planner != "sfgmp")
    throw CLI::ValidationError("--init", "the " + o.planner +
                                             " planner starts from the straight line");
#ifndef SFGMP_HAVE_OMPL
  if (o.init == "coarse")
    throw CLI::ValidationError("--init", "'coarse' needs the OMPL plugin (not built in)");
#endif
  experiments::PlannerOptions<D> po;
  o.planners.apply(po.sfgmp);
  o.planners.apply(po.rkhs, "rkhs.");
#ifdef SFGMP_HAVE_OMPL
  // --init coarse: a short simplified RRT-Connect path as SFGMP's prior mean (§III-C-2); its
  // time is part of plan_seconds. Without a complete coarse path SFGMP starts from the line.
  // --init auto / global: the global stage's lattice build is reported apart (init).
  // The OMPL planners take SFGMP's seed, body points, and time budget and iteration cap when
  // they are given.
  po.coarse.seed = po.ompl.seed = ompl::omplSeed(po.sfgmp.seed);
  po.coarse.bodyPoints = po.ompl.bodyPoints = po.sfgmp.bodyPoints;
  if (po.sfgmp.timeBudget > 0) po.ompl.timeBudget = po.sfgmp.timeBudget;
  if (o.planners.given("maxIterations")) po.ompl.maxIterations = po.sfgmp.maxIterations;
#endif
  if (o.init == "auto" || o.init == "straight" || o.init == "global" || o.init == "coarse")
    po.sfgmp.init = initialisationFromString(o.init);
  else
    po.initialPath = io::readPolyline<D>(initialPathFile(o));

  experiments::PlanOutcome<D> outcome;
  try {
    outcome = experiments::plan<D>(experiments::plannerFromName(o.planner), map, start, goal, po);
  } catch (const InvalidArgument& e) {
    throw std::runtime_error(e.what());  // start / goal outside the map: an input error
  }
  const PlannerResult<D>& result = outcome.result;
  nlohmann::json extra = nlohmann::json::object();
  if (const auto& r = outcome.sfgmp) {
    extra = {{"converged", r->converged},
             {"mean_query_seconds", r->meanQuerySeconds},
             {"mean_update_seconds", r->meanUpdateSeconds},
             {"gp_terms", r->gp.numTerms()},
             {"init", initJson(r->init)}};
  } else if (const auto& r = outcome.rkhs) {
    extra = {{"converged", r->converged}, {"support", po.rkhs.supportPoints}};
  }

  auto text = [](const Vec<D>& p) {
    std::ostringstream s;
    s << "(" << p.transpose().format(Eigen::IOFormat(6, Eigen::DontAlignCols, ", ")) << ")";
    return s.str();
  };
  const PathMetrics& m = result.metrics;
  // The error of a failed outcome (an occupied end: exit 1; a path that is not collision-free:
  // exit 3); the JSON carries it too, so a script reads every outcome from one object.
  std::string error;
  const bool invalidEnd =
      result.status == PlannerStatus::InvalidStart || result.status == PlannerStatus::InvalidGoal;
  if (invalidEnd) {
    const bool isStart = result.status == PlannerStatus::InvalidStart;
    std::ostringstream msg;
    msg << (isStart ? "start " : "goal ") << text(isStart ? start : goal)
        << " is inside an obstacle (occupancy " << (robot ? "under the robot " : "")
        << std::setprecision(3) << m.maxOccupancy << " >= 0.5)";
    error = msg.str();
  } else if (!m.success) {
    std::ostringstream msg;
    msg << "the path is not collision-free (max occupancy " << std::setprecision(3)
        << m.maxOccupancy << ")";
    error = msg.str();
  }
  if (!invalidEnd && !o.output.empty() && result.path.rows() > 0) io::writePolyline<D>(result.path, o.output);
  if (!invalidEnd && !o.png.empty() && result.path.rows() > 0) {
    if constexpr (D == 2) {
      writeImage(hilbertMap, result.path, start, goal, o.png);
    } else {  // the slice at the start's height, the path projected onto it
      const io::HorizontalSlice slice(hilbertMap, start[2]);
      writeImage(slice, result.path.template leftCols<2>(), start.template head<2>(),
                 goal.template head<2>(), o.png);
    }
  }
  if (o.common.json) {
    nlohmann::json j = {{"success", m.success},
                        {"max_occupancy", m.maxOccupancy},
                        {"length", m.length},
                        {"plan_seconds", result.planSeconds},
                        {"iterations", result.iterations},
                        {"status", toString(result.status)},
                        {"planner", o.planner},
                        {"start_error", m.startError},
                        {"goal_error", m.goalError},
                        {"samples", m.samples},
                        {"path_points", result.path.rows()}};
    j.update(extra);
    if (!invalidEnd && !o.output.empty()) j["output"] = o.output;
    if (!invalidEnd && !o.png.empty()) j["png"] = o.png;
    if (!error.empty()) j["error"] = error;
    printJson(j);
  }
  if (invalidEnd) {
    std::cerr << "sfgmp: error: " << error << "\n";
    throw Exit{kError};
  }
  if (!o.common.json) {
    std::cout << o.planner << " " << text(start) << " -> " << text(goal) << ": "
              << toString(result.status);
    if (result.path.rows() > 0)
      std::cout << ", max occupancy " << m.maxOccupancy << ", length " << m.length << " m, "
                << result.iterations << " iterations, " << result.planSeconds * 1e3 << " ms"
                << (m.success ? "" : " (NOT collision-free)");
    if (const auto& r = outcome.sfgmp)
      std::cout << "; initial path " << toString(r->init.used) << " (" << r->init.seconds * 1e3
                << " ms"
                << (r->init.buildSeconds > 0
                        ? ", lattice built in " + std::to_string(r->init.buildSeconds) + " s"
                        : std::string())
                << ")";
    std::cout << "\n";
  }
  if (!m.success) {
    if (!o.common.quiet && result.status == PlannerStatus::NoSolution && outcome.sfgmp)
      std::cerr << "plan: no path: " << outcome.sfgmp->init.message << "\n";
    else if (!o.common.quiet && o.planner == "sfgmp" && o.init == "straight")
      std::cerr << "plan: the path is not collision-free; when the straight line crosses a wall "
                   "end or a block of rooms the optimiser cannot leave it (a local minimum); "
                   "the default --init auto starts from the global stage's corridors instead\n";
    throw Exit{kPlanFailed};
  }
}

void run(const PlanOptions& o) {
  const io::MapFile mf = io::loadMap(resolveInput(o.map, o.common));
  if (mf.dimension == 3)
    plan<3>(o, *mf.map3);
  else
    plan<2>(o, *mf.map2);
}

const Register reg("plan", [](CLI::App& app) {
  auto o = std::make_shared<PlanOptions>();
  auto* cmd = app.add_subcommand(
      "plan",
      "Plan a path on a map with SFGMP (Algorithm 1; default) or a baseline (rkhs; with the\n"
      "OMPL plugin rrtstar, prmstar, rrtconnect).\n"
      "Exit codes: 0 collision-free path; 3 path computed but not collision-free, or no path\n"
      "exists at the map's resolution (status no_solution); 1 start/goal outside the map or\n"
      "inside an obstacle, or an unreadable file; 2 a bad command line (e.g. a malformed\n"
      "point). With --json every outcome prints one object with success,\n"
      "status (the planner's: exact_solution, approximate_solution, invalid_start, ...;\n"
      "usage_error or error when there is no plan) and, unless the exit code is 0, error.");
  cmd->add_option("MAP", o->map, "Map file (.hmap)")->required();
  cmd->add_option("--start", o->start, "Start x,y[,z] (m)")->required();
  cmd->add_option("--goal", o->goal, "Goal x,y[,z] (m)")->required();
  cmd->add_option("--planner", o->planner,
                  "sfgmp, rkhs (or, with the OMPL plugin, rrtstar, prmstar, rrtconnect)")
      ->default_val("sfgmp")->check(oneOf(experiments::availablePlanners()));
  cmd->add_option("--init", o->init,
                  "SFGMP's initial path: 'auto' (default: the straight line when it is\n"
                  "collision-free, else the global stage's corridors), 'straight', 'global' (the\n"
                  "corridors of a lattice search on the map), 'coarse' (a simplified RRT-Connect\n"
                  "path; OMPL plugin) or a CSV file of vertices x,y[,z]")
      ->default_val("auto");
  cmd->add_option("--radius", o->radius,
                  "A disc (2D) or ball (3D) robot of this radius: its centre is planned on the\n"
                  "largest occupancy under the body (points on its boundary at most the map's\n"
                  "resolution apart) and the path is measured there (m; 0: a point robot, or the\n"
                  "body points option)")
      ->default_val(0.0)->check(CLI::NonNegativeNumber);
  cmd->add_option("-o,--output", o->output, "Write the path as CSV (x,y[,z])")
      ->check(outputFormat({".csv"}));
  cmd->add_option("--png", o->png,
                  "Write the map image around the path with the path (3D maps: the horizontal\n"
                  "slice at the start's height, the path projected onto it)")
      ->check(outputFormat({".png"}));
  cmd->add_flag("--json", o->common.json, "Print one JSON object on stdout");
  addCommonOptions(*cmd, o->common);
  // SfgmpOptions::init is --init above, which also takes a file of vertices.
  o->planners.add<SfgmpOptions<2>>(*cmd, "SFGMP options (SfgmpOptions; 3D maps take 3D points)",
                                   "", {"init"});
  o->planners.add<RkhsOptions<2>>(*cmd, "RKHS options (--planner rkhs; RkhsOptions)", "rkhs.");
  cmd->callback([o] { run(*o); });
});

}  // namespace
}  // namespace sfgmp::cli
