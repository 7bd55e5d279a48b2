/// \file cmd_fit.cpp
/// \brief `sfgmp fit`: train a Hilbert map on a dataset and save it.

#include "command.hpp"
#include "option_args.hpp"

#include "sfgmp/hilbert_map.hpp"
#include "sfgmp/io/dataset_file.hpp"
#include "sfgmp/io/map_file.hpp"
#include "sfgmp/memory_budget.hpp"

#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>

namespace sfgmp::cli {
namespace {

struct FitOptions {
  CommonOptions common;
  std::string dataset, output;
  OptionArgs map;  // every HilbertMapOptions field
};

// Options: the defaults for the feature kind and the data's resolution, then the fields given
// on the command line (HilbertMapOptions::withGiven).
HilbertMapOptions optionsFor(const FitOptions& o, double dataResolution) {
  HilbertMapOptions values;
  o.map.apply(values);
  std::vector<std::string> given;
  for (const std::string& path : fieldPaths<HilbertMapOptions>())
    if (o.map.given(path)) given.push_back(path);
  return HilbertMapOptions::withGiven(values, given, dataResolution);
}

// What the map costs beside what it covers (mapMemory).
template <int D>
nlohmann::json memoryReport(const HilbertMap<D>& map, const LabelledPoints<D>& data) {
  const MapMemory m = mapMemory(map, data.points);
  nlohmann::json j;
  j["map_bytes"] = map.memoryBytes();
  if (map.features().kind() != FeatureKind::Sparse) return j;
  j["n_blocks"] = m.blocks;
  j["measure_unit"] = D == 2 ? "m^2" : "m^3";
  j["observed_measure"] = m.observed;
  j["bytes_per_observed"] = m.bytesPerObserved;
  j["bounding_box_grid_bytes"] = m.boundingBoxGridBytes;
  return j;
}

template <int D>
void fitAndSave(const FitOptions& o, const std::string& input) {
  const LabelledPoints<D> data = io::loadDataset<D>(input);
  const HilbertMapOptions options = optionsFor(o, data.resolution);
  Progress progress("fit", !o.common.quiet);
  const auto t0 = std::chrono::steady_clock::now();
  std::optional<HilbertMap<D>> fitted;
  try {
    fitted.emplace(HilbertMap<D>::fit(
        data, options, [&](double f, const char* msg) { progress.update(f, msg); }));
  } catch (const ResourceLimit& e) {
    throw ResourceLimit(input + ": " + e.what());
  }
  const HilbertMap<D>& map = *fitted;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  progress.finish();
  io::saveMap(map, o.output);
  nlohmann::json report = {{"train_seconds", seconds},
                           {"n_points", data.size()},
                           {"n_features", map.features().size()},
                           {"features", toString(options.features)},
                           {"gamma", options.gamma},
                           {"dimension", D},
                           {"output", o.output}};
  if (options.features == FeatureKind::Sparse) {
    report["spacing"] = options.spacing;
    report["data_resolution"] = data.resolution;
  }
  report.update(memoryReport(map, data));
  if (o.common.json) {
    printJson(report);
  } else {
    std::cout << "fitted " << toString(options.features) << " Hilbert map (" << map.features().size()
              << " features, " << formatBytes(static_cast<double>(map.memoryBytes())) << ") on "
              << data.size() << " points in " << seconds << " s -> " << o.output << "\n";
  }
}

void run(const FitOptions& o) {
  const std::string input = resolveInput(o.dataset, o.common);
  optionsFor(o, 0);  // bad options fail before the data are read
  if (io::datasetDimension(input) == 3)
    fitAndSave<3>(o, input);
  else
    fitAndSave<2>(o, input);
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
  o->map.add<HilbertMapOptions>(*cmd, "Hilbert map options (HilbertMapOptions; sparse spacing defaults to max(0.1 m, the "
                                      "data's resolution) and gamma to 0.6 / spacing^2; fourier / nystrom to gamma 2, "
                                      "1000 / 300 components, learning rate 5, decay steps 3e4, "
                                      "5 epochs, random centres)");
  cmd->add_flag("--json", o->common.json,
                "Print one JSON object (train_seconds, n_points, n_features, spacing, gamma, "
                "map_bytes, observed_measure, bytes_per_observed, ...) on stdout");
  addCommonOptions(*cmd, o->common);
  cmd->callback([o] { run(*o); });
});

}  // namespace
}  // namespace sfgmp::cli
