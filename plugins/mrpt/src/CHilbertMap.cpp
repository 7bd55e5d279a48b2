/// \file CHilbertMap.cpp
/// \brief sfgmp::mrpt::CHilbertMap: options, creation from .ini, insertion, likelihood,
/// matching, drawing and MRPT serialisation.

#include "sfgmp/mrpt/CHilbertMap.h"

#include "sfgmp/memory_budget.hpp"

#include "config_parsing.hpp"
#include "sfgmp/io/render.hpp"
#include "sfgmp/mrpt/scan_conversion.hpp"

#include <mrpt/config/CConfigFileBase.h>
#include <mrpt/core/initializer.h>
#include <mrpt/img/CImage.h>
#include <mrpt/maps/CPointsMap.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/opengl/CSetOfObjects.h>
#include <mrpt/opengl/CTexturedPlane.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/poses/CPose3D.h>
#include <mrpt/rtti/CObject.h>
#include <mrpt/serialization/CArchive.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>

// Registration: .ini creation by both names, and RTTI for deserialisation.
IMPLEMENTS_SERIALIZABLE(CHilbertMap, CMetricMap, sfgmp::mrpt)
MAP_DEFINITION_REGISTER("sfgmp::mrpt::CHilbertMap,hilbertMap", sfgmp::mrpt::CHilbertMap)

MRPT_INITIALIZER(sfgmp_mrpt_register_classes) {
  ::mrpt::rtti::registerClass(CLASS_ID(sfgmp::mrpt::CHilbertMap));
}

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

// ---- building maps ----

HilbertMap<2> makeEmptyMap(const HilbertMapOptions& options, const Box<2>& extent) {
  options.validate();
  if (!extent.lo.allFinite() || !extent.hi.allFinite() ||
      !(extent.hi.array() > extent.lo.array()).all())
    throw InvalidArgument("CHilbertMap: the extent must satisfy min_x < max_x and min_y < max_y");
  HilbertMap<2>::checkMemoryFor(options, extent);
  std::unique_ptr<FeatureMap<2>> features;
  switch (options.features) {
    case FeatureKind::Sparse:
      features = std::make_unique<SparseFeatures<2>>(extent, options.spacing, options.gamma,
                                                     options.cutoff);
      break;
    case FeatureKind::Fourier:
      features = std::make_unique<RandomFourierFeatures<2>>(options.components, options.gamma,
                                                            options.seed);
      break;
    case FeatureKind::Nystrom: {
      // No data yet: inducing points on a regular grid over the extent.
      PointSet<2> corners(2, 2);
      corners.row(0) = extent.lo.transpose();
      corners.row(1) = extent.hi.transpose();
      features = std::make_unique<NystromFeatures<2>>(
          NystromFeatures<2>::chooseCentres(corners, options.components, NystromCentres::Grid,
                                            options.seed),
          options.gamma);
      break;
    }
  }
  return HilbertMap<2>(std::move(features), options, extent);
}

Box<2> defaultExtent() {
  Box<2> b;
  b.lo = Vec<2>(-10, -10);
  b.hi = Vec<2>(10, 10);
  return b;
}

double clipBelow(double p, double floor) { return std::max(p, floor); }

// ---- serialisation helpers: sizes are checked before anything is allocated ----

constexpr std::uint32_t kMaxFeatures = 1u << 27;  // 134M weights = 1 GiB: far beyond any map

void writeDoubles(::mrpt::serialization::CArchive& out, const double* data, size_t n) {
  if (n > 0) out.WriteBufferFixEndianness(data, n);
}

void readDoubles(::mrpt::serialization::CArchive& in, double* data, size_t n, const char* what) {
  if (n > 0) in.ReadBufferFixEndianness(data, n);
  for (size_t i = 0; i < n; ++i)
    if (!std::isfinite(data[i]))
      throw std::runtime_error(std::string("CHilbertMap: corrupt archive (non-finite ") + what +
                               ")");
}

std::uint32_t readCount(::mrpt::serialization::CArchive& in, const char* what) {
  std::uint32_t n = 0;
  in >> n;
  if (n == 0 || n > kMaxFeatures)
    throw std::runtime_error(std::string("CHilbertMap: corrupt archive (") + what + " = " +
                             std::to_string(n) + ")");
  // Per feature: up to two coordinates, a phase, the weight read back and the map's state.
  checkMemory(n, 4 * 8.0 + HilbertMap<2>::kBytesPerFeature,
              std::string("CHilbertMap archive: ") + what + " = " + std::to_string(n));
  return n;
}

double readFinite(::mrpt::serialization::CArchive& in, const char* what) {
  double v = 0;
  in >> v;
  if (!std::isfinite(v))
    throw std::runtime_error(std::string("CHilbertMap: corrupt archive (") + what +
                             " is not finite)");
  return v;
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
  t.write(sec, "rangeLimit", rangeLimit, -1, -1, "returns farther than this are dropped (m)");
  t.write(sec, "freePerMetre", freePerMetre, -1, -1, "free samples per metre of beam (1/m)");
  t.write(sec, "noReturnCutoff", noReturnCutoff, -1, -1,
          "free samples along no-return beams up to this range (m)");
  t.write(sec, "freeMargin", freeMargin, -1, -1, "free samples stay this far before a return (m)");
  t.write(sec, "seed", std::to_string(seed), -1, -1, "seed of the free-point sampler");
  t.write(sec, "passes", passes, -1, -1, "SGD passes over each scan's points");
  t.write(sec, "horizontalTolerance", horizontalTolerance, -1, -1,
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
  t.write(sec, "rangeLimit", rangeLimit, -1, -1, "hits farther than this are ignored (m)");
  t.write(sec, "probabilityFloor", probabilityFloor, -1, -1, "p clipped below this before log");
  t.write(sec, "occupiedThreshold", occupiedThreshold, -1, -1,
          "matching: obstacle where p exceeds this");
  t.write(sec, "searchStep", searchStep, -1, -1, "matching: search grid step (m), 0 = auto");
  t.write(sec, "searchRadius", searchRadius, -1, -1,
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
  t.write(sec, "pixelSize", pixelSize, -1, -1, "metres per pixel (m)");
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

// ============================== construction ==============================

CHilbertMap::CHilbertMap() : map_(makeEmptyMap(HilbertMapOptions{}, defaultExtent())) {}

CHilbertMap::CHilbertMap(const HilbertMapOptions& options, const Box<2>& extent)
    : map_(makeEmptyMap(options, extent)) {}

CHilbertMap::CHilbertMap(HilbertMap<2> map) : map_(std::move(map)) {}

void CHilbertMap::setHilbertMap(HilbertMap<2> map) {
  map_ = std::move(map);
  insertedScans_ = 0;
}

double CHilbertMap::occupancy(double x, double y) const { return map_.occupancy(Vec<2>(x, y)); }

bool CHilbertMap::isEmpty() const { return map_.weights().isZero(0.0); }

void CHilbertMap::internal_clear() {
  map_ = HilbertMap<2>(map_.features().clone(), map_.options(), map_.bounds());
  insertedScans_ = 0;
}

// ============================== insertion and likelihood ==============================

bool CHilbertMap::internal_insertObservation(
    const mrpt::obs::CObservation& obs,
    const std::optional<const mrpt::poses::CPose3D>& robotPose) {
  const auto* scan = dynamic_cast<const mrpt::obs::CObservation2DRangeScan*>(&obs);
  if (scan == nullptr) return false;
  insertionOptions.validate();
  ScanImportOptions importOptions;
  importOptions.horizontalTolerance = insertionOptions.horizontalTolerance;
  LaserScan laser;
  if (!fromMrptScan(*scan, robotPose ? *robotPose : mrpt::poses::CPose3D(), laser, importOptions))
    return false;
  const LabelledPoints<2> points =
      scansToPoints(std::vector<LaserScan>{laser}, insertionOptions.sampling(insertedScans_));
  if (points.size() == 0) return false;
  if (insertionOptions.passes == 1)
    map_.partialFit(points);
  else
    map_.train(points, insertionOptions.passes);
  ++insertedScans_;
  return true;
}

bool CHilbertMap::internal_canComputeObservationLikelihood(
    const mrpt::obs::CObservation& obs) const {
  return dynamic_cast<const mrpt::obs::CObservation2DRangeScan*>(&obs) != nullptr;
}

double CHilbertMap::internal_computeObservationLikelihood(
    const mrpt::obs::CObservation& obs, const mrpt::poses::CPose3D& takenFrom) const {
  const auto* scan = dynamic_cast<const mrpt::obs::CObservation2DRangeScan*>(&obs);
  if (scan == nullptr) return 0.0;
  likelihoodOptions.validate();
  ScanImportOptions importOptions;
  importOptions.horizontalTolerance = insertionOptions.horizontalTolerance;
  LaserScan laser;
  if (!fromMrptScan(*scan, takenFrom, laser, importOptions)) return 0.0;
  double logLikelihood = 0;
  const size_t step = static_cast<size_t>(likelihoodOptions.decimation);
  for (size_t i = 0; i < laser.ranges.size(); i += step) {
    const double r = laser.ranges[i];
    if (!(r < laser.maxRange) || r > likelihoodOptions.rangeLimit) continue;
    const double a = laser.theta + laser.angles[i];
    const Vec<2> hit(laser.x + r * std::cos(a), laser.y + r * std::sin(a));
    logLikelihood +=
        std::log(clipBelow(map_.occupancy(hit), likelihoodOptions.probabilityFloor));
  }
  return logLikelihood;
}

// ============================== matching ==============================

bool CHilbertMap::nearestOccupied(double x, double y, double radius, double& ox, double& oy,
                                  std::uint32_t& cell) const {
  const double h = likelihoodOptions.searchStep > 0 ? likelihoodOptions.searchStep
                                                    : 0.5 * map_.resolution();
  const int k = static_cast<int>(std::ceil(radius / h));
  const int side = 2 * k + 1;
  const double r2 = radius * radius;
  double best = std::numeric_limits<double>::infinity();
  // Rings of growing Chebyshev radius: ring m is at least m h away, so the search stops once
  // the best hit is closer than that.
  for (int m = 0; m <= k; ++m) {
    if (best <= (m * h) * (m * h)) break;
    for (int j = -m; j <= m; ++j) {
      for (int i = -m; i <= m; ++i) {
        if (std::max(std::abs(i), std::abs(j)) != m) continue;
        const double d2 = (i * h) * (i * h) + (j * h) * (j * h);
        if (d2 > r2 || d2 >= best) continue;
        const Vec<2> q(x + i * h, y + j * h);
        if (map_.occupancy(q) > likelihoodOptions.occupiedThreshold) {
          best = d2;
          ox = q.x();
          oy = q.y();
          cell = static_cast<std::uint32_t>((j + k) * side + (i + k));
        }
      }
    }
  }
  return std::isfinite(best);
}

void CHilbertMap::determineMatching2D(const mrpt::maps::CMetricMap* otherMap,
                                      const mrpt::poses::CPose2D& otherMapPose,
                                      mrpt::tfest::TMatchingPairList& correspondences,
                                      const mrpt::maps::TMatchingParams& params,
                                      mrpt::maps::TMatchingExtraResults& extraResults) const {
  correspondences.clear();
  extraResults = mrpt::maps::TMatchingExtraResults();
  likelihoodOptions.validate();
  const auto* points = dynamic_cast<const mrpt::maps::CPointsMap*>(otherMap);
  if (points == nullptr) return;
  const size_t step = std::max<size_t>(1, params.decimation_other_map_points);
  size_t considered = 0;
  double sumSquares = 0;
  for (size_t j = params.offset_other_map_points; j < points->size(); j += step) {
    float lx = 0, ly = 0, lz = 0;
    points->getPoint(j, lx, ly, lz);
    double gx = 0, gy = 0;
    otherMapPose.composePoint(lx, ly, gx, gy);
    ++considered;
    const double pivot = std::hypot(gx - params.angularDistPivotPoint.x,
                                    gy - params.angularDistPivotPoint.y);
    const double radius =
        params.maxDistForCorrespondence + params.maxAngularDistForCorrespondence * pivot;
    if (!(radius > 0)) continue;
    double ox = 0, oy = 0;
    std::uint32_t cell = 0;
    if (!nearestOccupied(gx, gy, radius, ox, oy, cell)) continue;
    mrpt::tfest::TMatchingPair pair(cell, static_cast<std::uint32_t>(j), static_cast<float>(ox),
                                    static_cast<float>(oy), 0.0f, lx, ly, lz);
    const double d2 = (ox - gx) * (ox - gx) + (oy - gy) * (oy - gy);
    pair.errorSquareAfterTransformation = static_cast<float>(d2);
    sumSquares += d2;
    correspondences.push_back(pair);
  }
  extraResults.sumSqrDist = static_cast<float>(sumSquares);
  extraResults.correspondencesRatio =
      considered > 0 ? static_cast<float>(correspondences.size()) / considered : 0.0f;
}

float CHilbertMap::compute3DMatchingRatio(const mrpt::maps::CMetricMap*,
                                          const mrpt::poses::CPose3D&,
                                          const mrpt::maps::TMatchingRatioParams&) const {
  return 0.0f;
}

float CHilbertMap::squareDistanceToClosestCorrespondence(float x0, float y0) const {
  likelihoodOptions.validate();
  const double r = likelihoodOptions.searchRadius;
  double ox = 0, oy = 0;
  std::uint32_t cell = 0;
  if (!nearestOccupied(x0, y0, r, ox, oy, cell)) return static_cast<float>(r * r);
  return static_cast<float>((ox - x0) * (ox - x0) + (oy - y0) * (oy - y0));
}

// ============================== drawing ==============================

namespace {

// Pixel size honouring the cap on the image side.
double effectivePixel(const Box<2>& b, double pixel, int maxPixels) {
  const double side = b.size().maxCoeff();
  return std::max(pixel, side / maxPixels);
}

}  // namespace

void CHilbertMap::getVisualizationInto(mrpt::opengl::CSetOfObjects& o) const {
  if (!genericMapParams.enableSaveAs3DObject) return;
  renderOptions.validate();
  const Box<2> b = map_.bounds();
  const double h = effectivePixel(b, renderOptions.pixelSize, renderOptions.maxPixels);
  const int w = std::max(1, static_cast<int>(std::ceil(b.size().x() / h)));
  const int ht = std::max(1, static_cast<int>(std::ceil(b.size().y() / h)));
  mrpt::img::CImage image(static_cast<unsigned>(w), static_cast<unsigned>(ht),
                          mrpt::img::CH_GRAY);
  PointSet<2> row(w, 2);
  Eigen::VectorXd p(w);
  for (int c = 0; c < w; ++c) row(c, 0) = b.lo.x() + (c + 0.5) * h;
  // Texture row r holds y = min_y + (r + 1/2) h, as COccupancyGridMap2D's texture does.
  for (int r = 0; r < ht; ++r) {
    row.col(1).setConstant(b.lo.y() + (r + 0.5) * h);
    map_.occupancyBatch(row, p);
    auto* line = image.ptrLine<std::uint8_t>(static_cast<unsigned>(r));
    for (int c = 0; c < w; ++c)
      line[c] = static_cast<std::uint8_t>(std::lround(255.0 * (1.0 - p[c])));
  }
  auto plane = mrpt::opengl::CTexturedPlane::Create(
      static_cast<float>(b.lo.x()), static_cast<float>(b.lo.x() + w * h),
      static_cast<float>(b.lo.y()), static_cast<float>(b.lo.y() + ht * h));
  plane->assignImage(std::move(image));
  o.insert(plane);
}

void CHilbertMap::saveMetricMapRepresentationToFile(const std::string& prefix) const {
  renderOptions.validate();
  sfgmp::io::RenderOptions ro;
  ro.pixelSize = effectivePixel(map_.bounds(), renderOptions.pixelSize, renderOptions.maxPixels);
  ro.colourBar = true;
  ro.title = "Hilbert map (" + toString(map_.features().kind()) + " features)";
  const auto picture = sfgmp::io::renderOccupancy(map_, map_.bounds(), ro);
  sfgmp::io::writePng(picture.image, prefix + ".png");
}

std::string CHilbertMap::asString() const {
  const auto& f = map_.features();
  const Box<2> b = map_.bounds();
  std::ostringstream s;
  s << "sfgmp::mrpt::CHilbertMap: " << toString(f.kind()) << " features (M = " << f.size()
    << ", gamma = " << f.gamma() << " 1/m^2, length scale " << f.lengthScale() << " m) over ["
    << b.lo.x() << ", " << b.hi.x() << "] x [" << b.lo.y() << ", " << b.hi.y() << "] m, "
    << insertedScans_ << " scans inserted, " << map_.steps() << " SGD steps, "
    << (map_.weights().array() != 0.0).count() << " non-zero weights";
  return s.str();
}

// ============================== serialisation ==============================

uint8_t CHilbertMap::serializeGetVersion() const { return 0; }

void CHilbertMap::serializeTo(mrpt::serialization::CArchive& out) const {
  const HilbertMapOptions& o = map_.options();
  // Options.
  out << static_cast<int32_t>(o.features) << o.gamma << o.spacing << o.cutoff
      << static_cast<int32_t>(o.components) << static_cast<int32_t>(o.centres) << o.margin
      << o.l2 << o.l1 << o.learningRate << o.decaySteps << o.decayPower
      << static_cast<int32_t>(o.epochs) << static_cast<uint64_t>(o.seed);
  // Bounds.
  const Box<2> b = map_.bounds();
  out << b.lo.x() << b.lo.y() << b.hi.x() << b.hi.y();
  // Features: kind, then what rebuilds them exactly.
  const FeatureMap<2>& f = map_.features();
  out << static_cast<int32_t>(f.kind());
  if (const auto* sp = dynamic_cast<const SparseFeatures<2>*>(&f)) {
    out << sp->origin().x() << sp->origin().y() << static_cast<int32_t>(sp->counts().x())
        << static_cast<int32_t>(sp->counts().y()) << sp->spacing() << sp->gamma()
        << sp->cutoff();
  } else if (const auto* rf = dynamic_cast<const RandomFourierFeatures<2>*>(&f)) {
    out << static_cast<uint32_t>(rf->size()) << rf->gamma();
    writeDoubles(out, rf->omega().data(), static_cast<size_t>(rf->omega().size()));
    writeDoubles(out, rf->phase().data(), static_cast<size_t>(rf->phase().size()));
  } else if (const auto* ny = dynamic_cast<const NystromFeatures<2>*>(&f)) {
    out << static_cast<uint32_t>(ny->size()) << ny->gamma();
    writeDoubles(out, ny->centres().data(), static_cast<size_t>(ny->centres().size()));
  } else {
    throw std::runtime_error("CHilbertMap::serializeTo: unknown feature map type");
  }
  // Weights and the SGD schedule position.
  out << static_cast<uint32_t>(map_.weights().size());
  writeDoubles(out, map_.weights().data(), static_cast<size_t>(map_.weights().size()));
  out << static_cast<int64_t>(map_.steps()) << static_cast<int64_t>(insertedScans_);
  // Plugin options.
  const auto& io = insertionOptions;
  out << io.rangeLimit << io.freePerMetre << io.noReturnCutoff << io.freeMargin
      << static_cast<uint64_t>(io.seed) << static_cast<int32_t>(io.passes)
      << io.horizontalTolerance;
  const auto& lo = likelihoodOptions;
  out << static_cast<int32_t>(lo.decimation) << lo.rangeLimit << lo.probabilityFloor
      << lo.occupiedThreshold << lo.searchStep << lo.searchRadius;
  out << renderOptions.pixelSize << static_cast<int32_t>(renderOptions.maxPixels);
  out << genericMapParams;
}

void CHilbertMap::serializeFrom(mrpt::serialization::CArchive& in, uint8_t version) {
  switch (version) {
    case 0: {
      HilbertMapOptions o;
      int32_t features = 0, components = 0, centres = 0, epochs = 0;
      uint64_t seed = 0;
      in >> features >> o.gamma >> o.spacing >> o.cutoff >> components >> centres >> o.margin >>
          o.l2 >> o.l1 >> o.learningRate >> o.decaySteps >> o.decayPower >> epochs >> seed;
      if (features < 0 || features > 2 || centres < 0 || centres > 1)
        throw std::runtime_error("CHilbertMap: corrupt archive (feature kind " +
                                 std::to_string(features) + ", centres " +
                                 std::to_string(centres) + ")");
      o.features = static_cast<FeatureKind>(features);
      o.components = components;
      o.centres = static_cast<NystromCentres>(centres);
      o.epochs = epochs;
      o.seed = seed;
      try {
        o.validate();
      } catch (const InvalidArgument& e) {
        throw std::runtime_error(std::string("CHilbertMap: corrupt archive: ") + e.what());
      }
      Box<2> b;
      b.lo.x() = readFinite(in, "bounds");
      b.lo.y() = readFinite(in, "bounds");
      b.hi.x() = readFinite(in, "bounds");
      b.hi.y() = readFinite(in, "bounds");

      int32_t kind = -1;
      in >> kind;
      std::unique_ptr<FeatureMap<2>> f;
      if (kind == static_cast<int32_t>(FeatureKind::Sparse)) {
        Vec<2> origin;
        origin.x() = readFinite(in, "grid origin");
        origin.y() = readFinite(in, "grid origin");
        int32_t nx = 0, ny = 0;
        in >> nx >> ny;
        const int64_t cells = static_cast<int64_t>(nx) * static_cast<int64_t>(ny);
        if (nx <= 0 || ny <= 0 || cells > static_cast<int64_t>(kMaxFeatures))
          throw std::runtime_error("CHilbertMap: corrupt archive (grid of " + std::to_string(nx) +
                                   " x " + std::to_string(ny) + " features)");
        checkMemory(static_cast<double>(cells), 8 + HilbertMap<2>::kBytesPerFeature,
                    "CHilbertMap archive: grid of " + std::to_string(nx) + " x " +
                        std::to_string(ny) + " features");
        const double spacing = readFinite(in, "spacing");
        const double gamma = readFinite(in, "gamma");
        const double cutoff = readFinite(in, "cutoff");
        f = std::make_unique<SparseFeatures<2>>(origin, Eigen::Vector2i(nx, ny), spacing, gamma,
                                                cutoff);
      } else if (kind == static_cast<int32_t>(FeatureKind::Fourier)) {
        const std::uint32_t m = readCount(in, "number of Fourier features");
        const double gamma = readFinite(in, "gamma");
        PointSet<2> omega(m, 2);
        Eigen::VectorXd phase(m);
        readDoubles(in, omega.data(), static_cast<size_t>(omega.size()), "frequencies");
        readDoubles(in, phase.data(), static_cast<size_t>(phase.size()), "phases");
        f = std::make_unique<RandomFourierFeatures<2>>(omega, phase, gamma);
      } else if (kind == static_cast<int32_t>(FeatureKind::Nystrom)) {
        const std::uint32_t m = readCount(in, "number of Nystrom centres");
        const double gamma = readFinite(in, "gamma");
        PointSet<2> centresM(m, 2);
        readDoubles(in, centresM.data(), static_cast<size_t>(centresM.size()), "centres");
        f = std::make_unique<NystromFeatures<2>>(centresM, gamma);
      } else {
        throw std::runtime_error("CHilbertMap: corrupt archive (feature kind " +
                                 std::to_string(kind) + ")");
      }
      const std::uint32_t m = readCount(in, "number of weights");
      if (static_cast<int>(m) != f->size())
        throw std::runtime_error("CHilbertMap: corrupt archive (" + std::to_string(m) +
                                 " weights for " + std::to_string(f->size()) + " features)");
      Eigen::VectorXd w(m);
      readDoubles(in, w.data(), m, "weights");
      int64_t steps = 0, inserted = 0;
      in >> steps >> inserted;
      if (steps < 0 || inserted < 0)
        throw std::runtime_error("CHilbertMap: corrupt archive (negative step count)");

      TInsertionOptions io;
      int32_t passes = 0, decimation = 0, maxPixels = 0;
      uint64_t ioSeed = 0;
      in >> io.rangeLimit >> io.freePerMetre >> io.noReturnCutoff >> io.freeMargin >> ioSeed >>
          passes >> io.horizontalTolerance;
      io.seed = ioSeed;
      io.passes = passes;
      TLikelihoodOptions lo;
      in >> decimation >> lo.rangeLimit >> lo.probabilityFloor >> lo.occupiedThreshold >>
          lo.searchStep >> lo.searchRadius;
      lo.decimation = decimation;
      TRenderOptions ro;
      in >> ro.pixelSize >> maxPixels;
      ro.maxPixels = maxPixels;
      try {
        io.validate();
        lo.validate();
        ro.validate();
      } catch (const InvalidArgument& e) {
        throw std::runtime_error(std::string("CHilbertMap: corrupt archive: ") + e.what());
      }
      mrpt::maps::TMapGenericParams generic;
      in >> generic;

      HilbertMap<2> map(std::move(f), o, b);
      map.setWeights(w);
      map.setSteps(steps);
      // Commit only once everything has been read and checked.
      map_ = std::move(map);
      insertedScans_ = inserted;
      insertionOptions = io;
      likelihoodOptions = lo;
      renderOptions = ro;
      genericMapParams = generic;
    } break;
    default:
      MRPT_THROW_UNKNOWN_SERIALIZATION_VERSION(version);
  }
}

}  // namespace sfgmp::mrpt
