/// \file bench_scale.cpp
/// \brief Issue 11's figures, each beside its baseline from the same run: for the Intel-Lab log
/// (2D) and the OctoMaps (3D), the held-out AUC and fit time of the sparse Hilbert map trained on
/// all threads beside the same fit on one thread (with the largest weight difference between the
/// two: parallel SGD is the serial SGD over its schedule), the map's memory per observed m^2 / m^3
/// beside a dense grid over the bounding box, and batch occupancy + gradient queries per second
/// beside MRPT's grid look-ups (2D) and OctoMap's OcTree::search (3D) on the same points. The
/// peak resident memory of the process and the load average are printed with every map.
///
/// Hold-out: the Intel log by scan blocks (scan i held out when floor(i / 10) mod 10 = 9), the
/// OctoMaps by points (every K-th of a seeded random order, splitEveryKth).

#include "bench_common.hpp"

#include "sfgmp/classification_metrics.hpp"
#include "sfgmp/hilbert_map.hpp"
#include "sfgmp/io/carmen.hpp"
#include "sfgmp/memory_budget.hpp"
#include "sfgmp/statistics.hpp"

#ifdef SFGMP_HAVE_MRPT
#include "sfgmp/mrpt/grid_baseline.hpp"
#endif
#ifdef SFGMP_HAVE_OCTOMAP
#include "sfgmp/octomap/import.hpp"

#include <octomap/OcTree.h>
#endif

#include <nlohmann/json.hpp>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <optional>
#include <string>
#include <vector>

using namespace sfgmp;
using Clock = std::chrono::steady_clock;

namespace {

// Median points/s of `repeats` passes of `pass` over n points on `threads` threads.
template <class Pass>
double rate(Eigen::Index n, int threads, int repeats, Pass&& pass) {
  omp_set_num_threads(threads);
  std::vector<double> rates;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = Clock::now();
    pass();
    rates.push_back(static_cast<double>(n) / bench::secondsSince(t0));
  }
  omp_set_num_threads(omp_get_num_procs());
  return median(rates);
}

template <int D>
double queriesPerSecond(const HilbertMap<D>& map, const PointSet<D>& x, int threads) {
  Eigen::VectorXd p(x.rows());
  PointSet<D> g(x.rows(), D);
  return rate(x.rows(), threads, 5, [&] { map.occupancyBatch(x, p, g); });
}

// The held-out points repeated (in order) up to n rows: queries at realistic positions.
template <int D>
PointSet<D> queryPoints(const PointSet<D>& test, Eigen::Index n) {
  PointSet<D> q(std::max(test.rows(), n), D);
  for (Eigen::Index i = 0; i < q.rows(); ++i) q.row(i) = test.row(i % test.rows());
  return q;
}

struct Args {
  std::string dataDir, jsonPath;
  std::vector<std::string> maps{"intel", "geb079", "fr_079", "fr_078_tidyup"};
  int reps = 3;
  int threads = 0;
  int every = 10;
  std::uint64_t seed = 1;
  Eigen::Index queries = 1'000'000;
  bool serial = true;
};

struct Fit {
  double seconds = 0;
  double cpuSeconds = 0;  // process CPU time (all threads): what a loaded machine cannot take away
  ClassificationReport report;
  std::optional<HilbertMapOptions> options;
};

// Fits `reps` times on `threads` threads; the median time, the held-out report and the map.
template <int D>
Fit fitOn(const LabelledPoints<D>& train, const LabelledPoints<D>& test, HilbertMapOptions o,
          int threads, int reps, std::optional<HilbertMap<D>>& map) {
  o.threads = threads;
  std::vector<double> times, cpu;
  for (int r = 0; r < reps; ++r) {
    map.reset();  // the previous map's memory is not held during the next fit
    const auto t0 = Clock::now();
    const std::clock_t c0 = std::clock();
    map.emplace(HilbertMap<D>::fit(train, o));
    cpu.push_back(static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC);
    times.push_back(bench::secondsSince(t0));
  }
  Eigen::VectorXd p(test.size());
  map->occupancyBatch(test.points, p);
  return {median(times), median(cpu), classificationReport(p, test.labels), o};
}

template <int D>
nlohmann::json benchmarkMap(const std::string& name, const LabelledPoints<D>& all,
                            const LabelledPoints<D>& train, const LabelledPoints<D>& test,
                            const Args& args, double importSeconds,
                            const std::function<double(const PointSet<D>&, int)>& baselineRate,
                            const std::string& baselineName, nlohmann::json baseline) {
  const int threads = args.threads > 0 ? args.threads : omp_get_num_procs();
  const int reps = all.size() > 3'000'000 ? 1 : args.reps;
  const HilbertMapOptions o = HilbertMapOptions::defaultsFor(FeatureKind::Sparse, all.resolution);
  std::fprintf(stderr, "%s: %ld train / %ld test points, spacing %.3g m, load %s\n", name.c_str(),
               static_cast<long>(train.size()), static_cast<long>(test.size()), o.spacing,
               bench::loadAverageText().c_str());
  nlohmann::json j;
  j["dimension"] = D;
  j["n_train"] = train.size();
  j["n_test"] = test.size();
  j["import_seconds"] = importSeconds;
  j["spacing"] = o.spacing;
  j["gamma"] = o.gamma;
  j["load_average_before"] = bench::loadAverage();

  std::optional<HilbertMap<D>> serialMap, map;
  if (args.serial && threads > 1) {
    const Fit s = fitOn(train, test, o, 1, reps, serialMap);
    j["fit_1_thread"] = {{"seconds", s.seconds}, {"cpu_seconds", s.cpuSeconds}, {"auc", s.report.auc}, {"nll", s.report.nll},
                         {"accuracy", s.report.accuracy}};
    std::fprintf(stderr, "  1 thread: fit %.3f s (%.3f CPU-s) AUC %.4f\n", s.seconds, s.cpuSeconds,
                 s.report.auc);
    // Keep only the weights: two maps of fr_campus's size need not fit beside each other.
    const Eigen::VectorXd w1 = serialMap->weights();
    serialMap.reset();
    const Fit f = fitOn(train, test, o, threads, reps, map);
    j["fit_threads"] = {{"threads", threads}, {"seconds", f.seconds}, {"cpu_seconds", f.cpuSeconds},
                        {"auc", f.report.auc},
                        {"nll", f.report.nll}, {"accuracy", f.report.accuracy}};
    j["speedup"] = s.seconds / f.seconds;
    j["max_weight_difference_vs_1_thread"] =
        w1.size() == map->weights().size() ? (w1 - map->weights()).cwiseAbs().maxCoeff() : -1.0;
  } else {
    const Fit f = fitOn(train, test, o, threads, reps, map);
    j["fit_threads"] = {{"threads", threads}, {"seconds", f.seconds}, {"cpu_seconds", f.cpuSeconds},
                        {"auc", f.report.auc},
                        {"nll", f.report.nll}, {"accuracy", f.report.accuracy}};
  }
  std::fprintf(stderr, "  %d threads: fit %.3f s (%.3f CPU-s) AUC %.4f\n", threads,
               j["fit_threads"]["seconds"].get<double>(),
               j["fit_threads"]["cpu_seconds"].get<double>(), j["fit_threads"]["auc"].get<double>());

  const MapMemory m = mapMemory(*map, train.points);
  j["memory"] = {{"map_bytes", m.bytes},
                 {"blocks", m.blocks},
                 {"n_features", map->features().size()},
                 {"observed", m.observed},
                 {"unit", D == 2 ? "m^2" : "m^3"},
                 {"bytes_per_observed", m.bytesPerObserved},
                 {"bounding_box_grid_bytes", m.boundingBoxGridBytes}};

  const PointSet<D> q = queryPoints<D>(test.points, args.queries);
  j["queries"] = {{"points", q.rows()},
                  {"sfgmp_1_thread", queriesPerSecond(*map, q, 1)},
                  {"sfgmp_threads", queriesPerSecond(*map, q, threads)}};
  if (baselineRate) {
    baseline["1_thread"] = baselineRate(q, 1);
    baseline["threads"] = baselineRate(q, threads);
    j["queries"][baselineName] = baseline;
  }
  j["peak_resident_bytes"] = bench::peakResidentBytes();
  j["load_average_after"] = bench::loadAverage();
  return j;
}

nlohmann::json benchmarkIntel(const Args& args) {
  const auto t0 = Clock::now();
  const io::CarmenLog carmen = io::readCarmenLog(args.dataDir + "/intel/intel.gfs.log");
  // Training points: the default sampling (with the surface band); held-out test points: the
  // reference sampling of the held-out scans, the test set of bench_hilbert and of the grid.
  ScanSamplingOptions sampling;
  sampling.seed = 1;
  const LabelledPoints<2> all = scansToPoints(carmen.scans, sampling);
  const double importSeconds = bench::secondsSince(t0);
  LabelledPoints<2> train, test, unused;
  splitByScanBlocks(all, 10, 10, train, unused);
  ScanSamplingOptions testSampling = ScanSamplingOptions::reference();
  testSampling.seed = 1;
  splitByScanBlocks(scansToPoints(carmen.scans, testSampling), 10, 10, unused, test);
  std::function<double(const PointSet<2>&, int)> baselineRate;
  nlohmann::json baseline;
#ifdef SFGMP_HAVE_MRPT
  std::vector<LaserScan> trainScans;
  for (std::size_t i = 0; i < carmen.scans.size(); ++i)
    if (!isHeldOut(static_cast<int>(i), 10, 10)) trainScans.push_back(carmen.scans[i]);
  sfgmp::mrpt::GridBaselineOptions go;
  go.resolution = 0.05;
  auto grid = std::make_shared<sfgmp::mrpt::OccupancyGridBaseline>(all.bounds(), go);
  baseline["insert_seconds"] = grid->insert(trainScans);
  baseline["auc"] = classificationReport(grid->probabilities(test.points), test.labels).auc;
  baseline["resolution"] = go.resolution;
  baselineRate = [grid](const PointSet<2>& q, int threads) {
    return grid->lookupsPerSecond(q, threads, 5);
  };
#endif
  return benchmarkMap<2>("intel", all, train, test, args, importSeconds, baselineRate,
                         "mrpt_grid_5cm_getPos", baseline);
}

#ifdef SFGMP_HAVE_OCTOMAP
nlohmann::json benchmarkOctomap(const std::string& name, const Args& args) {
  const std::string path = args.dataDir + "/octomap/" + name + ".bt";
  const auto t0 = Clock::now();
  const LabelledPoints<3> all = sfgmp::octomap::octomapToPoints(path);
  const double importSeconds = bench::secondsSince(t0);
  LabelledPoints<3> train, test;
  splitEveryKth(all, args.every, args.seed, train, test);
  // The tree itself answers look-ups by descending to the leaf that holds a point.
  auto tree = std::make_shared<::octomap::OcTree>(path);
  nlohmann::json baseline = {{"resolution", tree->getResolution()}};
  auto baselineRate = [tree](const PointSet<3>& q, int threads) {
    std::vector<double> p(static_cast<std::size_t>(q.rows()));
    return rate(q.rows(), threads, 5, [&] {
#pragma omp parallel for schedule(static)
      for (Eigen::Index i = 0; i < q.rows(); ++i) {
        const ::octomap::OcTreeNode* n = tree->search(q(i, 0), q(i, 1), q(i, 2));
        p[static_cast<std::size_t>(i)] = n ? n->getOccupancy() : 0.5;
      }
    });
  };
  return benchmarkMap<3>(name, all, train, test, args, importSeconds, baselineRate,
                         "octomap_search", baseline);
}
#endif

void benchmark(const Args& args) {
  nlohmann::json j;
  j["threads_available"] = omp_get_num_procs();
  j["load_average_start"] = bench::loadAverage();
  j["memory_budget_bytes"] = defaultMemoryBudget();
  for (const std::string& name : args.maps) {
    if (name == "intel") {
      j["maps"][name] = benchmarkIntel(args);
    } else {
#ifdef SFGMP_HAVE_OCTOMAP
      j["maps"][name] = benchmarkOctomap(name, args);
#else
      throw std::runtime_error("map " + name + " needs the OctoMap importer (not built)");
#endif
    }
  }
  j["load_average_end"] = bench::loadAverage();

  std::printf("\nSparse Hilbert maps at scale (%d threads available; load average %s at the start,"
              " %s at the end)\n\n",
              omp_get_num_procs(),
              bench::loadAverageText(j["load_average_start"].get<std::vector<double>>()).c_str(),
              bench::loadAverageText(j["load_average_end"].get<std::vector<double>>()).c_str());
  std::printf("| map | train / test points | fit 1 thread (s) | fit N threads (s) | speed-up | "
              "AUC 1 thread | AUC N threads | max |w_N - w_1| | peak RSS |\n"
              "|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (auto& [name, m] : j["maps"].items()) {
    const bool serial = m.contains("fit_1_thread");
    std::printf("| %s | %ld / %ld | %s | %.3f (N=%d) | %s | %s | %.4f | %s | %s |\n", name.c_str(),
                m["n_train"].get<long>(), m["n_test"].get<long>(),
                serial ? std::to_string(m["fit_1_thread"]["seconds"].get<double>()).c_str() : "-",
                m["fit_threads"]["seconds"].get<double>(), m["fit_threads"]["threads"].get<int>(),
                serial ? std::to_string(m["speedup"].get<double>()).c_str() : "-",
                serial ? std::to_string(m["fit_1_thread"]["auc"].get<double>()).c_str() : "-",
                m["fit_threads"]["auc"].get<double>(),
                serial ? std::to_string(m["max_weight_difference_vs_1_thread"].get<double>()).c_str()
                       : "-",
                formatBytes(m["peak_resident_bytes"].get<double>()).c_str());
  }
  std::printf("\n| map | map bytes | blocks | observed | bytes per observed | dense bounding-box "
              "grid | ratio |\n|---|---:|---:|---:|---:|---:|---:|\n");
  for (auto& [name, m] : j["maps"].items()) {
    const auto& mem = m["memory"];
    const std::string unit = mem["unit"];
    std::printf("| %s | %s | %ld | %.4g %s | %.4g B/%s | %s | %.3g |\n", name.c_str(),
                formatBytes(mem["map_bytes"].get<double>()).c_str(), mem["blocks"].get<long>(),
                mem["observed"].get<double>(), unit.c_str(),
                mem["bytes_per_observed"].get<double>(), unit.c_str(),
                formatBytes(mem["bounding_box_grid_bytes"].get<double>()).c_str(),
                mem["map_bytes"].get<double>() / mem["bounding_box_grid_bytes"].get<double>());
  }
  std::printf("\n| map | queries | sfgmp occupancy + gradient 1 / N threads (points/s) | baseline "
              "| baseline 1 / N threads (look-ups/s) |\n|---|---:|---:|---|---:|\n");
  for (auto& [name, m] : j["maps"].items()) {
    const auto& q = m["queries"];
    std::string baseName = "-", baseRates = "-";
    for (const char* k : {"mrpt_grid_5cm_getPos", "octomap_search"})
      if (q.contains(k)) {
        baseName = k;
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.3g / %.3g", q[k]["1_thread"].get<double>(),
                      q[k]["threads"].get<double>());
        baseRates = buf;
      }
    std::printf("| %s | %ld | %.3g / %.3g | %s | %s |\n", name.c_str(), q["points"].get<long>(),
                q["sfgmp_1_thread"].get<double>(), q["sfgmp_threads"].get<double>(),
                baseName.c_str(), baseRates.c_str());
  }
  bench::writeJson(args.jsonPath, j);
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  CLI::App app{"Sparse Hilbert maps at scale (issue 11): held-out AUC and fit time on all threads "
               "beside one thread, memory per observed m^2 / m^3 beside a dense bounding-box grid, "
               "batch occupancy + gradient queries beside MRPT grid / OctoMap look-ups; Intel-Lab "
               "(2D) and the OctoMaps (3D).",
               "bench_scale"};
  bench::addDataDir(app, args.dataDir);
  app.add_option("--maps", args.maps,
                 "Maps to run: intel and OctoMap names under DATA/octomap (geb079, fr_079, "
                 "fr_078_tidyup, fr_campus)")
      ->capture_default_str();
  app.add_option("--reps", args.reps, "Timed fits per thread count (the median is reported; "
                                      "maps of more than 3e6 points are fitted once)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--threads", args.threads, "Training and query threads; 0: all processors")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--holdout-every", args.every, "OctoMaps: hold out every K-th point")
      ->capture_default_str()
      ->check(CLI::Range(2, 1000000));
  app.add_option("--seed", args.seed, "OctoMaps: seed of the hold-out order")->capture_default_str();
  app.add_option("--queries", args.queries, "Query points (the held-out points repeated)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_flag("!--no-serial", args.serial, "Skip the one-thread fits (the baseline of the "
                                            "speed-up and of the parallel AUC)");
  app.add_option("--json", args.jsonPath, "Write every figure as JSON to this file");
  return bench::run(app, argc, argv, [&] { benchmark(args); });
}
