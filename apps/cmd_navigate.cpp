/// \file cmd_navigate.cpp
/// \brief `sfgmp navigate`: MRPT's reactive navigator drives a simulated differential-drive
/// robot along SFGMP's waypoints on a map (sfgmp::mrpt::SfgmpNavigation).

#include "command.hpp"
#include "option_args.hpp"

#ifdef SFGMP_HAVE_MRPT
#include "sfgmp/io/map_file.hpp"
#include "sfgmp/io/render.hpp"
#include "sfgmp/mrpt/navigation.hpp"

#include <mrpt/config/CConfigFile.h>
#include <mrpt/config/CConfigFileMemory.h>
#include <mrpt/system/filesystem.h>
#endif

#include <cstdio>
#include <iostream>
#include <memory>

namespace sfgmp::cli {
namespace {

struct NavigateOptions {
  CommonOptions common;
  std::string map, start, goal, config, png, navlog;
#ifdef SFGMP_HAVE_MRPT
  OptionArgs navigation;  // every NavigationOptions field
#endif
};

#ifdef SFGMP_HAVE_MRPT

// "x,y" (heading 0) or "x,y,heading" (rad) for --start; "x,y" for --goal.
std::vector<double> coordinates(const std::string& text, const char* what, std::size_t lo,
                                std::size_t hi) {
  std::vector<double> v;
  try {
    v = parsePoint(text, what);
  } catch (const CLI::ValidationError&) {
    throw CLI::ValidationError(what, "'" + text + "' is not a list of finite numbers");
  }
  if (v.size() < lo || v.size() > hi)
    throw CLI::ValidationError(what, "'" + text + "' must be " +
                                         (lo == hi ? std::string("x,y") : "x,y[,heading]"));
  return v;
}

// The map with every plan (cyan) and the driven trajectory (red, thicker) over it.
void writeFigure(const OccupancyField<2>& map, const mrpt::NavigationResult& r,
                 const Vec<2>& start, const Vec<2>& goal, const std::string& file) {
  Box<2> w{start.cwiseMin(goal), start.cwiseMax(goal)};
  const auto grow = [&](const auto& rows) {
    for (Eigen::Index i = 0; i < rows.rows(); ++i) {
      const Vec<2> p(rows(i, 0), rows(i, 1));
      w.lo = w.lo.cwiseMin(p);
      w.hi = w.hi.cwiseMax(p);
    }
  };
  grow(r.trajectory);
  for (const auto& plan : r.plans) grow(plan);
  w.lo = (w.lo.array() - 2.0).matrix().cwiseMax(map.bounds().lo);
  w.hi = (w.hi.array() + 2.0).matrix().cwiseMin(map.bounds().hi);
  io::RenderOptions ro;
  ro.pixelSize = std::max(0.02, std::max(w.size()[0], w.size()[1]) / 1200.0);
  io::MapImage image = io::renderOccupancy(map, w, ro);
  for (const auto& plan : r.plans) io::drawPolyline(image, plan, {0, 255, 255}, 1.5, 0.8);
  io::drawPolyline(image, PointSet<2>(r.trajectory.leftCols<2>()), {255, 40, 40}, 2.5);
  io::drawMarker(image, start, io::Marker::Star, {255, 0, 0}, 13);
  io::drawMarker(image, goal, io::Marker::Pentagon, {255, 0, 0}, 13);
  io::writePng(image.image, file);
}

void run(const NavigateOptions& o) {
  const auto s = coordinates(o.start, "--start", 2, 3);
  const auto g = coordinates(o.goal, "--goal", 2, 2);
  mrpt::NavigationOptions options;
  o.navigation.apply(options);  // a bad value: exit 2, naming the flag
  const HilbertMap<2> map = io::loadMapAs<2>(resolveInput(o.map, o.common));
  std::unique_ptr<::mrpt::config::CConfigFileBase> config;
  if (o.config.empty()) {
    config = std::make_unique<::mrpt::config::CConfigFileMemory>(mrpt::defaultNavigationConfig());
  } else {
    const std::string path = resolveInput(o.config, o.common);
    config = std::make_unique<::mrpt::config::CConfigFile>(path);
  }
  const ::mrpt::math::TPose2D start(s[0], s[1], s.size() > 2 ? s[2] : 0.0);
  const Vec<2> goal(g[0], g[1]);
  mrpt::NavigationResult r;
  try {
    mrpt::SfgmpNavigation nav(map, *config, options);
    r = nav.run(start, goal, o.navlog);
  } catch (const InvalidArgument& e) {
    throw std::runtime_error(e.what());  // start / goal outside the map, bad configuration
  }
  if (!o.png.empty()) writeFigure(map, r, Vec<2>(start.x, start.y), goal, o.png);
  if (o.common.json) {
    nlohmann::json j = {{"reached", r.reached},
                        {"collisions", r.collisions},
                        {"max_occupancy", r.maxOccupancy},
                        {"sim_seconds", r.simSeconds},
                        {"path_length", r.pathLength},
                        {"replans", r.replans},
                        {"outcome", r.outcome},
                        {"plan_found", r.planFound},
                        {"plan_seconds", r.planSeconds}};
    if (!o.png.empty()) j["png"] = o.png;
    if (!o.navlog.empty()) j["navlog"] = o.navlog;
    j["success"] = r.reached && r.collisions == 0;
    j["status"] = r.outcome;
    if (!r.reached)
      j["error"] = "the robot did not reach the goal (" + r.outcome + ")";
    else if (r.collisions > 0)
      j["error"] = "the robot collided " + std::to_string(r.collisions) + " times";
    printJson(j);
  } else {
    std::cout << "navigate: " << r.outcome << ", " << r.collisions << " collisions, max occupancy "
              << r.maxOccupancy << ", " << r.simSeconds << " s simulated, " << r.pathLength
              << " m driven, " << r.replans << " replans\n";
  }
  if (!r.reached || r.collisions > 0) throw Exit{kPlanFailed};
}

#endif  // SFGMP_HAVE_MRPT

const Register reg("navigate", [](CLI::App& app) {
  auto o = std::make_shared<NavigateOptions>();
  auto* cmd = app.add_subcommand(
      "navigate",
      "Drive a simulated differential-drive robot from start to goal on a map: MRPT's reactive\n"
      "navigator (CReactiveNavigationSystem with its PTGs, through CWaypointsNavigator) follows\n"
      "SFGMP's waypoints, senses obstacles with a laser simulated on the map, and SFGMP replans\n"
      "when the robot stalls. Collisions: the navigator's robot shape against the map.\n"
      "Exit codes: 0 goal reached without collision; 3 not reached or a collision (the JSON is\n"
      "still printed); 1 start/goal outside the map or an unreadable file.");
  cmd->add_option("MAP", o->map, "Map file (.hmap, 2D)")->required();
  cmd->add_option("--start", o->start, "Start pose x,y[,heading] (m, rad)")->required();
  cmd->add_option("--goal", o->goal, "Goal x,y (m)")->required();
  cmd->add_option("--config", o->config,
                  "MRPT navigation configuration (.ini, the format of MRPT's\n"
                  "reactive2d_config.ini, with an optional [CSfgmpPathPlanner] section);\n"
                  "default: the one shipped with sfgmp");
  cmd->add_option("--png", o->png, "Write a figure of the map, the plans and the trajectory")
      ->check(outputFormat({".png"}));
  cmd->add_option("--navlog", o->navlog, "Write MRPT's navigation log (for navlog-viewer)");
  cmd->add_flag("--json", o->common.json, "Print one JSON object on stdout");
  addCommonOptions(*cmd, o->common);
#ifdef SFGMP_HAVE_MRPT
  o->navigation.add<mrpt::NavigationOptions>(*cmd, "Simulation options (NavigationOptions)");
  cmd->callback([o] { run(*o); });
#else
  cmd->callback([] {
    throw CLI::ValidationError("navigate", "needs the MRPT plugin (not built in)");
  });
#endif
});

}  // namespace
}  // namespace sfgmp::cli
