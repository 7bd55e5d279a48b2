/// \file test_chilbertmap.cpp
/// \brief CHilbertMap: .ini creation through MRPT's registry, MRPT-archive round trip, training
/// by inserted scans in a known room, likelihood, matching and drawing.

#include "../io/test_support.hpp"
#include "fixtures/worlds.hpp"
#include "sfgmp/io/map_file.hpp"
#include "sfgmp/mrpt/CHilbertMap.h"
#include "sfgmp/mrpt/scan_conversion.hpp"

#include <gtest/gtest.h>
#include <mrpt/config/CConfigFileMemory.h>
#include <mrpt/io/CMemoryStream.h>
#include <mrpt/maps/CMultiMetricMap.h>
#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/maps/TMetricMapInitializer.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/opengl/CSetOfObjects.h>
#include <mrpt/opengl/CTexturedPlane.h>
#include <mrpt/serialization/CArchive.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

using sfgmp::mrpt::CHilbertMap;

namespace {

const char* kIni = R"ini(
[MAP]
hilbertMap_count = 1

[MAP_hilbertMap_00_creationOpts]
min_x = -6
max_x = 6
min_y = -5.5
max_y = 6.5
features = sparse
gamma = 40
spacing = 0.2
cutoff = 0.002
l2 = 1e-5
learningRate = 0.4
seed = 7

[MAP_hilbertMap_00_insertOpts]
freePerMetre = 2
seed = 3
passes = 2
rangeLimit = 30

[MAP_hilbertMap_00_likelihoodOpts]
decimation = 2
rangeLimit = 25

[MAP_hilbertMap_00_renderOpts]
pixelSize = 0.1
)ini";

// A CHilbertMap trained on full-circle scans of the room, inserted as MRPT observations.
CHilbertMap trainedRoomMap(const sfgmp::test::Room& room, sfgmp::FeatureKind kind,
                           int passes = 3, int components = 300, size_t poses = 6) {
  sfgmp::HilbertMapOptions o;
  o.features = kind;
  o.gamma = kind == sfgmp::FeatureKind::Sparse ? 40 : 20;
  o.spacing = 0.2;
  o.components = components;
  sfgmp::Box<2> extent;
  extent.lo = sfgmp::Vec<2>(-6, -6);
  extent.hi = sfgmp::Vec<2>(6, 6);
  CHilbertMap map(o, extent);
  map.insertionOptions.freePerMetre = 2;
  map.insertionOptions.passes = passes;
  std::vector<sfgmp::Vec<2>> at = {{0, 0}, {2, 2}, {-2, 2}, {-2, -2}, {2, -2}, {3, 0}};
  at.resize(std::min(poses, at.size()));
  const auto scans = sfgmp::test::roomScans(room, at);
  for (const auto& s : scans) {
    mrpt::obs::CObservation2DRangeScan obs;
    mrpt::poses::CPose2D pose;
    sfgmp::mrpt::toMrptScan(s, obs, pose);
    EXPECT_TRUE(map.insertObservation(obs, mrpt::poses::CPose3D(pose)));
  }
  return map;
}

using sfgmp::test::roomWithBox;

// `map` written into an MRPT archive in memory.
std::vector<uint8_t> archiveBytes(const CHilbertMap& map) {
  mrpt::io::CMemoryStream buffer;
  auto out = mrpt::serialization::archiveFrom(buffer);
  out << map;
  const auto* bytes = static_cast<const uint8_t*>(buffer.getRawBufferData());
  return std::vector<uint8_t>(bytes, bytes + buffer.getTotalBytesCount());
}

// Writes `map` into an MRPT archive in memory and reads it back as a new object.
std::shared_ptr<CHilbertMap> roundTrip(const CHilbertMap& map) {
  mrpt::io::CMemoryStream buffer;
  auto out = mrpt::serialization::archiveFrom(buffer);
  out << map;
  buffer.Seek(0);
  auto in = mrpt::serialization::archiveFrom(buffer);
  auto object = in.ReadObject();
  auto copy = std::dynamic_pointer_cast<CHilbertMap>(object);
  EXPECT_TRUE(copy != nullptr);
  return copy;
}

}  // namespace

TEST(CHilbertMap, CreatedFromIniThroughMrptRegistry) {
  mrpt::config::CConfigFileMemory cfg(std::string{kIni});
  mrpt::maps::TSetOfMetricMapInitializers inits;
  inits.loadFromConfigFile(cfg, "MAP");
  ASSERT_EQ(inits.size(), 1u);
  mrpt::maps::CMultiMetricMap maps;
  maps.setListOfMaps(inits);
  auto map = maps.mapByClass<CHilbertMap>();
  ASSERT_TRUE(map);
  const auto& h = map->hilbertMap();
  EXPECT_EQ(h.features().kind(), sfgmp::FeatureKind::Sparse);
  EXPECT_DOUBLE_EQ(h.options().gamma, 40);
  EXPECT_DOUBLE_EQ(h.options().spacing, 0.2);
  EXPECT_DOUBLE_EQ(h.options().cutoff, 0.002);
  EXPECT_DOUBLE_EQ(h.options().l2, 1e-5);
  EXPECT_DOUBLE_EQ(h.options().learningRate, 0.4);
  EXPECT_EQ(h.options().seed, 7u);
  EXPECT_DOUBLE_EQ(h.bounds().lo.x(), -6);
  EXPECT_DOUBLE_EQ(h.bounds().hi.y(), 6.5);
  // The sparse lattice's blocks cover the extent: nodes 0.2 m apart.
  const auto& sparse = dynamic_cast<const sfgmp::SparseFeatures<2>&>(h.features());
  EXPECT_LE(sparse.origin().x(), -6 + 1e-9);
  EXPECT_GE(sparse.centre(sparse.size() - 1).x(), 6 - 1e-9);
  EXPECT_NEAR(sparse.centre(1).x() - sparse.centre(0).x(), 0.2, 1e-12);
  EXPECT_DOUBLE_EQ(map->insertionOptions.freePerMetre, 2);
  EXPECT_EQ(map->insertionOptions.seed, 3u);
  EXPECT_EQ(map->insertionOptions.passes, 2);
  EXPECT_DOUBLE_EQ(map->insertionOptions.rangeLimit, 30);
  EXPECT_EQ(map->likelihoodOptions.decimation, 2);
  EXPECT_DOUBLE_EQ(map->likelihoodOptions.rangeLimit, 25);
  EXPECT_DOUBLE_EQ(map->renderOptions.pixelSize, 0.1);
  EXPECT_TRUE(map->isEmpty());

  // The registry knows both names; the C++ class name works as a section key too.
  // factory() hands over ownership of a raw pointer.
  EXPECT_NE(std::unique_ptr<mrpt::maps::TMetricMapInitializer>(
                mrpt::maps::TMetricMapInitializer::factory("hilbertMap")),
            nullptr);
  std::unique_ptr<mrpt::maps::TMetricMapInitializer> def(
      mrpt::maps::TMetricMapInitializer::factory("sfgmp::mrpt::CHilbertMap"));
  ASSERT_NE(def, nullptr);
  std::ostringstream dump;
  def->dumpToTextStream(dump);
  EXPECT_NE(dump.str().find("learningRate"), std::string::npos);
}

TEST(CHilbertMap, FourierAndNystromFromIni) {
  for (const std::string kind : {"fourier", "nystrom"}) {
    const std::string ini = "[M]\nhilbertMap_count=1\n[M_hilbertMap_00_creationOpts]\nfeatures=" +
                            kind + "\ncomponents=64\ngamma=5\nseed=11\n";
    mrpt::config::CConfigFileMemory cfg(ini);
    mrpt::maps::TSetOfMetricMapInitializers inits;
    inits.loadFromConfigFile(cfg, "M");
    mrpt::maps::CMultiMetricMap maps;
    maps.setListOfMaps(inits);
    auto map = maps.mapByClass<CHilbertMap>();
    ASSERT_TRUE(map);
    EXPECT_EQ(sfgmp::toString(map->hilbertMap().features().kind()), kind);
    EXPECT_GE(map->hilbertMap().features().size(), 32);
    EXPECT_LE(map->hilbertMap().features().size(), 100);
  }
  // Naming another kind of features starts from that kind's defaults.
  mrpt::config::CConfigFileMemory cfg(
      std::string("[M]\nhilbertMap_count=1\n[M_hilbertMap_00_creationOpts]\nfeatures=fourier\n"
                  "components=16\n"));
  mrpt::maps::TSetOfMetricMapInitializers inits;
  inits.loadFromConfigFile(cfg, "M");
  mrpt::maps::CMultiMetricMap maps;
  maps.setListOfMaps(inits);
  const auto& o = maps.mapByClass<CHilbertMap>()->hilbertMap().options();
  const auto d = sfgmp::HilbertMapOptions::defaultsFor(sfgmp::FeatureKind::Fourier);
  EXPECT_EQ(o.gamma, d.gamma);
  EXPECT_EQ(o.learningRate, d.learningRate);
  EXPECT_EQ(o.components, 16);
}

TEST(CHilbertMap, MalformedIniValuesAreRejectedWithTheirName) {
  auto load = [](const std::string& body) {
    mrpt::config::CConfigFileMemory cfg("[M]\nhilbertMap_count=1\n" + body);
    mrpt::maps::TSetOfMetricMapInitializers inits;
    inits.loadFromConfigFile(cfg, "M");
  };
  auto message = [&](const std::string& body) -> std::string {
    try {
      load(body);
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  };
  std::string m = message("[M_hilbertMap_00_creationOpts]\ngamma=abc\n");
  EXPECT_NE(m.find("gamma"), std::string::npos) << m;
  EXPECT_NE(m.find("abc"), std::string::npos) << m;
  m = message("[M_hilbertMap_00_creationOpts]\nfeatures=wavelets\n");
  EXPECT_NE(m.find("wavelets"), std::string::npos) << m;
  m = message("[M_hilbertMap_00_creationOpts]\nmin_x=3\nmax_x=1\n");
  EXPECT_NE(m.find("min_x"), std::string::npos) << m;
  m = message("[M_hilbertMap_00_creationOpts]\nspacing=-1\n");
  EXPECT_NE(m.find("spacing"), std::string::npos) << m;
  m = message("[M_hilbertMap_00_insertOpts]\npasses=0\n");
  EXPECT_NE(m.find("passes"), std::string::npos) << m;
  m = message("[M_hilbertMap_00_likelihoodOpts]\ndecimation=2.5\n");
  EXPECT_NE(m.find("decimation"), std::string::npos) << m;
  EXPECT_NO_THROW(load("[M_hilbertMap_00_creationOpts]\ngamma=30\n"));
}

TEST(CHilbertMap, OptionsSaveAndLoadThroughConfigFiles) {
  CHilbertMap::TInsertionOptions a;
  a.rangeLimit = 12.5;
  a.freePerMetre = 1.25;
  a.seed = 123456789012345ULL;
  a.passes = 4;
  mrpt::config::CConfigFileMemory cfg;
  a.saveToConfigFile(cfg, "INS");
  CHilbertMap::TInsertionOptions b;
  b.loadFromConfigFile(cfg, "INS");
  EXPECT_DOUBLE_EQ(b.rangeLimit, 12.5);
  EXPECT_DOUBLE_EQ(b.freePerMetre, 1.25);
  EXPECT_EQ(b.seed, 123456789012345ULL);
  EXPECT_EQ(b.passes, 4);
  std::ostringstream text;
  b.dumpToTextStream(text);
  EXPECT_NE(text.str().find("freePerMetre"), std::string::npos);
}

// Every field of the likelihood options (the sensor model's, the boundary's, the matching
// radius) is an .ini key of [..._likelihoodOpts], as every field of MRPT's grid likelihood
// options is; values round-trip exactly, and the cross-field check names its key.
TEST(CHilbertMap, EveryLikelihoodOptionIsAnIniKey) {
  mrpt::config::CConfigFileMemory cfg(R"ini(
[L]
decimation = 3
rangeLimit = 30.5
zHit = 0.9
zRandom = 0.1
randomRange = 60
sigmaHit = 0.2        ; m
maxDistance = 0.4
occupiedThreshold = 0.85
freeWeight = 0.3
freeSamples = 2
freeStep = 0.25
freeMargin = 0.1
freeOutlier = 0.02
cache = false
cacheResolution = 0.05
boundary.step = 0.03
boundary.occupiedThreshold = 0.65
boundary.freeThreshold = 0.25
searchRadius = 0.7
)ini");
  CHilbertMap::TLikelihoodOptions a;
  a.loadFromConfigFile(cfg, "L");
  EXPECT_EQ(a.decimation, 3);
  EXPECT_DOUBLE_EQ(a.rangeLimit, 30.5);
  EXPECT_DOUBLE_EQ(a.zHit, 0.9);
  EXPECT_DOUBLE_EQ(a.zRandom, 0.1);
  EXPECT_DOUBLE_EQ(a.randomRange, 60);
  EXPECT_DOUBLE_EQ(a.sigmaHit, 0.2);
  EXPECT_DOUBLE_EQ(a.maxDistance, 0.4);
  EXPECT_DOUBLE_EQ(a.occupiedThreshold, 0.85);
  EXPECT_DOUBLE_EQ(a.freeWeight, 0.3);
  EXPECT_EQ(a.freeSamples, 2);
  EXPECT_DOUBLE_EQ(a.freeStep, 0.25);
  EXPECT_DOUBLE_EQ(a.freeMargin, 0.1);
  EXPECT_DOUBLE_EQ(a.freeOutlier, 0.02);
  EXPECT_FALSE(a.cache);
  EXPECT_DOUBLE_EQ(a.cacheResolution, 0.05);
  EXPECT_DOUBLE_EQ(a.boundary.step, 0.03);
  EXPECT_DOUBLE_EQ(a.boundary.occupiedThreshold, 0.65);
  EXPECT_DOUBLE_EQ(a.boundary.freeThreshold, 0.25);
  EXPECT_DOUBLE_EQ(a.searchRadius, 0.7);

  // Exact round trip (the MRPT archive stores the options as this text), thirds included.
  a.sigmaHit = 1.0 / 3.0;
  mrpt::config::CConfigFileMemory saved;
  a.saveToConfigFile(saved, "S");
  CHilbertMap::TLikelihoodOptions b;
  b.loadFromConfigFile(saved, "S");
  EXPECT_EQ(sfgmp::fieldsToText(a), sfgmp::fieldsToText(b));
  std::ostringstream dump;
  b.dumpToTextStream(dump);
  for (const char* key : {"zRandom", "freeOutlier", "boundary.freeThreshold", "searchRadius"})
    EXPECT_NE(dump.str().find(key), std::string::npos) << key;

  auto error = [](const std::string& body) -> std::string {
    mrpt::config::CConfigFileMemory c("[L]\n" + body);
    CHilbertMap::TLikelihoodOptions o;
    try {
      o.loadFromConfigFile(c, "L");
    } catch (const sfgmp::InvalidArgument& e) {
      return e.what();
    }
    return "";
  };
  std::string m = error("zHit = 1.5\n");
  EXPECT_NE(m.find("zHit"), std::string::npos) << m;
  m = error("boundary.occupiedThreshold = 0.4\nboundary.freeThreshold = 0.5\n");
  EXPECT_NE(m.find("freeThreshold"), std::string::npos) << m;
  EXPECT_NE(m.find("L"), std::string::npos) << m;
}

TEST(CHilbertMap, InsertedScansOfAKnownRoomTrainTheMap) {
  const sfgmp::test::Room room = roomWithBox();
  CHilbertMap map = trainedRoomMap(room, sfgmp::FeatureKind::Sparse);
  EXPECT_FALSE(map.isEmpty());
  EXPECT_EQ(map.insertedScans(), 6);

  // Oracle: the exact hit points of a fresh scan, and points half way along its beams.
  const auto probe = sfgmp::test::scanRoom(room, -1, 0.5, 0.1, 90, -sfgmp::test::kPi, 3.1);
  int hitsOccupied = 0, beamsFree = 0, n = 0;
  for (size_t i = 0; i < probe.ranges.size(); ++i) {
    const double a = probe.theta + probe.angles[i], r = probe.ranges[i];
    ++n;
    if (map.occupancy(probe.x + r * std::cos(a), probe.y + r * std::sin(a)) > 0.5) ++hitsOccupied;
    if (map.occupancy(probe.x + 0.5 * r * std::cos(a), probe.y + 0.5 * r * std::sin(a)) < 0.5)
      ++beamsFree;
  }
  EXPECT_GE(hitsOccupied, 0.95 * n) << hitsOccupied << " of " << n;
  EXPECT_GE(beamsFree, 0.95 * n) << beamsFree << " of " << n;

  // Observations it cannot use are refused; clear() forgets everything.
  mrpt::obs::CObservationOdometry odometry;
  EXPECT_FALSE(map.insertObservation(odometry));
  CHilbertMap cleared = map;
  cleared.clear();
  EXPECT_TRUE(cleared.isEmpty());
  EXPECT_EQ(cleared.insertedScans(), 0);
  EXPECT_DOUBLE_EQ(cleared.occupancy(5, 0), 0.5);
  // The copy was independent.
  EXPECT_FALSE(map.isEmpty());
}

TEST(CHilbertMap, InsertionIsDeterministic) {
  const sfgmp::test::Room room = roomWithBox();
  const CHilbertMap a = trainedRoomMap(room, sfgmp::FeatureKind::Sparse, 1);
  const CHilbertMap b = trainedRoomMap(room, sfgmp::FeatureKind::Sparse, 1);
  EXPECT_EQ((a.hilbertMap().weights() - b.hilbertMap().weights()).cwiseAbs().maxCoeff(), 0.0);
}

TEST(CHilbertMap, LikelihoodPrefersTheTruePoseInTheFixtureRoom) {
  const sfgmp::test::Room room = roomWithBox();
  CHilbertMap map = trainedRoomMap(room, sfgmp::FeatureKind::Sparse);
  const auto offsets = {mrpt::poses::CPose2D(0.25, 0, 0), mrpt::poses::CPose2D(-0.25, 0, 0),
                        mrpt::poses::CPose2D(0, 0.25, 0), mrpt::poses::CPose2D(0, -0.25, 0),
                        mrpt::poses::CPose2D(0, 0, 5 * sfgmp::test::kPi / 180),
                        mrpt::poses::CPose2D(0, 0, -5 * sfgmp::test::kPi / 180)};
  // Fresh scans (not those the map was trained on), 180 beams over 180 degrees.
  for (const auto& at : {sfgmp::Vec<3>(-1.5, 1.0, 0.4), sfgmp::Vec<3>(2.5, 2.0, -2.0),
                         sfgmp::Vec<3>(-2.0, -2.5, 1.2), sfgmp::Vec<3>(3.0, -1.0, 3.0)}) {
    const auto s = sfgmp::test::scanRoom(room, at.x(), at.y(), at.z(), 180, -1.5, 1.5);
    mrpt::obs::CObservation2DRangeScan obs;
    mrpt::poses::CPose2D pose;
    sfgmp::mrpt::toMrptScan(s, obs, pose);
    ASSERT_TRUE(map.canComputeObservationLikelihood(obs));
    const double atTruth = map.computeObservationLikelihood(obs, mrpt::poses::CPose3D(pose));
    for (const auto& offset : offsets) {
      const mrpt::poses::CPose2D off(pose.x() + offset.x(), pose.y() + offset.y(),
                                     pose.phi() + offset.phi());
      EXPECT_GT(atTruth, map.computeObservationLikelihood(obs, mrpt::poses::CPose3D(off)))
          << at.transpose() << " against " << offset.asString();
    }
    // The same value as the core sensor model gives for the scan seen from the world (up to
    // the float ranges of an MRPT scan).
    const sfgmp::ScanLikelihoodModel model(map.occupancyField(), map.likelihoodOptions.model());
    EXPECT_NEAR(atTruth, model.logLikelihood(s), 1e-4 * std::abs(atTruth));
  }
  // Changing the options (they are public) takes effect at once; so does training.
  mrpt::obs::CObservation2DRangeScan obs;
  mrpt::poses::CPose2D pose;
  sfgmp::mrpt::toMrptScan(sfgmp::test::scanRoom(room, 0.5, 2.0, 0.0, 90, -1.5, 1.5), obs, pose);
  const double before = map.computeObservationLikelihood(obs, mrpt::poses::CPose3D(pose));
  map.likelihoodOptions.decimation = 1;
  const double all = map.computeObservationLikelihood(obs, mrpt::poses::CPose3D(pose));
  EXPECT_NE(all, before);
  EXPECT_THROW(
      {
        map.likelihoodOptions.sigmaHit = -1;
        map.computeObservationLikelihood(obs, mrpt::poses::CPose3D(pose));
      },
      sfgmp::InvalidArgument);
  map.likelihoodOptions.sigmaHit = 0.15;
  map.clear();
  EXPECT_NE(map.computeObservationLikelihood(obs, mrpt::poses::CPose3D(pose)), all);
  mrpt::obs::CObservationOdometry odometry;
  EXPECT_FALSE(map.canComputeObservationLikelihood(odometry));
}

TEST(CHilbertMap, ItsPointsAreTheOccupiedBoundaryFacingFreeSpace) {
  const sfgmp::test::Room room = roomWithBox();
  CHilbertMap map = trainedRoomMap(room, sfgmp::FeatureKind::Sparse);
  const mrpt::maps::CSimplePointsMap* points = map.getAsSimplePointsMap();
  ASSERT_NE(points, nullptr);
  ASSERT_GT(points->size(), 200u);
  // Every point is on the contour p = occupiedThreshold, on a wall or the box (the map's
  // boundary sits within a feature spacing of the true surface), and every wall and the box has
  // points.
  const double threshold = map.likelihoodOptions.boundary.occupiedThreshold;
  int east = 0, west = 0, north = 0, south = 0, box = 0;
  for (size_t i = 0; i < points->size(); ++i) {
    float x = 0, y = 0, z = 0;
    points->getPoint(i, x, y, z);
    EXPECT_NEAR(map.occupancy(x, y), threshold, 0.02) << x << ", " << y;
    EXPECT_TRUE(room.onSurface(sfgmp::Vec<2>(x, y), 0.2)) << x << ", " << y;
    east += x > 4.5;
    west += x < -4.5;
    north += y > 4.5;
    south += y < -4.5;
    box += std::abs(x - 1.0) < 0.7 && std::abs(y) < 1.0;
  }
  for (const int n : {east, west, north, south, box}) EXPECT_GT(n, 10);
  // Kept while the map is the same; rebuilt when it changes.
  EXPECT_EQ(map.getAsSimplePointsMap(), points);
  map.clear();
  EXPECT_TRUE(map.getAsSimplePointsMap()->empty());
}

TEST(CHilbertMap, MatchingIsThatOfItsBoundaryPoints) {
  const sfgmp::test::Room room = roomWithBox();
  const CHilbertMap map = trainedRoomMap(room, sfgmp::FeatureKind::Sparse);
  const mrpt::maps::CSimplePointsMap& boundary = *map.getAsSimplePointsMap();
  // A points map of the east wall and of the box's west face, seen from a frame displaced by
  // 0.1 m along x.
  mrpt::maps::CSimplePointsMap points;
  for (double y = -3; y <= 3; y += 0.25) points.insertPoint(5.0 - 0.1, y, 0);
  for (double y = -0.6; y <= 0.6; y += 0.2) points.insertPoint(0.5 - 0.1, y, 0);
  mrpt::tfest::TMatchingPairList pairs;
  mrpt::maps::TMatchingParams params;
  params.maxDistForCorrespondence = 0.5;
  mrpt::maps::TMatchingExtraResults extra;
  const mrpt::poses::CPose2D pose(0.1, 0, 0);
  map.determineMatching2D(&points, pose, pairs, params, extra);
  ASSERT_GE(pairs.size(), 0.9 * points.size());
  EXPECT_GE(extra.correspondencesRatio, 0.9f);
  double sum = 0;
  for (const auto& p : pairs) {
    // globalIdx is the index of the paired point in getAsSimplePointsMap() ...
    ASSERT_LT(p.globalIdx, boundary.size());
    float bx = 0, by = 0, bz = 0;
    boundary.getPoint(p.globalIdx, bx, by, bz);
    EXPECT_EQ(bx, p.global.x);
    EXPECT_EQ(by, p.global.y);
    // ... and it is the nearest boundary point to the transformed local point (brute force).
    double gx = 0, gy = 0;
    pose.composePoint(p.local.x, p.local.y, gx, gy);
    double best = 1e300;
    for (size_t i = 0; i < boundary.size(); ++i) {
      float x = 0, y = 0, z = 0;
      boundary.getPoint(i, x, y, z);
      best = std::min(best, (x - gx) * (x - gx) + (y - gy) * (y - gy));
    }
    const double d2 = (bx - gx) * (bx - gx) + (by - gy) * (by - gy);
    EXPECT_NEAR(d2, best, 1e-4);
    EXPECT_NEAR(p.errorSquareAfterTransformation, d2, 1e-4);
    sum += d2;
  }
  // MRPT's statistic: the mean of the squared distances.
  EXPECT_NEAR(extra.sumSqrDist, sum / pairs.size(), 1e-4);
  // Several local points near one boundary point: onlyUniqueRobust keeps one pair per index.
  // (MRPT skips the search when the other map's bounding box lies outside this one's: the points
  // stay inside the room.)
  mrpt::maps::CSimplePointsMap dense;
  for (double y = -1; y <= 1; y += 0.01) dense.insertPoint(4.7, y, 0);
  params.onlyUniqueRobust = false;
  map.determineMatching2D(&dense, mrpt::poses::CPose2D(), pairs, params, extra);
  std::set<uint32_t> indices;
  for (const auto& p : pairs) indices.insert(p.globalIdx);
  ASSERT_LT(indices.size(), pairs.size());
  params.onlyUniqueRobust = true;
  map.determineMatching2D(&dense, mrpt::poses::CPose2D(), pairs, params, extra);
  std::set<uint32_t> unique;
  for (const auto& p : pairs) EXPECT_TRUE(unique.insert(p.globalIdx).second) << p.globalIdx;
  // Squared distance to the nearest boundary point, capped at searchRadius^2.
  EXPECT_FLOAT_EQ(map.squareDistanceToClosestCorrespondence(-2.0f, 0.0f), 0.25f);
  EXPECT_LT(map.squareDistanceToClosestCorrespondence(4.9f, 1.0f), 0.15f * 0.15f);
  // Another Hilbert map is matched through its points; a map with none gives no pairs.
  map.determineMatching2D(&map, mrpt::poses::CPose2D(), pairs, params, extra);
  EXPECT_EQ(pairs.size(), boundary.size());
  mrpt::maps::COccupancyGridMap2D grid;
  map.determineMatching2D(&grid, mrpt::poses::CPose2D(), pairs, params, extra);
  EXPECT_TRUE(pairs.empty());
  EXPECT_GT(map.compute3DMatchingRatio(&points, mrpt::poses::CPose3D(0.1, 0, 0, 0, 0, 0), {}),
            0.5f);
}

TEST(CHilbertMap, SerialisationRoundTripIsExactForEveryFeatureKind) {
  const sfgmp::test::Room room = roomWithBox();
  for (const auto kind : {sfgmp::FeatureKind::Sparse, sfgmp::FeatureKind::Fourier,
                          sfgmp::FeatureKind::Nystrom}) {
    CHilbertMap map = trainedRoomMap(room, kind, 1, 64, 2);
    map.insertionOptions.seed = 99;
    map.likelihoodOptions.searchRadius = 0.7;
    map.renderOptions.maxPixels = 512;
    map.genericMapParams.enableObservationLikelihood = false;
    const auto copy = roundTrip(map);
    ASSERT_TRUE(copy);
    const auto& a = map.hilbertMap();
    const auto& b = copy->hilbertMap();
    EXPECT_EQ(b.features().kind(), kind);
    EXPECT_EQ(b.features().size(), a.features().size());
    EXPECT_EQ(b.weights().size(), a.weights().size());
    EXPECT_EQ((a.weights() - b.weights()).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ(b.steps(), a.steps());
    EXPECT_EQ(copy->insertedScans(), map.insertedScans());
    EXPECT_EQ(b.options().gamma, a.options().gamma);
    EXPECT_EQ(b.options().seed, a.options().seed);
    EXPECT_EQ(b.bounds().lo, a.bounds().lo);
    EXPECT_EQ(b.bounds().hi, a.bounds().hi);
    EXPECT_EQ(copy->insertionOptions.seed, 99u);
    EXPECT_EQ(copy->likelihoodOptions.searchRadius, 0.7);
    EXPECT_EQ(copy->renderOptions.maxPixels, 512);
    EXPECT_FALSE(copy->genericMapParams.enableObservationLikelihood);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-6, 6);
    for (int i = 0; i < 200; ++i) {
      const sfgmp::Vec<2> x(u(rng), u(rng));
      sfgmp::Vec<2> ga, gb;
      EXPECT_EQ(a.occupancy(x, ga), b.occupancy(x, gb)) << sfgmp::toString(kind);
      EXPECT_EQ(ga, gb);
    }
  }
}

TEST(CHilbertMap, TheArchiveHoldsTheHmapBytes) {
  // One map format: the archive embeds exactly what sfgmp::io::encodeMap (and so saveMap) writes.
  CHilbertMap map = trainedRoomMap(roomWithBox(), sfgmp::FeatureKind::Sparse, 1, 64, 2);
  const std::string hmap = sfgmp::io::encodeMap(map.hilbertMap());
  const std::vector<uint8_t> archive = archiveBytes(map);
  const std::string text(archive.begin(), archive.end());
  EXPECT_NE(text.find(hmap), std::string::npos);
  // Options survive bit-exactly, whatever their number of digits.
  map.likelihoodOptions.searchRadius = 0.1234567890123456789;
  map.insertionOptions.freePerMetre = 1.0 / 3.0;
  const auto copy = roundTrip(map);
  ASSERT_TRUE(copy);
  EXPECT_EQ(copy->likelihoodOptions.searchRadius, map.likelihoodOptions.searchRadius);
  EXPECT_EQ(copy->insertionOptions.freePerMetre, map.insertionOptions.freePerMetre);
}

// A version-1 archive (written before the likelihood options were tabled) named the boundary's
// threshold and step occupiedThreshold and searchStep: they load as boundary.*, and the sensor
// model keeps its default threshold.
TEST(CHilbertMap, VersionOneArchivesKeepTheirBoundaryOptions) {
  const CHilbertMap map = trainedRoomMap(roomWithBox(), sfgmp::FeatureKind::Sparse, 1, 64, 1);
  const std::vector<uint8_t> v2 = archiveBytes(map);
  const std::string text(v2.begin(), v2.end());
  const size_t magic = text.find("SFGMPMAP");
  ASSERT_NE(magic, std::string::npos);
  ASSERT_EQ(v2[magic - 9], 2u);  // the version byte precedes the map bytes' 64-bit length
  // The options text is length-prefixed: rewrite it as version 1 wrote it.
  const size_t at = text.find("[insertOpts]");
  ASSERT_NE(at, std::string::npos);
  uint64_t length = 0;
  std::memcpy(&length, &v2[at - 8], 8);
  std::string options = text.substr(at, length);
  const size_t section = options.find("[likelihoodOpts]");
  ASSERT_NE(section, std::string::npos);
  const size_t next = options.find("\n[", section + 1);
  options.replace(section, next - section,
                  "[likelihoodOpts]\ndecimation = 7\nrangeLimit = 33\noccupiedThreshold = 0.6\n"
                  "searchStep = 0.04\nsearchRadius = 0.45\n");
  std::vector<uint8_t> v1(v2.begin(), v2.begin() + static_cast<long>(at - 8));
  v1[magic - 9] = 1;
  const uint64_t n = options.size();
  v1.insert(v1.end(), reinterpret_cast<const uint8_t*>(&n), reinterpret_cast<const uint8_t*>(&n) + 8);
  v1.insert(v1.end(), options.begin(), options.end());
  v1.insert(v1.end(), v2.begin() + static_cast<long>(at + length), v2.end());

  mrpt::io::CMemoryStream stream;
  stream.assignMemoryNotOwn(v1.data(), v1.size());
  auto in = mrpt::serialization::archiveFrom(stream);
  const auto object = in.ReadObject();
  const auto* copy = dynamic_cast<const CHilbertMap*>(object.get());
  ASSERT_NE(copy, nullptr);
  const auto& o = copy->likelihoodOptions;
  EXPECT_EQ(o.decimation, 7);
  EXPECT_DOUBLE_EQ(o.rangeLimit, 33);
  EXPECT_DOUBLE_EQ(o.boundary.occupiedThreshold, 0.6);
  EXPECT_DOUBLE_EQ(o.boundary.step, 0.04);
  EXPECT_DOUBLE_EQ(o.searchRadius, 0.45);
  EXPECT_DOUBLE_EQ(o.occupiedThreshold, sfgmp::ScanLikelihoodOptions{}.occupiedThreshold);
  EXPECT_EQ(copy->hilbertMap().weights(), map.hilbertMap().weights());
}

TEST(CHilbertMap, TruncatedOrCorruptArchivesThrow) {
  const CHilbertMap map = trainedRoomMap(roomWithBox(), sfgmp::FeatureKind::Fourier, 1, 77, 1);
  const std::vector<uint8_t> full = archiveBytes(map);
  const auto read = [](const std::vector<uint8_t>& bytes, size_t keep) {
    mrpt::io::CMemoryStream stream;
    stream.assignMemoryNotOwn(bytes.data(), keep);
    auto in = mrpt::serialization::archiveFrom(stream);
    in.ReadObject();
  };
  const auto message = [&](const std::vector<uint8_t>& bytes) -> std::string {
    try {
      read(bytes, bytes.size());
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NO_THROW(read(full, full.size()));
  for (const size_t keep : {size_t{10}, full.size() / 3, full.size() / 2, full.size() - 3})
    EXPECT_ANY_THROW(read(full, keep)) << keep;

  // The map bytes start with the .hmap magic, after their 64-bit length.
  const std::string text(full.begin(), full.end());
  const size_t magic = text.find("SFGMPMAP");
  ASSERT_NE(magic, std::string::npos);
  ASSERT_GE(magic, 8u);
  // A flipped weight bit: the .hmap checksum catches it.
  std::vector<uint8_t> flipped = full;
  flipped[magic + 200] ^= 0x10;
  std::string m = message(flipped);
  EXPECT_NE(m.find("corrupt"), std::string::npos) << m;
  // A garbage length: beyond the memory budget it is refused before anything is allocated;
  // within it, the stream ends first.
  for (const uint64_t length : {uint64_t{1} << 62, uint64_t{full.size()} + 4096}) {
    std::vector<uint8_t> bad = full;
    std::memcpy(&bad[magic - 8], &length, 8);
    m = message(bad);
    EXPECT_FALSE(m.empty()) << length;
    if (length > full.size() + 4096) {
      EXPECT_NE(m.find("memory budget"), std::string::npos) << m;
    }
  }
}

TEST(CHilbertMap, WrapsAFittedMapAsAnOccupancyField) {
  sfgmp::LabelledPoints<2> data;
  const auto scans = sfgmp::test::roomScans(roomWithBox(), {{0, 0}, {-2, 1}});
  sfgmp::ScanSamplingOptions so;
  so.freePerMetre = 2;
  data = sfgmp::scansToPoints(scans, so);
  sfgmp::HilbertMapOptions o;
  o.spacing = 0.2;
  o.gamma = 40;
  auto fitted = sfgmp::HilbertMap<2>::fit(data, o);
  CHilbertMap wrapped(fitted);
  EXPECT_FALSE(wrapped.isEmpty());
  const sfgmp::OccupancyField<2>& field = wrapped.occupancyField();
  EXPECT_EQ(field.occupancy(sfgmp::Vec<2>(5, 0.3)), fitted.occupancy(sfgmp::Vec<2>(5, 0.3)));
  CHilbertMap other;
  other.setHilbertMap(fitted);
  EXPECT_EQ(other.occupancy(-1, 2), fitted.occupancy(sfgmp::Vec<2>(-1, 2)));
  EXPECT_NE(other.asString().find("sparse"), std::string::npos) << other.asString();
}

TEST(CHilbertMap, DrawsATexturedPlaneAndWritesAPngAndTheMap) {
  CHilbertMap map = trainedRoomMap(roomWithBox(), sfgmp::FeatureKind::Sparse, 1);
  map.renderOptions.pixelSize = 0.1;
  mrpt::opengl::CSetOfObjects scene;
  map.getVisualizationInto(scene);
  ASSERT_EQ(scene.size(), 1u);
  auto plane = scene.getByClass<mrpt::opengl::CTexturedPlane>();
  ASSERT_TRUE(plane);
  EXPECT_TRUE(plane->textureImageHasBeenAssigned());
  // The texture: grey levels 1 - p of the texel centres (row r at y = min_y + (r + 1/2) h).
  const mrpt::img::CImage& texture = plane->getTextureImage();
  const auto b = map.hilbertMap().bounds();
  ASSERT_EQ(texture.getWidth(), static_cast<size_t>(std::ceil((b.hi.x() - b.lo.x()) / 0.1)));
  for (const auto& [c, r] : {std::pair<int, int>{10, 20}, {60, 50}, {100, 3}}) {
    const double p = map.occupancy(b.lo.x() + (c + 0.5) * 0.1, b.lo.y() + (r + 0.5) * 0.1);
    EXPECT_NEAR(*texture.ptr<uint8_t>(c, r), 255.0 * (1 - p), 0.51) << c << ", " << r;
  }
  // Drawn again, the same pixels (computed once); after the map changes, new ones.
  const auto pixels = [](const mrpt::opengl::CSetOfObjects& s) {
    const auto& img = s.getByClass<mrpt::opengl::CTexturedPlane>()->getTextureImage();
    std::vector<uint8_t> v;
    for (unsigned r = 0; r < img.getHeight(); ++r)
      for (unsigned c = 0; c < img.getWidth(); ++c) v.push_back(*img.ptr<uint8_t>(c, r));
    return v;
  };
  mrpt::opengl::CSetOfObjects again;
  map.getVisualizationInto(again);
  EXPECT_EQ(pixels(again), pixels(scene));
  mrpt::obs::CObservation2DRangeScan obs;
  mrpt::poses::CPose2D pose;
  sfgmp::mrpt::toMrptScan(sfgmp::test::scanRoom(roomWithBox(), -3, 3, 0.2, 180, -1.5, 1.5), obs,
                          pose);
  ASSERT_TRUE(map.insertObservation(obs, mrpt::poses::CPose3D(pose)));
  mrpt::opengl::CSetOfObjects trained;
  map.getVisualizationInto(trained);
  EXPECT_NE(pixels(trained), pixels(scene));
  map.renderOptions.pixelSize = 0.2;
  mrpt::opengl::CSetOfObjects coarse;
  map.getVisualizationInto(coarse);
  EXPECT_EQ(coarse.getByClass<mrpt::opengl::CTexturedPlane>()->getTextureImage().getWidth(),
            static_cast<size_t>(std::ceil((b.hi.x() - b.lo.x()) / 0.2)));
  map.renderOptions.pixelSize = 0.1;
  map.genericMapParams.enableSaveAs3DObject = false;
  mrpt::opengl::CSetOfObjects none;
  map.getVisualizationInto(none);
  EXPECT_EQ(none.size(), 0u);

  const sfgmp::test::TempDir tmp;  // this run's own: another run on the machine writes the same names
  const auto dir = tmp.path();
  const std::string prefix = (dir / "room").string();
  map.saveMetricMapRepresentationToFile(prefix);
  std::ifstream png(prefix + ".png", std::ios::binary);
  ASSERT_TRUE(png.good());
  char magic[8] = {};
  png.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  // ... and the map itself, for sfgmp plan / eval: the same field, bit for bit.
  const auto loaded = sfgmp::io::loadMapAs<2>(prefix + ".hmap");
  EXPECT_EQ((loaded.weights() - map.hilbertMap().weights()).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(loaded.occupancy(sfgmp::Vec<2>(4.9, 0.3)), map.occupancy(4.9, 0.3));
}
