/// \file cmd_convert.cpp
/// \brief `sfgmp convert`: a laser log (CARMEN, MRPT rawlog or simple map) or an OctoMap to a
/// training dataset, or a laser log to an MRPT rawlog / simple map, with a block hold-out split.

#include "command.hpp"

#include "sfgmp/dataset.hpp"
#include "sfgmp/io/carmen.hpp"
#include "sfgmp/io/dataset_file.hpp"

#ifdef SFGMP_HAVE_MRPT
#include "sfgmp/mrpt/rawlog.hpp"
#endif
#ifdef SFGMP_HAVE_OCTOMAP
#include "sfgmp/octomap/import.hpp"
#endif

#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>

namespace sfgmp::cli {
namespace {

struct ConvertOptions {
  CommonOptions common;
  std::string input, output, testOutput;
  int holdoutEvery = 0;
  int blockSize = 10;
  bool lenient = false;
  std::string rawlogFormat = "observations";
  bool rawlogFormatGiven = false;
  ScanSamplingOptions sampling;
  double maxPoints = 0;
};

std::string extension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  for (auto& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

bool isScanFile(const std::string& path) {
  const std::string e = extension(path);
  return e == ".rawlog" || e == ".simplemap";
}

#ifdef SFGMP_HAVE_MRPT
void writeScans(const std::vector<LaserScan>& scans, const std::string& path,
                const mrpt::RawlogWriteOptions& options) {
  if (extension(path) == ".simplemap")
    mrpt::writeSimplemap(scans, path, options);
  else
    mrpt::writeRawlogScans(scans, path, options);
}
#endif

// A laser log rewritten for MRPT: the training scans to o.output (.rawlog or .simplemap), the
// held-out ones to o.testOutput, as scans (.rawlog, .simplemap) or as labelled points sampled
// exactly as a dataset output would sample them (.hds, .csv), for `sfgmp eval`.
void writeMrptScans(const ConvertOptions& o, const std::vector<LaserScan>& scans,
                    Progress& progress, nlohmann::json& report) {
#ifdef SFGMP_HAVE_MRPT
  mrpt::RawlogWriteOptions wo;
  wo.format = mrpt::rawlogFormatFromString(o.rawlogFormat);
  std::vector<LaserScan> train, test;
  for (size_t i = 0; i < scans.size(); ++i)
    (o.holdoutEvery > 0 && isHeldOut(static_cast<int>(i), o.blockSize, o.holdoutEvery) ? test
                                                                                       : train)
        .push_back(scans[i]);
  progress.update(0.6, "writing scans");
  writeScans(train, o.output, wo);
  report["n_train_scans"] = train.size();
  report["n_test_scans"] = test.size();
  if (extension(o.output) == ".rawlog") report["rawlog_format"] = toString(wo.format);
  if (!o.testOutput.empty()) {
    if (isScanFile(o.testOutput)) {
      writeScans(test, o.testOutput, wo);
    } else {
      progress.update(0.8, "sampling held-out beams");
      LabelledPoints<2> trainPoints, testPoints;
      splitByScanBlocks(scansToPoints(scans, o.sampling), o.blockSize, o.holdoutEvery,
                        trainPoints, testPoints);
      io::saveDataset(testPoints, o.testOutput);
      report["n_test"] = testPoints.size();
    }
  }
#else
  (void)scans;
  (void)progress;
  (void)report;
  throw std::runtime_error("'" + o.output + "': this build has no MRPT support for " +
                           extension(o.output) + " files");
#endif
}

template <int D>
void writeSplit(const ConvertOptions& o, const LabelledPoints<D>& all, nlohmann::json& report) {
  if (o.holdoutEvery > 0) {
    LabelledPoints<D> train, test;
    splitByScanBlocks(all, o.blockSize, o.holdoutEvery, train, test);
    io::saveDataset(train, o.output);
    if (!o.testOutput.empty()) io::saveDataset(test, o.testOutput);
    report["n_train"] = train.size();
    report["n_test"] = test.size();
  } else {
    io::saveDataset(all, o.output);
    report["n_train"] = all.size();
    report["n_test"] = 0;
  }
  report["n_points"] = all.size();
  report["n_occupied"] = (all.labels.array() == 1).count();
  report["dimension"] = D;
}

void run(const ConvertOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string input = resolveInput(o.input, o.common);
  if (!o.testOutput.empty() && o.holdoutEvery <= 0)
    throw CLI::ValidationError("--test-out", "needs --holdout-every K");
  if (o.rawlogFormatGiven && extension(o.output) != ".rawlog" &&
      extension(o.testOutput) != ".rawlog")
    throw CLI::ValidationError("--rawlog-format", "applies to a .rawlog output only, not '" +
                                                      o.output + "'");
  nlohmann::json report;
  report["input"] = input;
  report["output"] = o.output;
  const std::string ext = extension(input);
  Progress progress("convert", !o.common.quiet);
  if (ext == ".bt" || ext == ".ot" || ext == ".graph") {
#ifdef SFGMP_HAVE_OCTOMAP
    progress.update(0.1, "reading octree");
    LabelledPoints<3> points;
    if (ext == ".graph") {
      octomap::ScanGraphImportOptions so;
      so.maxRange = o.sampling.rangeLimit;
      so.freePerMetre = o.sampling.freePerMetre;
      so.seed = o.sampling.seed;
      points = octomap::scanGraphToPoints(input, so);
    } else {
      octomap::OctomapImportOptions io;
      io.seed = o.sampling.seed;
      io.maxPoints = static_cast<std::int64_t>(o.maxPoints);
      points = octomap::octomapToPoints(input, io);
    }
    report["n_scans"] = points.scan.size() ? points.scan.maxCoeff() + 1 : 0;
    progress.update(0.8, "writing");
    writeSplit<3>(o, points, report);
#else
    throw std::runtime_error("'" + input + "': this build has no OctoMap support");
#endif
  } else {
    std::vector<LaserScan> scans;
    progress.update(0.05, "reading log");
    if (ext == ".rawlog" || ext == ".simplemap") {
#ifdef SFGMP_HAVE_MRPT
      scans = ext == ".rawlog" ? mrpt::readRawlogScans(input) : mrpt::readSimplemapScans(input);
#else
      throw std::runtime_error("'" + input + "': this build has no MRPT support for " + ext +
                               " files");
#endif
    } else {
      io::CarmenOptions co;
      co.lenient = o.lenient;
      const io::CarmenLog log = io::readCarmenLog(input, co);
      scans = log.scans;
      report["malformed_lines"] = log.malformedLines;
      if (log.malformedLines > 0 && !o.common.quiet)
        std::cerr << "sfgmp convert: skipped " << log.malformedLines << " malformed lines of "
                  << input << " (--lenient)\n";
    }
    if (scans.empty()) throw std::runtime_error("'" + input + "' holds no laser scans");
    report["n_scans"] = scans.size();
    if (isScanFile(o.output)) {  // log format conversion
      writeMrptScans(o, scans, progress, report);
      progress.finish();
      report["seconds"] =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (o.common.json) {
        printJson(report);
      } else {
        std::cout << "wrote " << report["n_train_scans"] << " scans to " << o.output;
        if (!o.testOutput.empty()) std::cout << " and the held-out ones to " << o.testOutput;
        std::cout << "\n";
      }
      return;
    }
    if (!o.testOutput.empty() && isScanFile(o.testOutput))
      throw CLI::ValidationError("--test-out",
                                 "'" + o.testOutput + "' holds scans: it needs a .rawlog or "
                                 ".simplemap output (-o) too");
    progress.update(0.5, "sampling beams");
    const LabelledPoints<2> points = scansToPoints(scans, o.sampling);
    progress.update(0.8, "writing");
    writeSplit<2>(o, points, report);
  }
  progress.update(1.0);
  progress.finish();
  report["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (o.common.json) {
    printJson(report);
  } else {
    std::cout << "wrote " << report["n_train"] << " points to " << o.output;
    if (!o.testOutput.empty()) std::cout << " and " << report["n_test"] << " to " << o.testOutput;
    std::cout << " (" << report["n_scans"] << " scans)\n";
  }
}

const Register reg("convert", [](CLI::App& app) {
  auto o = std::make_shared<ConvertOptions>();
  auto* cmd = app.add_subcommand(
      "convert",
      "Turn a laser log (CARMEN .log/.clf, MRPT .rawlog) or an OctoMap (.bt/.ot, ScanGraph .graph)\n"
      "into a training dataset (.hds native binary, or .csv): an occupied point at each return,\n"
      "max(1, floor(d * free-per-metre)) free points uniformly along each beam of length d.\n"
      "With an output ending in .rawlog or .simplemap, a laser log is rewritten for MRPT instead\n"
      "(an mrpt::maps::CSimpleMap, or a rawlog in --rawlog-format), the training scans to -o and\n"
      "the held-out ones to --test-out: as scans (.rawlog, .simplemap) or as labelled points\n"
      "(.hds, .csv) for `sfgmp eval`.");
  cmd->add_option("LOG", o->input, "Input log or map (relative paths also tried in the data dir)")
      ->required();
  cmd->add_option("-o,--output", o->output,
                  "Training dataset to write (.hds or .csv), or the scans (.rawlog, .simplemap)")
      ->required()
      ->check(outputFormat({".hds", ".csv", ".rawlog", ".simplemap"}));
  cmd->add_option("--holdout-every", o->holdoutEvery,
                  "Hold out every K-th block of scans (scan i is held out when "
                  "floor(i / B) mod K = K - 1); 0 keeps all")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--block-size", o->blockSize, "Scans per block B")
      ->default_val(10)->check(CLI::PositiveNumber);
  cmd->add_option("--test-out", o->testOutput,
                  "Where the held-out points (.hds, .csv) or scans (.rawlog, .simplemap) go")
      ->check(outputFormat({".hds", ".csv", ".rawlog", ".simplemap"}));
  auto* rawlogFormat = cmd->add_option("--rawlog-format", o->rawlogFormat,
                  "Layout of a .rawlog output: observations (odometry + scan observations) or "
                  "actions (odometry actions from consecutive poses + sensory frames, what "
                  "rbpf-slam needs)")
      ->check(CLI::IsMember({"observations", "actions"}))
      ->default_val("observations");
  cmd->add_option("--range-limit", o->sampling.rangeLimit, "Drop returns farther than this (m)")
      ->default_val(40.0)->check(CLI::PositiveNumber);
  cmd->add_option("--free-per-metre", o->sampling.freePerMetre,
                  "Free samples per metre of beam (min one per beam)")
      ->default_val(0.5)->check(CLI::NonNegativeNumber);
  cmd->add_option("--no-return-cutoff", o->sampling.noReturnCutoff,
                  "Free points along no-return beams up to this range (m); 0: none")
      ->default_val(0.0)->check(CLI::NonNegativeNumber);
  cmd->add_option("--max-points", o->maxPoints, "OctoMaps: cap on the number of points; 0: all")
      ->default_val(0)->check(CLI::NonNegativeNumber);
  cmd->add_option("--seed", o->sampling.seed, "Seed of the free-point sampler")->default_val(0);
  cmd->add_flag("--lenient", o->lenient, "Skip (and count) malformed log lines instead of failing");
  cmd->add_flag("--json", o->common.json, "Print one JSON object on stdout");
  addCommonOptions(*cmd, o->common);
  cmd->callback([o, rawlogFormat] {
    o->rawlogFormatGiven = rawlogFormat->count() > 0;
    run(*o);
  });
});

}  // namespace
}  // namespace sfgmp::cli
