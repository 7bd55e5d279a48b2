/// \file cmd_convert.cpp
/// \brief `sfgmp convert`: a laser log (CARMEN, MRPT rawlog or simple map), an OctoMap or a point
/// file to a training dataset, with a hold-out split: by blocks of scans for inputs made of scans,
/// by points in a seeded random order for the others; or a laser log to an MRPT rawlog / simple
/// map.

#include "command.hpp"
#include "option_args.hpp"

#include "sfgmp/dataset.hpp"
#include "sfgmp/io/carmen.hpp"
#include "sfgmp/io/dataset_file.hpp"

#ifdef SFGMP_HAVE_MRPT
#include "sfgmp/mrpt/rawlog.hpp"
#endif
#ifdef SFGMP_HAVE_OCTOMAP
#include "sfgmp/octomap/import.hpp"
#endif

#include "sfgmp/random.hpp"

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
  // How beams become points: the ScanSamplingOptions fields (but seed, which the flag below
  // sets for every input) as --range-limit, --free-per-metre, ...
  OptionArgs beams;
  double maxPoints = 0;
  // OctoMap inputs: the OctomapImportOptions fields as --tree.* (.bt, .ot) and the
  // ScanGraphImportOptions fields as --graph.* (.graph), but those the flags above set.
  OptionArgs imports;
  // Options given on the command line (not just defaulted): each must apply to the input.
  struct {
    bool blockSize = false, maxPoints = false, lenient = false, seed = false;
  } given;
};

// The kinds of input, by extension: they decide how points are made, how the hold-out works
// and which options apply.
enum class InputKind { CarmenLog, MrptLog, OctomapTree, ScanGraph, PointFile };

std::string extension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  for (auto& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

InputKind inputKind(const std::string& ext) {
  if (ext == ".bt" || ext == ".ot") return InputKind::OctomapTree;
  if (ext == ".graph") return InputKind::ScanGraph;
  if (ext == ".hds" || ext == ".csv") return InputKind::PointFile;
  if (ext == ".rawlog" || ext == ".simplemap") return InputKind::MrptLog;
  return InputKind::CarmenLog;
}

bool heldOutByScans(InputKind kind) {
  return kind == InputKind::CarmenLog || kind == InputKind::MrptLog || kind == InputKind::ScanGraph;
}

// An option given for an input it does not apply to is an error, never silently ignored.
void rejectOptionsThatDoNotApply(const ConvertOptions& o, InputKind kind, const std::string& input) {
  const bool beams = heldOutByScans(kind);  // inputs whose beams are sampled into points
  auto reject = [&](bool given, const char* name, const std::string& why) {
    if (given) throw CLI::ValidationError(name, "does not apply to '" + input + "': " + why);
  };
  reject(o.given.blockSize && !beams, "--block-size",
         "it has no scans, so its points are held out one by one in a seeded random order");
  if (o.given.blockSize && o.holdoutEvery <= 0)
    throw CLI::ValidationError("--block-size", "needs --holdout-every K");
  // Scan graphs take the range limit and the free points per metre; the rest is for 2D logs.
  const bool log = kind == InputKind::CarmenLog || kind == InputKind::MrptLog;
  for (const char* path : {"rangeLimit", "freePerMetre"})
    reject(o.beams.given(path) && !beams, o.beams.flag(path).c_str(), "it has no laser beams");
  reject(o.beams.given("noReturnCutoff") && !log, "--no-return-cutoff",
         "only laser logs have no-return beams");
  reject(o.beams.given("freeMargin") && !log, "--free-margin",
         "it keeps a 2D log's free points away from the return (scan graphs: --graph.free-margin)");
  for (const char* path : {"surfaceFreeDepth", "surfaceFreeSpacing", "surfaceFreeIncidence"})
    reject(o.beams.given(path) && !log, o.beams.flag(path).c_str(),
           "the surface band is sampled along 2D laser beams (logs)");
  reject(o.given.maxPoints && kind != InputKind::OctomapTree, "--max-points",
         "it caps the points taken from an OctoMap tree (.bt, .ot)");
  reject(o.given.lenient && kind != InputKind::CarmenLog, "--lenient",
         "it skips malformed lines of CARMEN logs");
  reject(o.given.seed && kind == InputKind::PointFile && o.holdoutEvery <= 0, "--seed",
         "a point file is copied as it is unless --holdout-every draws a random hold-out");
  const std::string tree = o.imports.firstGiven("tree."), graph = o.imports.firstGiven("graph.");
  reject(!tree.empty() && kind != InputKind::OctomapTree, tree.c_str(),
         "it is an option of OctoMap trees (.bt, .ot)");
  reject(!graph.empty() && kind != InputKind::ScanGraph, graph.c_str(),
         "it is an option of OctoMap scan graphs (.graph)");
}

bool isScanFile(const std::string& path) {
  const std::string e = extension(path);
  return e == ".rawlog" || e == ".simplemap";
}

// The held-out points of a 2D laser log are its held-out scans sampled without the surface
// band (ScanSamplingOptions::reference): the band is a training device, and a test set without
// it keeps held-out AUCs comparable between sampling choices and with earlier figures.
ScanSamplingOptions testSampling(const ScanSamplingOptions& training) {
  ScanSamplingOptions o = training;
  o.surfaceFreeDepth = 0;
  return o;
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
      splitByScanBlocks(scansToPoints(scans, testSampling(o.sampling)), o.blockSize,
                        o.holdoutEvery, trainPoints, testPoints);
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

// `testSource`, when given, is what the held-out part is taken from (same scans as `all`).
template <int D>
void writeSplit(const ConvertOptions& o, const LabelledPoints<D>& all, bool byScans,
                nlohmann::json& report, const LabelledPoints<D>* testSource = nullptr) {
  if (o.holdoutEvery > 0) {
    LabelledPoints<D> train, test;
    if (byScans && testSource) {
      LabelledPoints<D> unused;
      splitByScanBlocks(all, o.blockSize, o.holdoutEvery, train, unused);
      splitByScanBlocks(*testSource, o.blockSize, o.holdoutEvery, unused, test);
    } else if (byScans)
      splitByScanBlocks(all, o.blockSize, o.holdoutEvery, train, test);
    else  // its own stream of random numbers, apart from the sampling's
      splitEveryKth(all, o.holdoutEvery, mixSeed(o.sampling.seed ^ 0x686f6c646f7574ULL), train,
                    test);
    report["holdout"] = byScans ? "scan blocks" : "points";
    io::saveDataset(train, o.output);
    if (!o.testOutput.empty()) io::saveDataset(test, o.testOutput);
    report["n_train"] = train.size();
    report["n_test"] = test.size();
    // What was written (the held-out part may come from testSource).
    report["n_points"] = train.size() + test.size();
    report["n_occupied"] =
        (train.labels.array() == 1).count() + (test.labels.array() == 1).count();
  } else {
    io::saveDataset(all, o.output);
    report["n_train"] = all.size();
    report["n_test"] = 0;
    report["n_points"] = all.size();
    report["n_occupied"] = (all.labels.array() == 1).count();
  }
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
  const InputKind kind = inputKind(ext);
  rejectOptionsThatDoNotApply(o, kind, input);
  Progress progress("convert", !o.common.quiet);
  if (kind == InputKind::PointFile) {
    progress.update(0.1, "reading points");
    if (io::datasetDimension(input) == 3)
      writeSplit<3>(o, io::loadDataset<3>(input), false, report);
    else
      writeSplit<2>(o, io::loadDataset<2>(input), false, report);
    report["n_scans"] = 0;
  } else if (kind == InputKind::OctomapTree || kind == InputKind::ScanGraph) {
#ifdef SFGMP_HAVE_OCTOMAP
    progress.update(0.1, "reading octree");
    LabelledPoints<3> points;
    if (ext == ".graph") {
      octomap::ScanGraphImportOptions so;
      so.maxRange = o.sampling.rangeLimit;
      so.freePerMetre = o.sampling.freePerMetre;
      so.seed = o.sampling.seed;
      o.imports.apply(so, "graph.");
      points = octomap::scanGraphToPoints(input, so);
    } else {
      octomap::OctomapImportOptions io;
      io.seed = o.sampling.seed;
      io.maxPoints = static_cast<std::int64_t>(o.maxPoints);
      o.imports.apply(io, "tree.");
      points = octomap::octomapToPoints(input, io);
    }
    report["n_scans"] = points.scan.size() ? points.scan.maxCoeff() + 1 : 0;
    progress.update(0.8, "writing");
    writeSplit<3>(o, points, kind == InputKind::ScanGraph, report);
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
    if (o.holdoutEvery > 0 && o.sampling.surfaceFreeDepth > 0) {
      const LabelledPoints<2> reference = scansToPoints(scans, testSampling(o.sampling));
      writeSplit<2>(o, points, true, report, &reference);
    } else {
      writeSplit<2>(o, points, true, report);
    }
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
      "Turn a laser log (CARMEN .log/.clf, MRPT .rawlog / .simplemap), an OctoMap (.bt/.ot,\n"
      "ScanGraph .graph) or a point file (.hds, .csv) into a training dataset (.hds native binary,\n"
      "or .csv): an occupied point at each return, max(1, floor(d * free-per-metre)) free points\n"
      "uniformly along each beam of length d, and for a 2D laser log with --surface-free-depth a\n"
      "surface band of free points just before each return (ScanSamplingOptions); a tree gives its\n"
      "leaves' centres. Inputs made of\n"
      "scans hold out blocks of scans, the others single points in a seeded random order. An\n"
      "option that does not apply to the input is an error.\n"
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
                  "Hold out every K-th block of scans for logs and scan graphs (scan i is held "
                  "out when floor(i / B) mod K = K - 1), every K-th point of a seeded random order "
                  "(--seed) for OctoMap trees and point files; 0 keeps all")
      ->check(CLI::NonNegativeNumber);
  auto* blockSize = cmd->add_option("--block-size", o->blockSize,
                                    "Scans per hold-out block B (logs, scan graphs)")
      ->default_val(10)->check(CLI::PositiveNumber);
  cmd->add_option("--test-out", o->testOutput,
                  "Where the held-out points (.hds, .csv; from a laser log sampled without the "
                  "surface band) or scans (.rawlog, .simplemap) go")
      ->check(outputFormat({".hds", ".csv", ".rawlog", ".simplemap"}));
  auto* rawlogFormat = cmd->add_option("--rawlog-format", o->rawlogFormat,
                  "Layout of a .rawlog output: observations (odometry + scan observations) or "
                  "actions (odometry actions from consecutive poses + sensory frames, what "
                  "rbpf-slam needs)")
      ->check(CLI::IsMember({"observations", "actions"}))
      ->default_val("observations");
  o->beams.add<ScanSamplingOptions>(
      *cmd,
      "Beam sampling (laser logs; --range-limit and --free-per-metre also scan graphs; "
      "ScanSamplingOptions)",
      "", {"seed"});
  auto* maxPoints = cmd->add_option("--max-points", o->maxPoints,
                                    "OctoMap trees: cap on the number of points; 0: all")
      ->default_val(0)->check(CLI::NonNegativeNumber);
  auto* seed = cmd->add_option("--seed", o->sampling.seed,
                               "Seed of the free-point sampler, the tree subsample and the point "
                               "hold-out")
      ->default_val(0);
  auto* lenient = cmd->add_flag("--lenient", o->lenient,
                                "Skip (and count) malformed log lines instead of failing (CARMEN)");
  cmd->add_flag("--json", o->common.json, "Print one JSON object on stdout");
  addCommonOptions(*cmd, o->common);
#ifdef SFGMP_HAVE_OCTOMAP
  o->imports.add<octomap::OctomapImportOptions>(
      *cmd, "OctoMap tree options (.bt, .ot; OctomapImportOptions)", "tree.",
      {"maxPoints", "seed"});
  o->imports.add<octomap::ScanGraphImportOptions>(
      *cmd, "Scan graph options (.graph; ScanGraphImportOptions)", "graph.",
      {"maxRange", "freePerMetre", "seed"});
#endif
  cmd->callback([=] {
    o->given = {blockSize->count() > 0, maxPoints->count() > 0, lenient->count() > 0,
                seed->count() > 0};
    o->beams.apply(o->sampling);
    o->rawlogFormatGiven = rawlogFormat->count() > 0;
    run(*o);
  });
});

}  // namespace
}  // namespace sfgmp::cli
