/// \file bench_surface.cpp
/// \brief Where a map puts the surfaces it was trained on, measured on scans it never saw: every
/// return of the held-out Intel-Lab scans (scan i held out when floor(i / 10) mod 10 = 9, the
/// split of `sfgmp convert --holdout-every 10` and bench_hilbert) is cast from its sensor pose
/// through the map (castRay: the first crossing of p >= 0.5) and compared with the range the
/// laser measured. Signed range error = cast - measured: negative when the map's wall stands in
/// front of the real one. Beside it, in the same run and on the same beams, MRPT's 5 cm
/// COccupancyGridMap2D built from the same training scans, cast the same way (p = 1 - P(free),
/// unknown cells 0.5 count as reached, as PlannerSimple2D reads them), and the held-out AUC of
/// every map on one fixed test set (the reference sampling of the held-out scans, seed 1, as in
/// bench_hilbert). Two Hilbert maps are fitted on the same training scans: with the reference
/// pipeline's sampling (ScanSamplingOptions::surfaceFreeDepth = 0) and with the sampling given
/// on the command line (default: the surface band of the default features, surfaceBandFor).

#include "bench_common.hpp"

#include "sfgmp/classification_metrics.hpp"
#include "sfgmp/hilbert_map.hpp"
#include "sfgmp/io/carmen.hpp"
#include "sfgmp/mrpt/grid_baseline.hpp"
#include "sfgmp/raycast.hpp"
#include "sfgmp/statistics.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <string>
#include <vector>

using namespace sfgmp;

namespace {

struct Args {
  std::string dataDir, jsonPath;
  ScanSamplingOptions sampling =
      ScanSamplingOptions{}.surfaceBandFor(HilbertMapOptions{}.gamma, HilbertMapOptions{}.cutoff);
  double beyond = 1.0;
  double tolerance = 0.05;
  int reps = 3;
};

// Signed range errors (m) of every held-out return cast through `field`; +infinity when the ray
// did not reach p = 0.5 within `beyond` metres past the measured range.
std::vector<double> rangeErrors(const OccupancyField<2>& field,
                                const std::vector<LaserScan>& scans, const Args& args) {
  std::vector<double> errors;
  std::vector<RayHit> hits;
  for (const LaserScan& s : scans) {
    std::vector<double> measured;
    std::vector<Vec<2>> dirs;
    double longest = 0;
    for (size_t b = 0; b < s.ranges.size(); ++b) {
      const double d = s.ranges[b];
      if (!(d > 0) || d >= s.maxRange || d > args.sampling.rangeLimit) continue;
      measured.push_back(d);
      dirs.emplace_back(std::cos(s.theta + s.angles[b]), std::sin(s.theta + s.angles[b]));
      longest = std::max(longest, d);
    }
    if (measured.empty()) continue;
    PointSet<2> directions(static_cast<Eigen::Index>(dirs.size()), 2);
    for (size_t i = 0; i < dirs.size(); ++i) directions.row(static_cast<Eigen::Index>(i)) = dirs[i];
    RayCastOptions ro;
    ro.maxRange = longest + args.beyond;
    castRays<2>(field, Vec<2>(s.x, s.y), directions, ro, hits);
    for (size_t i = 0; i < hits.size(); ++i) {
      const bool reached = hits[i].hit && hits[i].range <= measured[i] + args.beyond;
      errors.push_back(reached ? hits[i].range - measured[i]
                               : std::numeric_limits<double>::infinity());
    }
  }
  return errors;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  if (!std::isfinite(v[hi])) return v[hi];
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

nlohmann::json errorSummary(const std::vector<double>& e, double tolerance) {
  long within = 0, within2 = 0, missed = 0;
  for (double x : e) {
    within += std::abs(x) <= tolerance;
    within2 += std::abs(x) <= 2 * tolerance;
    missed += !std::isfinite(x);
  }
  const double n = static_cast<double>(e.size());
  return {{"beams", e.size()},
          {"median", quantile(e, 0.5)},
          {"q25", quantile(e, 0.25)},
          {"q75", quantile(e, 0.75)},
          {"within_tolerance", within / n},
          {"within_twice_tolerance", within2 / n},
          {"missed", missed / n}};
}

void benchmark(const Args& args) {
  const io::CarmenLog carmen = io::readCarmenLog(args.dataDir + "/intel/intel.gfs.log");
  std::vector<LaserScan> trainScans, testScans;
  for (size_t i = 0; i < carmen.scans.size(); ++i)
    (isHeldOut(static_cast<int>(i), 10, 10) ? testScans : trainScans).push_back(carmen.scans[i]);

  // The fixed test set: the reference sampling of the held-out scans (bench_hilbert's).
  ScanSamplingOptions reference = args.sampling;
  reference.surfaceFreeDepth = 0;
  ScanSamplingOptions testSampling = ScanSamplingOptions::reference();
  testSampling.seed = 1;
  LabelledPoints<2> unused, test;
  splitByScanBlocks(scansToPoints(carmen.scans, testSampling), 10, 10, unused, test);

  nlohmann::json j;
  j["split"] = {{"block_size", 10}, {"every", 10}, {"train_scans", trainScans.size()},
                {"test_scans", testScans.size()}, {"test_points", test.size()}};
  j["tolerance"] = args.tolerance;
  j["load_before"] = bench::loadAverage();

  struct Row {
    std::string name;
    nlohmann::json figures;
  };
  std::vector<Row> rows;
  Box<2> bounds;
  for (const auto& [name, sampling] :
       {std::pair<std::string, ScanSamplingOptions>{"hilbert_reference_sampling", reference},
        std::pair<std::string, ScanSamplingOptions>{"hilbert_surface_band", args.sampling}}) {
    LabelledPoints<2> train, heldOut;
    splitByScanBlocks(scansToPoints(carmen.scans, sampling), 10, 10, train, heldOut);
    bounds = train.bounds();
    std::vector<double> wall, cpu;
    std::unique_ptr<HilbertMap<2>> map;
    for (int r = 0; r < args.reps; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      const std::clock_t c0 = std::clock();
      map = std::make_unique<HilbertMap<2>>(HilbertMap<2>::fit(train, HilbertMapOptions{}));
      cpu.push_back(static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC);
      wall.push_back(bench::secondsSince(t0));
    }
    Eigen::VectorXd p(test.size());
    map->occupancyBatch(test.points, p);
    nlohmann::json f = errorSummary(rangeErrors(*map, testScans, args), args.tolerance);
    f["auc"] = classificationReport(p, test.labels).auc;
    f["train_points"] = train.size();
    f["fit_seconds"] = median(wall);
    f["fit_cpu_seconds"] = median(cpu);
    f["surface_free_depth"] = sampling.surfaceFreeDepth;
    f["surface_free_spacing"] = sampling.surfaceFreeSpacing;
    f["surface_free_incidence"] = sampling.surfaceFreeIncidence;
    f["free_per_metre"] = sampling.freePerMetre;
    rows.push_back({name, f});
    std::fprintf(stderr, "%s: fitted in %.2f s, AUC %.4f\n", name.c_str(), median(wall),
                 f["auc"].get<double>());
  }
  {
    sfgmp::mrpt::OccupancyGridBaseline grid(bounds);
    const double insertSeconds = grid.insert(trainScans);
    const sfgmp::mrpt::GridOccupancyField field(grid.grid());
    nlohmann::json f = errorSummary(rangeErrors(field, testScans, args), args.tolerance);
    f["auc"] = classificationReport(grid.probabilities(test.points), test.labels).auc;
    f["insert_seconds"] = insertSeconds;
    f["resolution"] = grid.grid().getResolution();
    rows.push_back({"mrpt_grid_5cm", f});
  }
  j["load_after"] = bench::loadAverage();

  std::printf("Held-out Intel-Lab returns (%ld scans) cast through each map: signed range error "
              "(cast - measured, m; a ray that does not reach p = 0.5 within %.1f m past the "
              "return counts as +inf)\n\n",
              static_cast<long>(testScans.size()), args.beyond);
  std::printf("| map | beams | median | q25 | q75 | within %.0f cm | within %.0f cm | missed | "
              "held-out AUC | fit / insert (s) |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
              args.tolerance * 100, 2 * args.tolerance * 100);
  for (const Row& r : rows) {
    const auto& f = r.figures;
    const double t = f.contains("fit_seconds") ? f["fit_seconds"].get<double>()
                                               : f["insert_seconds"].get<double>();
    std::printf("| %s | %ld | %+.3f | %+.3f | %+.3f | %.3f | %.3f | %.3f | %.4f | %.3f |\n",
                r.name.c_str(), f["beams"].get<long>(), f["median"].get<double>(),
                f["q25"].get<double>(), f["q75"].get<double>(),
                f["within_tolerance"].get<double>(), f["within_twice_tolerance"].get<double>(),
                f["missed"].get<double>(), f["auc"].get<double>(), t);
    j["maps"][r.name] = f;
  }
  std::printf("\nsurface band: depth %.3f m, spacing %.3f m (%s), free per metre %.2f; load %s\n",
              args.sampling.surfaceFreeDepth, args.sampling.surfaceFreeSpacing,
              args.sampling.surfaceFreeIncidence ? "across the surface" : "along the beam",
              args.sampling.freePerMetre, bench::loadAverageText().c_str());
  bench::writeJson(args.jsonPath, j);
  std::printf("%s\n", j.dump().c_str());
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  CLI::App app{"Held-out Intel-Lab beams cast through the Hilbert map (reference sampling and the "
               "surface band) and through MRPT's 5 cm grid from the same training scans: signed "
               "range error against the measured ranges, and held-out AUC.",
               "bench_surface"};
  bench::addDataDir(app, args.dataDir);
  app.add_option("--surface-free-depth", args.sampling.surfaceFreeDepth,
                 "ScanSamplingOptions::surfaceFreeDepth of the second map (m)")
      ->capture_default_str();
  app.add_option("--surface-free-spacing", args.sampling.surfaceFreeSpacing,
                 "ScanSamplingOptions::surfaceFreeSpacing of the second map (m)")
      ->capture_default_str();
  app.add_option("--surface-free-incidence", args.sampling.surfaceFreeIncidence,
                 "ScanSamplingOptions::surfaceFreeIncidence of the second map (true / false)")
      ->capture_default_str();
  app.add_option("--free-per-metre", args.sampling.freePerMetre,
                 "ScanSamplingOptions::freePerMetre of both maps")
      ->capture_default_str();
  app.add_option("--beyond", args.beyond, "How far past the measured range a ray is followed (m)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--tolerance", args.tolerance, "The 'within' band of the table (m)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--reps", args.reps, "Timed fits of each map (the median is reported)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--json", args.jsonPath, "Write every figure as JSON to this file");
  return bench::run(app, argc, argv, [&] {
    args.sampling.validate();
    benchmark(args);
  });
}
