/// \file CHilbertMap_options.cpp
/// \brief sfgmp::mrpt::CHilbertMap's options (insertion, likelihood, rendering) and its map
/// definition: .ini load / save / dump, validation.

#include "config_parsing.hpp"
#include "sfgmp/mrpt/CHilbertMap.h"

#include <mrpt/config/CConfigFileBase.h>

#include <ostream>
#include <string>

namespace sfgmp::mrpt {
namespace {

using ::mrpt::config::CConfigFileBase;
using namespace detail;  // strict .ini readers

constexpr double kPi = 3.14159265358979323846;

std::string centresName(NystromCentres c) { return c == NystromCentres::Grid ? "grid" : "kmeans"; }

NystromCentres centresFromName(const std::string& section, const std::string& v) {
  if (v == "kmeans") return NystromCentres::KMeans;
  if (v == "grid") return NystromCentres::Grid;
  throw InvalidArgument(where(section, "centres") + " = '" + v + "': expected kmeans or grid");
}

void loadHilbertOptions(const CConfigFileBase& s, const std::string& sec, HilbertMapOptions& o) {
  const std::string kind = rawValue(s, sec, "features");
  if (!kind.empty()) {
    FeatureKind k = FeatureKind::Sparse;
    try {
      k = featureKindFromString(kind);
    } catch (const InvalidArgument&) {
      throw InvalidArgument(where(sec, "features") + " = '" + kind +
                            "': expected sparse, fourier or nystrom");
    }
    // The keys below override the defaults that suit this kind of features.
    if (k != o.features) o = HilbertMapOptions::defaultsFor(k);
  }
  o.gamma = readDouble(s, sec, "gamma", o.gamma);
  o.spacing = readDouble(s, sec, "spacing", o.spacing);
  o.cutoff = readDouble(s, sec, "cutoff", o.cutoff);
  o.components = readInt(s, sec, "components", o.components);
  const std::string centres = rawValue(s, sec, "centres");
  if (!centres.empty()) o.centres = centresFromName(sec, centres);
  o.margin = readDouble(s, sec, "margin", o.margin);
  o.l2 = readDouble(s, sec, "l2", o.l2);
  o.l1 = readDouble(s, sec, "l1", o.l1);
  o.learningRate = readDouble(s, sec, "learningRate", o.learningRate);
  o.decaySteps = readDouble(s, sec, "decaySteps", o.decaySteps);
  o.decayPower = readDouble(s, sec, "decayPower", o.decayPower);
  o.epochs = readInt(s, sec, "epochs", o.epochs);
  o.seed = readSeed(s, sec, "seed", o.seed);
  inSection(sec, [&] { o.validate(); });
}

void dumpHilbertOptions(std::ostream& out, const HilbertMapOptions& o) {
  out << "features                                = " << toString(o.features) << "\n"
      << "gamma                                   = " << o.gamma << "\n"
      << "spacing                                 = " << o.spacing << "\n"
      << "cutoff                                  = " << o.cutoff << "\n"
      << "components                              = " << o.components << "\n"
      << "centres                                 = " << centresName(o.centres) << "\n"
      << "margin                                  = " << o.margin << "\n"
      << "l2                                      = " << o.l2 << "\n"
      << "l1                                      = " << o.l1 << "\n"
      << "learningRate                            = " << o.learningRate << "\n"
      << "decaySteps                              = " << o.decaySteps << "\n"
      << "decayPower                              = " << o.decayPower << "\n"
      << "epochs                                  = " << o.epochs << "\n"
      << "seed                                    = " << o.seed << "\n";
}

}  // namespace

// ============================== TInsertionOptions ==============================

void CHilbertMap::TInsertionOptions::loadFromConfigFile(const CConfigFileBase& s,
                                                        const std::string& sec) {
  rangeLimit = readDouble(s, sec, "rangeLimit", rangeLimit);
  freePerMetre = readDouble(s, sec, "freePerMetre", freePerMetre);
  noReturnCutoff = readDouble(s, sec, "noReturnCutoff", noReturnCutoff);
  freeMargin = readDouble(s, sec, "freeMargin", freeMargin);
  seed = readSeed(s, sec, "seed", seed);
  passes = readInt(s, sec, "passes", passes);
  horizontalTolerance = readDouble(s, sec, "horizontalTolerance", horizontalTolerance);
  inSection(sec, [&] { validate(); });
}

void CHilbertMap::TInsertionOptions::saveToConfigFile(CConfigFileBase& t,
                                                      const std::string& sec) const {
  writeDouble(t, sec, "rangeLimit", rangeLimit, "returns farther than this are dropped (m)");
  writeDouble(t, sec, "freePerMetre", freePerMetre, "free samples per metre of beam (1/m)");
  writeDouble(t, sec, "noReturnCutoff", noReturnCutoff,
          "free samples along no-return beams up to this range (m)");
  writeDouble(t, sec, "freeMargin", freeMargin, "free samples stay this far before a return (m)");
  t.write(sec, "seed", std::to_string(seed), -1, -1, "seed of the free-point sampler");
  t.write(sec, "passes", passes, -1, -1, "SGD passes over each scan's points");
  writeDouble(t, sec, "horizontalTolerance", horizontalTolerance,
          "scans tilted more than this are ignored (rad)");
}

void CHilbertMap::TInsertionOptions::dumpToTextStream(std::ostream& out) const {
  out << "\n----------- [CHilbertMap::TInsertionOptions] ------------\n\n"
      << "rangeLimit                              = " << rangeLimit << "\n"
      << "freePerMetre                            = " << freePerMetre << "\n"
      << "noReturnCutoff                          = " << noReturnCutoff << "\n"
      << "freeMargin                              = " << freeMargin << "\n"
      << "seed                                    = " << seed << "\n"
      << "passes                                  = " << passes << "\n"
      << "horizontalTolerance                     = " << horizontalTolerance << "\n";
}

void CHilbertMap::TInsertionOptions::validate() const {
  if (!(rangeLimit > 0))
    throw InvalidArgument("rangeLimit must be > 0, got " + std::to_string(rangeLimit));
  if (!(freePerMetre >= 0))
    throw InvalidArgument("freePerMetre must be >= 0, got " + std::to_string(freePerMetre));
  if (!(noReturnCutoff >= 0))
    throw InvalidArgument("noReturnCutoff must be >= 0, got " + std::to_string(noReturnCutoff));
  if (!(freeMargin >= 0))
    throw InvalidArgument("freeMargin must be >= 0, got " + std::to_string(freeMargin));
  if (passes < 1) throw InvalidArgument("passes must be >= 1, got " + std::to_string(passes));
  if (!(horizontalTolerance >= 0 && horizontalTolerance < 0.5 * kPi))
    throw InvalidArgument("horizontalTolerance must lie in [0, pi/2), got " +
                          std::to_string(horizontalTolerance));
}

ScanSamplingOptions CHilbertMap::TInsertionOptions::sampling(std::int64_t k) const {
  ScanSamplingOptions s;
  s.rangeLimit = rangeLimit;
  s.freePerMetre = freePerMetre;
  s.noReturnCutoff = noReturnCutoff;
  s.freeMargin = freeMargin;
  s.seed = seed + static_cast<std::uint64_t>(k);
  return s;
}

// ============================== TLikelihoodOptions ==============================

void CHilbertMap::TLikelihoodOptions::loadFromConfigFile(const CConfigFileBase& s,
                                                         const std::string& sec) {
  decimation = readInt(s, sec, "decimation", decimation);
  rangeLimit = readDouble(s, sec, "rangeLimit", rangeLimit);
  probabilityFloor = readDouble(s, sec, "probabilityFloor", probabilityFloor);
  occupiedThreshold = readDouble(s, sec, "occupiedThreshold", occupiedThreshold);
  searchStep = readDouble(s, sec, "searchStep", searchStep);
  searchRadius = readDouble(s, sec, "searchRadius", searchRadius);
  inSection(sec, [&] { validate(); });
}

void CHilbertMap::TLikelihoodOptions::saveToConfigFile(CConfigFileBase& t,
                                                       const std::string& sec) const {
  t.write(sec, "decimation", decimation, -1, -1, "use every decimation-th beam");
  writeDouble(t, sec, "rangeLimit", rangeLimit, "hits farther than this are ignored (m)");
  writeDouble(t, sec, "probabilityFloor", probabilityFloor, "p clipped below this before log");
  writeDouble(t, sec, "occupiedThreshold", occupiedThreshold,
          "matching: obstacle where p exceeds this");
  writeDouble(t, sec, "searchStep", searchStep, "matching: search grid step (m), 0 = auto");
  writeDouble(t, sec, "searchRadius", searchRadius,
          "squareDistanceToClosestCorrespondence radius (m)");
}

void CHilbertMap::TLikelihoodOptions::dumpToTextStream(std::ostream& out) const {
  out << "\n----------- [CHilbertMap::TLikelihoodOptions] ------------\n\n"
      << "decimation                              = " << decimation << "\n"
      << "rangeLimit                              = " << rangeLimit << "\n"
      << "probabilityFloor                        = " << probabilityFloor << "\n"
      << "occupiedThreshold                       = " << occupiedThreshold << "\n"
      << "searchStep                              = " << searchStep << "\n"
      << "searchRadius                            = " << searchRadius << "\n";
}

void CHilbertMap::TLikelihoodOptions::validate() const {
  if (decimation < 1)
    throw InvalidArgument("decimation must be >= 1, got " + std::to_string(decimation));
  if (!(rangeLimit > 0))
    throw InvalidArgument("rangeLimit must be > 0, got " + std::to_string(rangeLimit));
  if (!(probabilityFloor > 0 && probabilityFloor < 1))
    throw InvalidArgument("probabilityFloor must lie in (0, 1), got " +
                          std::to_string(probabilityFloor));
  if (!(occupiedThreshold > 0 && occupiedThreshold < 1))
    throw InvalidArgument("occupiedThreshold must lie in (0, 1), got " +
                          std::to_string(occupiedThreshold));
  if (!(searchStep >= 0))
    throw InvalidArgument("searchStep must be >= 0, got " + std::to_string(searchStep));
  if (!(searchRadius > 0))
    throw InvalidArgument("searchRadius must be > 0, got " + std::to_string(searchRadius));
}

// ============================== TRenderOptions ==============================

void CHilbertMap::TRenderOptions::loadFromConfigFile(const CConfigFileBase& s,
                                                     const std::string& sec) {
  pixelSize = readDouble(s, sec, "pixelSize", pixelSize);
  maxPixels = readInt(s, sec, "maxPixels", maxPixels);
  inSection(sec, [&] { validate(); });
}

void CHilbertMap::TRenderOptions::saveToConfigFile(CConfigFileBase& t,
                                                   const std::string& sec) const {
  writeDouble(t, sec, "pixelSize", pixelSize, "metres per pixel (m)");
  t.write(sec, "maxPixels", maxPixels, -1, -1, "largest image side (pixels)");
}

void CHilbertMap::TRenderOptions::dumpToTextStream(std::ostream& out) const {
  out << "\n----------- [CHilbertMap::TRenderOptions] ------------\n\n"
      << "pixelSize                               = " << pixelSize << "\n"
      << "maxPixels                               = " << maxPixels << "\n";
}

void CHilbertMap::TRenderOptions::validate() const {
  if (!(pixelSize > 0))
    throw InvalidArgument("pixelSize must be > 0, got " + std::to_string(pixelSize));
  if (maxPixels < 16)
    throw InvalidArgument("maxPixels must be >= 16, got " + std::to_string(maxPixels));
}

// ============================== map definition (.ini) ==============================

CHilbertMap::TMapDefinition::TMapDefinition() = default;

void CHilbertMap::TMapDefinition::loadFromConfigFile_map_specific(
    const CConfigFileBase& source, const std::string& prefix) {
  const std::string creation = prefix + "_creationOpts";
  min_x = readDouble(source, creation, "min_x", min_x);
  max_x = readDouble(source, creation, "max_x", max_x);
  min_y = readDouble(source, creation, "min_y", min_y);
  max_y = readDouble(source, creation, "max_y", max_y);
  if (!(min_x < max_x) || !(min_y < max_y))
    throw InvalidArgument("[" + creation + "] the extent must satisfy min_x < max_x and " +
                          "min_y < max_y, got x [" + std::to_string(min_x) + ", " +
                          std::to_string(max_x) + "], y [" + std::to_string(min_y) + ", " +
                          std::to_string(max_y) + "]");
  loadHilbertOptions(source, creation, hilbertOptions);
  insertionOpts.loadFromConfigFile(source, prefix + "_insertOpts");
  likelihoodOpts.loadFromConfigFile(source, prefix + "_likelihoodOpts");
  renderOpts.loadFromConfigFile(source, prefix + "_renderOpts");
}

void CHilbertMap::TMapDefinition::dumpToTextStream_map_specific(std::ostream& out) const {
  out << "min_x                                   = " << min_x << "\n"
      << "max_x                                   = " << max_x << "\n"
      << "min_y                                   = " << min_y << "\n"
      << "max_y                                   = " << max_y << "\n";
  dumpHilbertOptions(out, hilbertOptions);
  insertionOpts.dumpToTextStream(out);
  likelihoodOpts.dumpToTextStream(out);
  renderOpts.dumpToTextStream(out);
}

mrpt::maps::CMetricMap* CHilbertMap::internal_CreateFromMapDefinition(
    const mrpt::maps::TMetricMapInitializer& def) {
  const auto* d = dynamic_cast<const CHilbertMap::TMapDefinition*>(&def);
  if (d == nullptr)
    throw InvalidArgument("CHilbertMap::CreateFromMapDefinition: not a CHilbertMap definition");
  Box<2> extent;
  extent.lo = Vec<2>(d->min_x, d->min_y);
  extent.hi = Vec<2>(d->max_x, d->max_y);
  auto* map = new CHilbertMap(d->hilbertOptions, extent);
  map->insertionOptions = d->insertionOpts;
  map->likelihoodOptions = d->likelihoodOpts;
  map->renderOptions = d->renderOpts;
  return map;
}

}  // namespace sfgmp::mrpt
