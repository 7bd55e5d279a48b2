/// \file bench_hilbert.cpp
/// \brief Issue 2's figures in one run on one Intel-Lab split: fit time and held-out AUC of each
/// feature type beside MRPT's COccupancyGridMap2D fed the same scans (5 cm and 10 cm), and query
/// throughput (occupancy + gradient, 1 and 2 threads) beside MRPT grid look-ups. With --out it
/// also writes the split as CSV for the scikit-learn half of the benchmark (run_bench.py).
///
/// Test points are sampled the reference's way: each return plus max(1, floor(d / 2)) free points
/// per beam, ranges <= 40 m (ScanSamplingOptions::reference()); scan i is held out when
/// floor(i / 10) mod 10 = 9. The sparse map trains on the default sampling (with the surface band),
/// the Fourier and Nystrom maps on the reference sampling (the band is sized for gamma 60).

#include "bench_common.hpp"

#include "sfgmp/classification_metrics.hpp"
#include "sfgmp/hilbert_map.hpp"
#include "sfgmp/io/carmen.hpp"
#include "sfgmp/io/dataset_file.hpp"
#include "sfgmp/statistics.hpp"

#ifdef SFGMP_HAVE_MRPT
#include "sfgmp/mrpt/grid_baseline.hpp"
#endif

#include <nlohmann/json.hpp>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

using namespace sfgmp;
using Clock = std::chrono::steady_clock;

namespace {

double seconds(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Occupancy + gradient throughput (points/s) on `threads` threads: median of `repeats` passes.
double queriesPerSecond(const HilbertMap<2>& map, const PointSet<2>& x, int threads, int repeats) {
  omp_set_num_threads(threads);
  Eigen::VectorXd p(x.rows());
  PointSet<2> g(x.rows(), 2);
  std::vector<double> rates;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = Clock::now();
    map.occupancyBatch(x, p, g);
    rates.push_back(static_cast<double>(x.rows()) / seconds(t0));
  }
  omp_set_num_threads(omp_get_num_procs());
  return median(rates);
}

struct Args {
  std::string dataDir, out, jsonPath;
  int reps = 3;
  int seeds = 3;
  std::vector<std::string> features = {"sparse", "fourier", "nystrom"};
};

void benchmark(const Args& args) {
  const std::string log = args.dataDir + "/intel/intel.gfs.log";
  const std::string& out = args.out;
  const int reps = args.reps;

  const io::CarmenLog carmen = io::readCarmenLog(log);
  ScanSamplingOptions sampling;  // the default sampling, with the surface band
  sampling.seed = 1;
  const LabelledPoints<2> all = scansToPoints(carmen.scans, sampling);
  LabelledPoints<2> train, test, unused, referenceTrain;
  splitByScanBlocks(all, 10, 10, train, unused);
  ScanSamplingOptions testSampling = ScanSamplingOptions::reference();  // the reference scheme
  testSampling.seed = 1;
  splitByScanBlocks(scansToPoints(carmen.scans, testSampling), 10, 10, referenceTrain, test);
  std::vector<LaserScan> trainScans;
  for (size_t i = 0; i < carmen.scans.size(); ++i)
    if (!isHeldOut(static_cast<int>(i), 10, 10)) trainScans.push_back(carmen.scans[i]);
  std::fprintf(stderr, "intel: %zu scans, %ld train / %ld test points\n", carmen.scans.size(),
               static_cast<long>(train.size()), static_cast<long>(test.size()));
  if (!out.empty()) {
    std::filesystem::create_directories(out);
    io::saveDataset(train, out + "/train.csv");
    io::saveDataset(test, out + "/test.csv");
  }

  nlohmann::json j;
  j["split"] = {{"block_size", 10}, {"every", 10}, {"n_train", train.size()},
                {"n_test", test.size()}, {"n_scans", carmen.scans.size()}};
  j["threads_available"] = omp_get_num_procs();

  // --- Hilbert maps, each feature type with its defaults --------------------------------------
  std::unique_ptr<HilbertMap<2>> sparseMap;
  for (const std::string& name : args.features) {
    const FeatureKind kind = featureKindFromString(name);
    const HilbertMapOptions o = HilbertMapOptions::defaultsFor(kind);
    std::vector<double> times, cpuTimes;
    std::unique_ptr<HilbertMap<2>> map;
    for (int r = 0; r < reps; ++r) {
      const auto t0 = Clock::now();
      const std::clock_t c0 = std::clock();  // CPU time of all threads: steadier under load
      // The surface band is sized for the sparse features' kernel (gamma 60); the global
      // approximations (gamma 2) train on the reference sampling (README, "How laser scans
      // become training data").
      map = std::make_unique<HilbertMap<2>>(
          HilbertMap<2>::fit(kind == FeatureKind::Sparse ? train : referenceTrain, o));
      cpuTimes.push_back(static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC);
      times.push_back(seconds(t0));
    }
    Eigen::VectorXd p(test.size());
    map->occupancyBatch(test.points, p);
    const auto r = classificationReport(p, test.labels);
    j["sfgmp"][toString(kind)] = {{"fit_seconds", median(times)},
                                  {"fit_cpu_seconds", median(cpuTimes)}, {"auc", r.auc},
                                  {"accuracy", r.accuracy}, {"nll", r.nll},
                                  {"n_features", map->features().size()},
                                  {"gamma", o.gamma}, {"epochs", o.epochs}};
    std::fprintf(stderr, "sfgmp %-8s fit %.3f s  AUC %.4f\n", toString(kind).c_str(),
                 median(times), r.auc);
    // The global approximations draw their features with the seed: their AUC over seeds
    // 0 .. seeds-1 (seed 0 is the timed fit above), compared with scikit-learn's over the same
    // random_state values.
    if (kind != FeatureKind::Sparse) {
      std::vector<double> aucs = {r.auc};
      for (int s = 1; s < args.seeds; ++s) {
        HilbertMapOptions os = o;
        os.seed = static_cast<std::uint64_t>(s);
        const HilbertMap<2> m = HilbertMap<2>::fit(referenceTrain, os);
        m.occupancyBatch(test.points, p);
        aucs.push_back(classificationReport(p, test.labels).auc);
        std::fprintf(stderr, "sfgmp %-8s seed %d AUC %.4f\n", toString(kind).c_str(), s, aucs.back());
      }
      j["sfgmp"][toString(kind)]["auc_by_seed"] = aucs;
    }
    if (kind == FeatureKind::Sparse) sparseMap = std::move(map);
  }

  // Query throughput on the held-out points (realistic positions), repeated to ~1M queries; the
  // sparse map's only, beside MRPT's grid.
  if (!sparseMap) {
    std::printf("\nHilbert maps on Intel-Lab, held-out scan blocks (B = 10, every 10th), %ld test "
                "points\n\n| model | fit (s) | AUC | accuracy | NLL |\n|---|---:|---:|---:|---:|\n",
                static_cast<long>(test.size()));
    for (auto& [k, v] : j["sfgmp"].items())
      std::printf("| sfgmp %s (%d features) | %.3f | %.4f | %.4f | %.4f |\n", k.c_str(),
                  v["n_features"].get<int>(), v["fit_seconds"].get<double>(),
                  v["auc"].get<double>(), v["accuracy"].get<double>(), v["nll"].get<double>());
    bench::writeJson(args.jsonPath, j);
    return;
  }
  PointSet<2> queries(std::max<Eigen::Index>(test.size(), 1000000), 2);
  for (Eigen::Index i = 0; i < queries.rows(); ++i) queries.row(i) = test.points.row(i % test.size());
  j["queries"]["sfgmp_sparse_1_thread"] = queriesPerSecond(*sparseMap, queries, 1, 5);
  j["queries"]["sfgmp_sparse_2_threads"] = queriesPerSecond(*sparseMap, queries, 2, 5);

#ifdef SFGMP_HAVE_MRPT
  for (double res : {0.05, 0.10}) {
    sfgmp::mrpt::GridBaselineOptions go;
    go.resolution = res;
    sfgmp::mrpt::OccupancyGridBaseline grid(all.bounds(), go);
    const double insertSeconds = grid.insert(trainScans);
    const Eigen::VectorXd p = grid.probabilities(test.points);
    const auto r = classificationReport(p, test.labels);
    const std::string key = "mrpt_grid_" + std::to_string(static_cast<int>(res * 100 + 0.5)) + "cm";
    j["mrpt"][key] = {{"insert_seconds", insertSeconds}, {"auc", r.auc}, {"accuracy", r.accuracy},
                      {"nll", r.nll}, {"resolution", res}};
    j["queries"][key + "_1_thread"] = grid.lookupsPerSecond(queries, 1, 5);
    j["queries"][key + "_2_threads"] = grid.lookupsPerSecond(queries, 2, 5);
    std::fprintf(stderr, "mrpt grid %.2f m insert %.3f s  AUC %.4f\n", res, insertSeconds, r.auc);
  }
#endif

  // --- Table ------------------------------------------------------------------------------------
  std::printf("\nHilbert maps on Intel-Lab, held-out scan blocks (B = 10, every 10th), %ld test points\n\n",
              static_cast<long>(test.size()));
  std::printf("| model | fit / insert (s) | AUC | accuracy | NLL |\n|---|---:|---:|---:|---:|\n");
  for (auto& [k, v] : j["sfgmp"].items())
    std::printf("| sfgmp %s (%d features) | %.3f | %.4f | %.4f | %.4f |\n", k.c_str(),
                v["n_features"].get<int>(), v["fit_seconds"].get<double>(), v["auc"].get<double>(),
                v["accuracy"].get<double>(), v["nll"].get<double>());
  if (j.contains("mrpt"))
    for (auto& [k, v] : j["mrpt"].items())
      std::printf("| MRPT COccupancyGridMap2D %.0f cm | %.3f | %.4f | %.4f | %.4f |\n",
                  v["resolution"].get<double>() * 100, v["insert_seconds"].get<double>(),
                  v["auc"].get<double>(), v["accuracy"].get<double>(), v["nll"].get<double>());
  std::printf("\n| queries (points/s) | 1 thread | 2 threads |\n|---|---:|---:|\n");
  std::printf("| sfgmp sparse occupancy + gradient | %.3g | %.3g |\n",
              j["queries"]["sfgmp_sparse_1_thread"].get<double>(),
              j["queries"]["sfgmp_sparse_2_threads"].get<double>());
  if (j.contains("mrpt"))
    for (const char* k : {"mrpt_grid_5cm", "mrpt_grid_10cm"})
      std::printf("| MRPT %s getPos | %.3g | %.3g |\n", k + 5,
                  j["queries"][std::string(k) + "_1_thread"].get<double>(),
                  j["queries"][std::string(k) + "_2_threads"].get<double>());
  const double auc = j["sfgmp"]["sparse"]["auc"], fit = j["sfgmp"]["sparse"]["fit_seconds"];
  std::printf("\nTargets: AUC >= 0.95: %.4f %s; fit <= 3 s: %.3f s %s", auc,
              auc >= 0.95 ? "PASS" : "FAIL", fit, fit <= 3.0 ? "PASS" : "FAIL");
  if (j.contains("mrpt")) {
    const double grid5 = j["mrpt"]["mrpt_grid_5cm"]["auc"];
    std::printf("; AUC >= MRPT 5 cm grid (%.4f): ratio %.4f %s", grid5, auc / grid5,
                auc >= grid5 ? "PASS" : "FAIL");
    j["targets"]["auc_vs_grid5"] = auc >= grid5;
  }
  std::printf("\n");
  j["targets"]["auc_ge_0_95"] = auc >= 0.95;
  j["targets"]["fit_le_3s"] = fit <= 3.0;
  bench::writeJson(args.jsonPath, j);
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  CLI::App app{"Hilbert maps on one Intel-Lab split: fit time and held-out AUC of each feature "
               "type beside MRPT's occupancy grid (5 and 10 cm), and query throughput beside "
               "grid look-ups.",
               "bench_hilbert"};
  bench::addDataDir(app, args.dataDir);
  app.add_option("--out", args.out, "Also write the split as train.csv / test.csv here");
  app.add_option("--seeds", args.seeds,
                 "Fourier / Nystrom: AUC over seeds 0 .. N-1 (the fit is timed at seed 0)")
      ->check(CLI::PositiveNumber);
  app.add_option("--features", args.features,
                 "Feature kinds to fit (sparse, fourier, nystrom); queries and MRPT's grid run "
                 "with sparse")
      ->delimiter(',')
      ->capture_default_str()
      ->check(CLI::IsMember({"sparse", "fourier", "nystrom"}));
  app.add_option("--reps", args.reps, "Timed fits of each map (the median is reported)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--json", args.jsonPath, "Write every figure as JSON to this file");
  return bench::run(app, argc, argv, [&] { benchmark(args); });
}
