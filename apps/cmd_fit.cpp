/// \file cmd_fit.cpp
/// \brief `sfgmp fit`: train a Hilbert map on a dataset and save it.

#include "command.hpp"
#include "option_args.hpp"

#include "sfgmp/hilbert_map.hpp"
#include "sfgmp/io/dataset_file.hpp"
#include "sfgmp/io/map_file.hpp"

#include <chrono>
#include <iostream>
#include <memory>

namespace sfgmp::cli {
namespace {

struct FitOptions {
  CommonOptions common;
  std::string dataset, output;
  OptionArgs map;  // every HilbertMapOptions field
};

template <int D>
void fitAndSave(const FitOptions& o, const std::string& input, const HilbertMapOptions& options) {
  const LabelledPoints<D> data = io::loadDataset<D>(input);
  Progress progress("fit", !o.common.quiet);
  const auto t0 = std::chrono::steady_clock::now();
  const HilbertMap<D> map = HilbertMap<D>::fit(
      data, options, [&](double f, const char* msg) { progress.update(f, msg); });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  progress.finish();
  io::saveMap(map, o.output);
  if (o.common.json) {
    printJson({{"train_seconds", seconds},
               {"n_points", data.size()},
               {"n_features", map.features().size()},
               {"features", toString(options.features)},
               {"dimension", D},
               {"output", o.output}});
  } else {
    std::cout << "fitted " << toString(options.features) << " Hilbert map (" << map.features().size()
              << " features) on " << data.size() << " points in " << seconds << " s -> "
              << o.output << "\n";
  }
}

void run(const FitOptions& o) {
  const std::string input = resolveInput(o.dataset, o.common);
  // The kind of features picks the defaults of the other fields (HilbertMapOptions::defaultsFor);
  // the options given on the command line override them.
  HilbertMapOptions kind;
  o.map.apply(kind);
  HilbertMapOptions options = HilbertMapOptions::defaultsFor(kind.features);
  o.map.apply(options);
  if (io::datasetDimension(input) == 3)
    fitAndSave<3>(o, input, options);
  else
    fitAndSave<2>(o, input, options);
}

const Register reg("fit", [](CLI::App& app) {
  auto o = std::make_shared<FitOptions>();
  auto* cmd = app.add_subcommand(
      "fit",
      "Train a Hilbert map (logistic regression on RBF kernel features, SGD) on a dataset\n"
      "(.hds or CSV with header x,y[,z],label) and save it. Defaults suit the Intel-Lab map.");
  cmd->add_option("DATASET", o->dataset, "Training dataset (.hds or .csv)")->required();
  cmd->add_option("-o,--output", o->output, "Map file to write (.hmap)")
      ->required()
      ->check(outputFormat({".hmap"}));
  o->map.add<HilbertMapOptions>(*cmd, "Hilbert map options (HilbertMapOptions; gamma and "
                                      "components default to 2 and 1000 / 300 for fourier / nystrom)");
  cmd->add_flag("--json", o->common.json,
                "Print one JSON object (train_seconds, n_points, n_features) on stdout");
  addCommonOptions(*cmd, o->common);
  cmd->callback([o] { run(*o); });
});

}  // namespace
}  // namespace sfgmp::cli
