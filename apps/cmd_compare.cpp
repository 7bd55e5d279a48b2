/// \file cmd_compare.cpp
/// \brief `sfgmp compare`: SFGMP against OMPL's RRT* and PRM* over start-goal pairs (the
/// paper's §IV-B: Table I and Fig. 6). Built only with the OMPL plugin.

#ifdef SFGMP_HAVE_OMPL

#include "command.hpp"
#include "option_args.hpp"

#include "sfgmp/experiments/comparison.hpp"
#include "sfgmp/footprint_field.hpp"
#include "sfgmp/io/atomic_file.hpp"
#include "sfgmp/io/csv.hpp"
#include "sfgmp/io/map_file.hpp"

#include <filesystem>
#include <iostream>
#include <memory>

namespace sfgmp::cli {
namespace {

struct CompareOptions {
  CommonOptions common;
  std::string map, pairs, start, goal, out;
  std::vector<std::string> planners = {"sfgmp", "rrtstar", "prmstar"};
  std::string init = "auto", figures = "first";
  int reps = 10;
  double budget = 1.0;
  double radius = 0;
  std::uint64_t seed = 1;
  // The nested planners' and metrics' fields of ComparisonOptions (--sfgmp.batch-size,
  // --rkhs.step-size, --ompl.valid-threshold, --coarse.time-budget, --metrics.spacing, ...);
  // the top-level fields are the flags above.
  OptionArgs table;
};

// ComparisonOptions fields that are flags of their own (--planners, --reps, --budget, --seed,
// --init) or replaced per run (the seeds, OMPL's budget).
const std::set<std::string> kOwnFlags = {"planners",   "repetitions", "budget",
                                         "seed",       "sfgmp.init",  "sfgmp.seed",
                                         "coarse.seed", "ompl.seed",  "ompl.timeBudget"};

template <int D>
std::vector<StartGoal<D>> queries(const CompareOptions& o) {
  if (!o.pairs.empty()) return io::readPairs<D>(resolveInput(o.pairs, o.common));
  const auto s = parsePoint(o.start, "--start"), g = parsePoint(o.goal, "--goal");
  if (static_cast<int>(s.size()) != D || static_cast<int>(g.size()) != D)
    throw CLI::ValidationError("--start/--goal", "the map is " + std::to_string(D) +
                                                     "D: give " + std::to_string(D) +
                                                     " coordinates each");
  StartGoal<D> q;
  for (int i = 0; i < D; ++i) {
    q.start[i] = s[static_cast<std::size_t>(i)];
    q.goal[i] = g[static_cast<std::size_t>(i)];
  }
  return {q};
}

template <int D>
void compare(const CompareOptions& o, const OccupancyField<D>& map) {
  const std::vector<StartGoal<D>> pairs = queries<D>(o);
  // A disc (2D) or ball (3D) robot: every planner plans its centre on the largest occupancy
  // under the body, and every path is measured there (as `sfgmp plan --radius`).
  std::unique_ptr<FootprintField<D>> robot;
  if (o.radius > 0)
    robot = std::make_unique<FootprintField<D>>(map, discBody<D>(o.radius, map.resolution()));
  const OccupancyField<D>& field = robot ? static_cast<const OccupancyField<D>&>(*robot) : map;
  experiments::ComparisonOptions<D> options;
  options.planners = o.planners;
  options.repetitions = o.reps;
  options.budget = o.budget;
  options.seed = o.seed;
  options.sfgmp.init = initialisationFromString(o.init);
  o.table.apply(options);  // then validates the whole: a bad value exits 2 naming its flag

  Progress progress("compare", !o.common.quiet);
  const experiments::Comparison<D> result = experiments::runComparison<D>(
      field, pairs, options,
      [&](double f, const std::string& msg) { progress.update(f, msg.c_str()); });
  progress.finish();

  const std::string json = experiments::comparisonJson<D>(result);
  const std::string table = "# sfgmp compare " + o.map + "\n\n" +
                            experiments::comparisonTable<D>(result);
  if (!o.out.empty()) {
    std::filesystem::create_directories(o.out);
    const std::filesystem::path dir(o.out);
    io::writeFileAtomic((dir / "comparison.json").string(), json + "\n");
    io::writeFileAtomic((dir / "table.md").string(), table);
    bool figureData = false;
    if (o.figures != "none") {  // the map itself (3D: the slice at the first start's height)
      experiments::FigureOptions fo;
      fo.allPairs = o.figures == "all";
      experiments::writeComparisonFigureData(result, map, o.out, fo);
      figureData = true;
    }
    if (!o.common.quiet)
      std::cerr << "compare: wrote " << (dir / "comparison.json").string() << " and "
                << (dir / "table.md").string()
                << (figureData ? " and the figure data (map.png, figures.json); figures: "
                                 "python3 -m sfgmp.plot compare " + o.out
                               : std::string())
                << "\n";
  }
  if (o.common.json)
    printJson(nlohmann::json::parse(json));
  else
    std::cout << table;
}

void run(const CompareOptions& o) {
  if (o.pairs.empty() == (o.start.empty() || o.goal.empty()))
    throw CLI::ValidationError("compare", "give either --pairs FILE or both --start and --goal");
  if (!o.pairs.empty() && (!o.start.empty() || !o.goal.empty()))
    throw CLI::ValidationError("compare", "--pairs and --start/--goal exclude each other");
  const io::MapFile map = io::loadMap(resolveInput(o.map, o.common));
  if (map.dimension == 3)
    compare<3>(o, *map.map3);
  else
    compare<2>(o, *map.map2);
}

const Register reg("compare", [](CLI::App& app) {
  auto o = std::make_shared<CompareOptions>();
  auto* cmd = app.add_subcommand(
      "compare",
      "Compare SFGMP with OMPL's RRT* and PRM* (and rkhs, rrtconnect) over start-goal pairs:\n"
      "success rate, max occupancy and length (mean +- std), planning time per planner and pair\n"
      "(the paper's Table I); with --out, also the JSON, the table and the data of the Fig. 6\n"
      "figures (python3 -m sfgmp.plot compare DIR draws them).");
  cmd->add_option("MAP", o->map, "Map file (.hmap)")->required();
  cmd->add_option("--pairs", o->pairs,
                  "CSV of pairs with header start_x,start_y,goal_x,goal_y (3D: +start_z,goal_z)");
  cmd->add_option("--start", o->start, "Start x,y[,z] (instead of --pairs)");
  cmd->add_option("--goal", o->goal, "Goal x,y[,z] (instead of --pairs)");
  cmd->add_option("--planners", o->planners,
                  "Comma-separated planners: sfgmp, rrtstar, prmstar, rkhs, rrtconnect")
      ->delimiter(',')
      ->default_str("sfgmp,rrtstar,prmstar")
      ->check(oneOf(experiments::availablePlanners()));
  cmd->add_option("--reps", o->reps, "Repetitions per planner and pair")
      ->default_val(10)
      ->check(CLI::PositiveNumber);
  cmd->add_option("--budget", o->budget, "Time budget of RRT*, PRM*, RRT-Connect (s)")
      ->default_val(1.0)
      ->check(CLI::PositiveNumber);
  cmd->add_option("--seed", o->seed, "Base seed of the repetitions")->default_val(1);
  cmd->add_option("--radius", o->radius,
                  "A disc (2D) or ball (3D) robot of this radius: every planner plans its centre on\n"
                  "the largest occupancy under the body and every path is measured there (m; 0: a\n"
                  "point robot)")
      ->default_val(0.0)
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--init", o->init,
                  "SFGMP's initial path: auto (default: the straight line when collision-free,\n"
                  "else the global stage's corridors), straight, global or coarse (a simplified\n"
                  "RRT-Connect path)")
      ->default_val("auto")
      ->check(oneOf({"auto", "straight", "global", "coarse"}));
  cmd->add_option("--out", o->out,
                  "Folder for comparison.json, table.md and the figure data (none: stdout only)");
  cmd->add_option("--figures", o->figures,
                  "Figure data with --out: for the first pair (as in the paper), all pairs, or none\n"
                  "(3D maps: the horizontal slice at the first start's height, paths projected)")
      ->default_val("first")
      ->check(oneOf({"all", "first", "none"}));
  cmd->add_flag("--json", o->common.json, "Print the comparison as one JSON object on stdout");
  addCommonOptions(*cmd, o->common);
  o->table.add<experiments::ComparisonOptions<2>>(
      *cmd, "Planner options (ComparisonOptions; 3D maps take 3D points)", "", kOwnFlags);
  cmd->callback([o] { run(*o); });
});

}  // namespace
}  // namespace sfgmp::cli

#endif  // SFGMP_HAVE_OMPL
