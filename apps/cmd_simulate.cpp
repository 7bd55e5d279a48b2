/// \file cmd_simulate.cpp
/// \brief `sfgmp simulate`: the simulation study of the paper's §IV-A (Figs. 1-4), written as
/// JSON, a markdown table and the map images (sfgmp::experiments; figures: sfgmp.plot).

#include "command.hpp"

#include "sfgmp/experiments/simulation.hpp"
#include "sfgmp/io/atomic_file.hpp"

#include <filesystem>
#include <iostream>
#include <memory>

namespace sfgmp::cli {
namespace {

using experiments::SimulationOptions;
using experiments::SimulationReport;

struct SimulateOptions {
  CommonOptions common;
  int seeds = 10;
  std::uint64_t worldSeed = SimulationOptions::defaultWorld().seed;
  std::string out;
};

void run(const SimulateOptions& c) {
  SimulationOptions o;
  o.seeds = c.seeds;
  o.world.seed = c.worldSeed;
  try {
    o.validate();
  } catch (const InvalidArgument& e) {
    throw CLI::ValidationError("simulate", e.what());
  }
  Progress progress("simulate", !c.common.quiet);
  const SimulationReport r =
      experiments::runSimulationStudy(o, [&](double f, const char* msg) { progress.update(f, msg); });
  progress.finish();

  const std::string table = experiments::simulationTable(r);

  if (!c.out.empty()) {
    std::filesystem::create_directories(c.out);
    io::writeFileAtomic(c.out + "/simulation.json", experiments::simulationJson(r));
    io::writeFileAtomic(c.out + "/simulation.md", table);
    experiments::writeSimulationImages(r, c.out);
  }
  if (c.common.json) {
    nlohmann::json s = {{"sfgmp_successes", r.sfgmpSuccesses},
                        {"sfgmp_seeds", static_cast<int>(r.sfgmp.size())},
                        {"rkhs_hilbert_map_successes", r.rkhsMapSuccesses},
                        {"rkhs_hilbert_map_runs", static_cast<int>(r.rkhsMap.size())},
                        {"rkhs_cost_field_collision_free", r.rkhsCost.result.metrics.success},
                        {"rkhs_cost_field_success_on_map", r.rkhsCost.success()},
                        {"world_seed", o.world.seed}};
    if (!c.out.empty()) s["out"] = c.out;
    printJson(s);
  } else {
    std::cout << table;
    if (!c.out.empty())
      std::cout << "\nwrote " << c.out << "/simulation.{json,md} and the map images; figures: "
                << "python3 -m sfgmp.plot simulation " << c.out << "\n";
  }
}

const Register reg("simulate", [](CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  auto* cmd = app.add_subcommand(
      "simulate",
      "The simulation study of §IV-A: a random world and its Hilbert map; RKHS (Marinho et al.\n"
      "2016) on the precomputed cost field (Fig. 1) and on the Hilbert map with N = 5, 50, 100,\n"
      "200 (Fig. 3); SFGMP on the Hilbert map over --seeds seeds (Fig. 4). With --out: JSON, a\n"
      "markdown table and the map images (figures: python3 -m sfgmp.plot simulation DIR).");
  cmd->add_option("--seeds", o->seeds, "SFGMP repetitions")->default_val(10)->check(
      CLI::Range(1, 1000));
  cmd->add_option("--world-seed", o->worldSeed, "Seed of the random world")
      ->default_val(SimulationOptions::defaultWorld().seed);
  cmd->add_option("--out", o->out,
                  "Directory for simulation.json, simulation.md and the map images");
  cmd->add_flag("--json", o->common.json, "Print one JSON summary object on stdout");
  addCommonOptions(*cmd, o->common);
  cmd->callback([o] { run(*o); });
});

}  // namespace
}  // namespace sfgmp::cli
