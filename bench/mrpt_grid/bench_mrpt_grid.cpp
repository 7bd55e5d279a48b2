/// \file bench_mrpt_grid.cpp
/// \brief MRPT's COccupancyGridMap2D on the Intel-Lab split of issue 2 (blocks of 10 scans,
/// every 10th held out; test points the reference's way: each return plus max(1, floor(d / 2))
/// free points per beam, ranges <= 40 m): held-out AUC, accuracy and NLL at 5 and 10 cm, with
/// MRPT's own beam layout and with the exact beam angles (GridBaselineOptions::exactBeamAngles),
/// insertion time and look-up throughput; and the log written as a rawlog and read back
/// (scans, poses and ranges compared, grid AUC recomputed from the rawlog's scans).
///
/// usage: bench_mrpt_grid [--data-dir DIR] [--json FILE]   (--help)

#include "bench_common.hpp"

#include "sfgmp/classification_metrics.hpp"
#include "sfgmp/dataset.hpp"
#include "sfgmp/io/atomic_file.hpp"
#include "sfgmp/io/carmen.hpp"
#include "sfgmp/mrpt/grid_baseline.hpp"
#include "sfgmp/mrpt/rawlog.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

namespace {

namespace bench = sfgmp::bench;

struct GridFigures {
  double insertSeconds = 0, lookups1 = 0, lookups2 = 0;
  sfgmp::ClassificationReport report;
};

GridFigures measureGrid(const std::vector<sfgmp::LaserScan>& train,
                        const sfgmp::LabelledPoints<2>& test, const sfgmp::Box<2>& bounds,
                        double resolution, bool exact) {
  sfgmp::mrpt::GridBaselineOptions o;
  o.resolution = resolution;
  o.exactBeamAngles = exact;
  sfgmp::mrpt::OccupancyGridBaseline grid(bounds, o);
  GridFigures f;
  f.insertSeconds = grid.insert(train);
  f.report = sfgmp::classificationReport(grid.probabilities(test.points), test.labels);
  // Look-ups at the held-out points, repeated to 1M queries.
  sfgmp::PointSet<2> queries(std::max<Eigen::Index>(test.size(), 1000000), 2);
  for (Eigen::Index i = 0; i < queries.rows(); ++i)
    queries.row(i) = test.points.row(i % test.size());
  f.lookups1 = grid.lookupsPerSecond(queries, 1, 5);
  f.lookups2 = grid.lookupsPerSecond(queries, 2, 5);
  return f;
}

struct Args {
  std::string dataDir, jsonPath;
};

void benchmark(const Args& args) {
  const std::string log = args.dataDir + "/intel/intel.gfs.log";
  const auto carmen = sfgmp::io::readCarmenLog(log);

  // The held-out test set: the reference sampling (no surface band), as in bench_hilbert.
  sfgmp::ScanSamplingOptions sampling = sfgmp::ScanSamplingOptions::reference();
  sampling.seed = 1;
  const auto all = sfgmp::scansToPoints(carmen.scans, sampling);
  sfgmp::LabelledPoints<2> train, test;
  sfgmp::splitByScanBlocks(all, 10, 10, train, test);
  std::vector<sfgmp::LaserScan> trainScans;
  for (size_t i = 0; i < carmen.scans.size(); ++i)
    if (!sfgmp::isHeldOut(static_cast<int>(i), 10, 10)) trainScans.push_back(carmen.scans[i]);
  const sfgmp::Box<2> bounds = all.bounds();

  nlohmann::json j;
  j["split"] = {{"n_scans", carmen.scans.size()}, {"n_train_scans", trainScans.size()},
                {"n_test_points", test.size()}};
  std::printf(
      "| grid | beam layout | insert (s) | AUC | accuracy | NLL | look-ups/s 1 thr | 2 thr |\n"
      "|---|---|---|---|---|---|---|---|\n");
  for (double res : {0.05, 0.10})
    for (bool exact : {true, false}) {
      const GridFigures f = measureGrid(trainScans, test, bounds, res, exact);
      const std::string key = std::to_string(static_cast<int>(std::lround(res * 100))) + "cm_" +
                              (exact ? "exact" : "mrpt");
      j["grid"][key] = {{"insert_seconds", f.insertSeconds}, {"auc", f.report.auc},
                        {"accuracy", f.report.accuracy}, {"nll", f.report.nll},
                        {"lookups_per_second_1", f.lookups1}, {"lookups_per_second_2", f.lookups2}};
      std::printf("| %.0f cm | %s | %.3f | %.4f | %.4f | %.4f | %.3g | %.3g |\n", res * 100,
                  exact ? "exact angles" : "MRPT aperture/N", f.insertSeconds, f.report.auc,
                  f.report.accuracy, f.report.nll, f.lookups1, f.lookups2);
    }

  // CARMEN -> rawlog -> scans: the same scans, and the same grid.
  const auto dir = std::filesystem::temp_directory_path() / "sfgmp_bench_mrpt_grid";
  std::filesystem::create_directories(dir);
  const std::string rawlog = (dir / "intel.rawlog").string();
  sfgmp::mrpt::writeRawlogScans(carmen.scans, rawlog);
  const auto back = sfgmp::mrpt::readRawlogScans(rawlog);
  double poseError = 0, headingError = 0, rangeError = 0;
  long noReturnMismatch = 0;
  for (size_t k = 0; k < std::min(back.size(), carmen.scans.size()); ++k) {
    const auto& a = carmen.scans[k];
    const auto& b = back[k];
    poseError = std::max({poseError, std::abs(a.x - b.x), std::abs(a.y - b.y)});
    for (size_t i = 0; i < a.ranges.size(); ++i) {
      headingError = std::max(headingError, std::abs(std::remainder(
                                                (a.theta + a.angles[i]) - (b.theta + b.angles[i]),
                                                2 * M_PI)));
      const bool na = a.ranges[i] >= a.maxRange, nb = b.ranges[i] >= b.maxRange;
      if (na != nb) ++noReturnMismatch;
      if (!na && !nb) rangeError = std::max(rangeError, std::abs(a.ranges[i] - b.ranges[i]));
    }
  }
  std::vector<sfgmp::LaserScan> backTrain;
  for (size_t i = 0; i < back.size(); ++i)
    if (!sfgmp::isHeldOut(static_cast<int>(i), 10, 10)) backTrain.push_back(back[i]);
  const GridFigures viaRawlog = measureGrid(backTrain, test, bounds, 0.05, true);
  j["rawlog"] = {{"bytes", std::filesystem::file_size(rawlog)}, {"scans_read", back.size()},
                 {"max_pose_error_m", poseError}, {"max_heading_error_rad", headingError},
                 {"max_range_error_m", rangeError}, {"no_return_mismatches", noReturnMismatch},
                 {"grid_5cm_auc", viaRawlog.report.auc}};
  std::printf("\nrawlog round trip: %zu of %zu scans, %ju bytes; max |pose| error %.2g m, "
              "heading %.2g rad, range %.2g m, %ld no-return mismatches; 5 cm grid AUC from the "
              "rawlog's scans %.4f\n",
              back.size(), carmen.scans.size(),
              static_cast<std::uintmax_t>(std::filesystem::file_size(rawlog)), poseError,
              headingError, rangeError, noReturnMismatch, viaRawlog.report.auc);
  std::filesystem::remove_all(dir);

  bench::writeJson(args.jsonPath, j);
  std::cout << j.dump() << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  CLI::App app{"MRPT's COccupancyGridMap2D on the Intel-Lab split (5 and 10 cm, MRPT's beam "
               "layout and the exact beam angles): held-out AUC, accuracy, NLL, insertion time, "
               "look-up throughput; and the log through a rawlog and back.",
               "bench_mrpt_grid"};
  bench::addDataDir(app, args.dataDir);
  app.add_option("--json", args.jsonPath, "Write every figure as JSON to this file");
  return bench::run(app, argc, argv, [&] { benchmark(args); });
}
