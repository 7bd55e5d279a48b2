/// \file cmd_fit.cpp
/// \brief `sfgmp fit`: train a Hilbert map on a dataset and save it.

#include "command.hpp"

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
  std::string dataset, output, features = "sparse";
  std::optional<int> components, epochs;
  std::optional<double> gamma, spacing, l2, l1, learningRate, cutoff, margin;
  std::uint64_t seed = 0;
};

// Options: the defaults for the feature kind and the data's resolution, then what was given.
HilbertMapOptions optionsFor(const FitOptions& o, double dataResolution) {
  HilbertMapOptions options =
      HilbertMapOptions::defaultsFor(featureKindFromString(o.features), dataResolution);
  if (o.components) options.components = *o.components;
  if (o.epochs) options.epochs = *o.epochs;
  if (o.spacing) {
    options.spacing = *o.spacing;
    if (options.features == FeatureKind::Sparse)
      options.gamma = HilbertMapOptions::defaultGammaFor(options.spacing);
  }
  if (o.gamma) options.gamma = *o.gamma;
  if (o.l2) options.l2 = *o.l2;
  if (o.l1) options.l1 = *o.l1;
  if (o.learningRate) options.learningRate = *o.learningRate;
  if (o.cutoff) options.cutoff = *o.cutoff;
  if (o.margin) options.margin = *o.margin;
  options.seed = o.seed;
  try {
    options.validate();
  } catch (const InvalidArgument& e) {
    throw CLI::ValidationError("fit", e.what());
  }
  return options;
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
  cmd->add_option("-o,--output", o->output, "Map file to write (.hmap)")->required();
  cmd->add_option("--features", o->features, "Kernel approximation")
      ->default_val("sparse")
      ->check(CLI::IsMember({"sparse", "fourier", "nystrom"}));
  cmd->add_option("--components", o->components,
                  "Fourier/Nystrom: number of features (default 1000 / 300)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--gamma", o->gamma,
                  "RBF kernel exp(-gamma |x - x'|^2) in 1/m^2 (default: sparse 0.6 / spacing^2, "
                  "i.e. 60 at 0.1 m; 2 otherwise)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--spacing", o->spacing,
                  "Sparse: feature lattice spacing in m (default: max(0.1, the data's resolution), "
                  "e.g. an OctoMap's leaf size: never finer than the data)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--cutoff", o->cutoff, "Sparse: kernel values below this are zero (1e-3)");
  cmd->add_option("--margin", o->margin, "Grid/map extent beyond the data in m (1.0)");
  cmd->add_option("--epochs", o->epochs, "SGD passes over the data (default 2)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--l2", o->l2, "L2 penalty per observation (1e-6)");
  cmd->add_option("--l1", o->l1, "L1 penalty per observation (0)");
  cmd->add_option("--learning-rate", o->learningRate,
                  "Initial SGD step eta_0; eta_t = eta_0 / (1 + t / 2e5) (default 0.5)");
  cmd->add_option("--seed", o->seed, "Seed of the features and of the SGD order")->default_val(0);
  cmd->add_flag("--json", o->common.json,
                "Print one JSON object (train_seconds, n_points, n_features, spacing, gamma, "
                "map_bytes, observed_measure, bytes_per_observed, ...) on stdout");
  addCommonOptions(*cmd, o->common);
  cmd->callback([o] { run(*o); });
});

}  // namespace
}  // namespace sfgmp::cli
