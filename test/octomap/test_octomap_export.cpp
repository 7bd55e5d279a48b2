/// \file test_octomap_export.cpp
/// \brief `export`: a 3D Hilbert map written as an OcTree and read back by liboctomap's own
/// readers: in .ot every leaf's probability is the map's at the leaf centre, in .bt every voxel is
/// occupied exactly where the map says p >= 0.5; the unknown band, the grid and bad paths.

#include "../io/test_support.hpp"
#include "sfgmp/octomap/export.hpp"
#include "sfgmp/world.hpp"

#include <octomap/OcTree.h>

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <sstream>

namespace sfgmp::octomap {
namespace {

// A 2 m x 2 m x 1 m room with a box in it, as a sparse Hilbert map on 0.2 m features.
const HilbertMap<3>& roomMap() {
  static const HilbertMap<3> map = [] {
    World<3> w;
    w.bounds = {Vec<3>(0, 0, 0), Vec<3>(2, 2, 1)};
    w.boxes.push_back({Vec<3>(1.0, 1.0, 0.5), Vec<3>(0.3, 0.3, 0.3)});
    WorldSamplingOptions s;
    s.seed = 3;
    s.occupiedPerMetre = 60;
    s.freeDensity = 400;
    HilbertMapOptions o;
    o.gamma = 20;
    o.spacing = 0.2;
    o.margin = 0.4;
    o.epochs = 3;
    return HilbertMap<3>::fit(sampleTrainingData(w, s), o);
  }();
  return map;
}

std::unique_ptr<::octomap::OcTree> readTree(const std::string& bytes, bool binary) {
  std::istringstream in(bytes, std::ios::binary);
  if (binary) {
    auto tree = std::make_unique<::octomap::OcTree>(0.1);
    if (!tree->readBinary(in)) return nullptr;
    return tree;
  }
  std::unique_ptr<::octomap::AbstractOcTree> tree(::octomap::AbstractOcTree::read(in));
  auto* ot = dynamic_cast<::octomap::OcTree*>(tree.get());
  if (ot == nullptr) return nullptr;
  tree.release();
  return std::unique_ptr<::octomap::OcTree>(ot);
}

double sigmoid(double z) { return 1.0 / (1.0 + std::exp(-z)); }

TEST(OctomapExport, FullTreeKeepsTheMapsProbabilityAtEveryLeafCentre) {
  const HilbertMap<3>& map = roomMap();
  OctomapExportOptions o;
  o.resolution = 0.1;
  OctomapExportReport r;
  const std::unique_ptr<::octomap::OcTree> tree = readTree(encodeOcTree(map, false, o, &r), false);
  ASSERT_TRUE(tree);
  EXPECT_DOUBLE_EQ(tree->getResolution(), 0.1);
  // The grid covers the map's bounds: 2 m + 2 x 0.4 m margin per horizontal axis.
  for (int a = 0; a < 3; ++a) {
    EXPECT_LE(r.bounds.lo[a], map.bounds().lo[a]);
    EXPECT_GE(r.bounds.hi[a], map.bounds().hi[a]);
    EXPECT_LT(map.bounds().lo[a] - r.bounds.lo[a], 0.1 + 1e-9);
  }
  EXPECT_EQ(r.gridLeaves, r.occupiedLeaves + r.freeLeaves + r.unknownLeaves);
  EXPECT_GT(r.occupiedLeaves, 0);
  EXPECT_GT(r.freeLeaves, 0);
  std::int64_t leaves = 0, occupied = 0;
  double worst = 0;
  for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end; ++it) {
    ASSERT_EQ(it.getDepth(), tree->getTreeDepth());  // nothing merged: every leaf is a grid cell
    const ::octomap::point3d c = it.getCoordinate();
    const Vec<3> x(c.x(), c.y(), c.z());
    // The stored value is the map's logit as a float: its probability matches the map's.
    worst = std::max(worst, std::abs(sigmoid(it->getLogOdds()) - map.occupancy(x)));
    EXPECT_NEAR(it->getLogOdds(), map.logit(x), 1e-5 * (1 + std::abs(map.logit(x))));
    ++leaves;
    occupied += tree->isNodeOccupied(*it) ? 1 : 0;
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_EQ(leaves, r.occupiedLeaves + r.freeLeaves);
  EXPECT_EQ(occupied, r.occupiedLeaves);
  // The box's centre is occupied, the free space beside it free.
  EXPECT_GT(tree->search(1.0, 1.0, 0.5)->getOccupancy(), 0.9);
  EXPECT_LT(tree->search(0.4, 0.4, 0.5)->getOccupancy(), 0.1);
}

TEST(OctomapExport, BinaryTreeIsOccupiedExactlyWhereTheMapIs) {
  const HilbertMap<3>& map = roomMap();
  OctomapExportOptions o;
  o.resolution = 0.1;
  o.unknownBand = 0.05;
  OctomapExportReport r;
  const std::unique_ptr<::octomap::OcTree> tree = readTree(encodeOcTree(map, true, o, &r), true);
  ASSERT_TRUE(tree);
  EXPECT_TRUE(r.binary);
  EXPECT_GT(r.unknownLeaves, 0);  // the margin beyond the data is near the prior
  // Every grid cell (pruned leaves included): unknown inside the band, else occupied iff p >= 0.5.
  std::int64_t cells = 0, known = 0;
  for (double x = r.bounds.lo[0] + 0.05; x < r.bounds.hi[0]; x += 0.1)
    for (double y = r.bounds.lo[1] + 0.05; y < r.bounds.hi[1]; y += 0.1)
      for (double z = r.bounds.lo[2] + 0.05; z < r.bounds.hi[2]; z += 0.1) {
        ++cells;
        const ::octomap::OcTreeKey key = tree->coordToKey(x, y, z);
        const ::octomap::point3d c = tree->keyToCoord(key);
        const double p = map.occupancy(Vec<3>(c.x(), c.y(), c.z()));
        const ::octomap::OcTreeNode* node = tree->search(key);
        if (std::abs(p - 0.5) <= 0.05 - 1e-9) {
          EXPECT_EQ(node, nullptr) << x << " " << y << " " << z << " p " << p;
          continue;
        }
        if (std::abs(p - 0.5) <= 0.05 + 1e-9) continue;  // float rounding at the band's edge
        ASSERT_NE(node, nullptr) << x << " " << y << " " << z << " p " << p;
        ++known;
        EXPECT_EQ(tree->isNodeOccupied(node), p >= 0.5) << x << " " << y << " " << z << " p " << p;
      }
  EXPECT_EQ(cells, r.gridLeaves);
  EXPECT_GT(known, 0);
  EXPECT_LE(r.treeNodes, r.occupiedLeaves + r.freeLeaves + 1);  // pruned
}

TEST(OctomapExport, WritesFilesByExtensionAndRejectsOthers) {
  test::TempDir dir;
  OctomapExportOptions o;
  o.resolution = 0.2;
  const OctomapExportReport ot = exportOcTree(roomMap(), dir.file("room.ot"), o);
  const OctomapExportReport bt = exportOcTree(roomMap(), dir.file("room.BT"), o);
  EXPECT_FALSE(ot.binary);
  EXPECT_TRUE(bt.binary);
  std::unique_ptr<::octomap::AbstractOcTree> a(::octomap::AbstractOcTree::read(dir.file("room.ot")));
  ASSERT_TRUE(a);
  EXPECT_EQ(a->getTreeType(), "OcTree");
  ::octomap::OcTree b(0.2);
  EXPECT_TRUE(b.readBinary(dir.file("room.BT")));
  EXPECT_DOUBLE_EQ(b.getResolution(), 0.2);
  try {
    exportOcTree(roomMap(), dir.file("room.png"), o);
    FAIL() << "no error for a .png output";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("room.png"), std::string::npos) << e.what();
  }
  o.unknownBand = 0.5;
  EXPECT_THROW(exportOcTree(roomMap(), dir.file("x.ot"), o), InvalidArgument);
  o.unknownBand = 0;
  o.resolution = -1;
  EXPECT_THROW(exportOcTree(roomMap(), dir.file("x.ot"), o), InvalidArgument);
}

TEST(OctomapExport, RefusesAGridBeyondTheMemoryBudget) {
  OctomapExportOptions o;
  o.resolution = 1e-4;  // 2.8e4 x 2.8e4 x 1.8e4 leaves
  EXPECT_THROW(encodeOcTree(roomMap(), false, o), std::exception);
}

}  // namespace
}  // namespace sfgmp::octomap
