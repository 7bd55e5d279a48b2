/// \file cmd_export.cpp
/// \brief `sfgmp export`: a 3D Hilbert map as an OctoMap tree (.bt / .ot), for octovis, ROS and
/// other OctoMap tools. Built only with the OctoMap plugin.

#ifdef SFGMP_HAVE_OCTOMAP

#include "command.hpp"
#include "option_args.hpp"

#include "sfgmp/io/map_file.hpp"
#include "sfgmp/octomap/export.hpp"

#include <iostream>
#include <memory>

namespace sfgmp::cli {
namespace {

struct ExportOptions {
  CommonOptions common;
  std::string map, output;
  OptionArgs tree;  // every OctomapExportOptions field
};

void run(const ExportOptions& o) {
  const std::string input = resolveInput(o.map, o.common);
  const io::MapFile mf = io::loadMap(input);
  if (mf.dimension != 3)
    throw std::runtime_error("'" + input + "' is a " + std::to_string(mf.dimension) +
                             "D map; an OcTree holds 3D maps only");
  octomap::OctomapExportOptions options;
  o.tree.apply(options);
  octomap::OctomapExportReport r;
  try {
    r = octomap::exportOcTree(*mf.map3, o.output, options);
  } catch (const InvalidArgument& e) {
    throw std::runtime_error(e.what());  // the map's bounds or the path: an input error
  }
  if (o.common.json) {
    printJson({{"output", o.output},
               {"format", r.binary ? "bt" : "ot"},
               {"resolution", r.resolution},
               {"grid_leaves", r.gridLeaves},
               {"occupied_leaves", r.occupiedLeaves},
               {"free_leaves", r.freeLeaves},
               {"unknown_leaves", r.unknownLeaves},
               {"tree_nodes", r.treeNodes},
               {"bounds", {{r.bounds.lo[0], r.bounds.lo[1], r.bounds.lo[2]},
                           {r.bounds.hi[0], r.bounds.hi[1], r.bounds.hi[2]}}}});
  } else {
    std::cout << "wrote " << o.output << ": " << r.occupiedLeaves << " occupied, "
              << r.freeLeaves << " free, " << r.unknownLeaves << " unknown leaves of "
              << r.resolution << " m (" << r.treeNodes << " tree nodes)\n";
  }
}

const Register reg("export", [](CLI::App& app) {
  auto o = std::make_shared<ExportOptions>();
  auto* cmd = app.add_subcommand(
      "export",
      "Write a 3D Hilbert map as an OctoMap OcTree: every leaf of a grid over the map's bounds\n"
      "gets the map's log-odds at its centre. .ot keeps the log-odds per leaf; .bt keeps\n"
      "occupied (p >= 0.5) / free only (OctoMap's binary format). Leaves near p = 0.5 (see\n"
      "--unknown-band) stay unknown.");
  cmd->add_option("MAP", o->map, "3D map file (.hmap)")->required();
  cmd->add_option("-o,--output", o->output, "Tree to write (.bt or .ot)")->required();
  o->tree.add<octomap::OctomapExportOptions>(*cmd, "Tree options (OctomapExportOptions)");
  cmd->add_flag("--json", o->common.json,
                "Print one JSON object (leaf counts, resolution, bounds) on stdout");
  addCommonOptions(*cmd, o->common);
  cmd->callback([o] { run(*o); });
});

}  // namespace
}  // namespace sfgmp::cli

#endif  // SFGMP_HAVE_OCTOMAP
