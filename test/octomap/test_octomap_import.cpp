/// \file test_octomap_import.cpp
/// \brief OctoMap import: the real geb079.bt against the dataset README's facts and OctoMap's
/// own queries, a synthetic tree in both file formats, sampling options, the scan graph against
/// OctoMap's reader, and truncated / garbage files.

#include "../io/test_support.hpp"
#include "sfgmp/octomap/import.hpp"

#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>
#include <octomap/ScanGraph.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

namespace sfgmp::octomap {
namespace {

using test::errorOf;

// A small tree: an occupied 0.4 m cube (pruned into one big leaf) inside free space.
::octomap::OcTree syntheticTree() {
  ::octomap::OcTree tree(0.1);
  for (double x = -0.95; x < 1.0; x += 0.1)
    for (double y = -0.95; y < 1.0; y += 0.1)
      for (double z = -0.95; z < 1.0; z += 0.1) {
        const bool occupied = x > 0 && x < 0.4 && y > 0 && y < 0.4 && z > 0 && z < 0.4;
        tree.updateNode(::octomap::point3d(float(x), float(y), float(z)), occupied);
      }
  tree.toMaxLikelihood();
  tree.prune();
  return tree;
}

TEST(OctomapImport, SyntheticTreeBothFormatsAgreeWithOctomap) {
  test::TempDir dir;
  ::octomap::OcTree tree = syntheticTree();
  ASSERT_TRUE(tree.writeBinary(dir.file("t.bt")));
  ASSERT_TRUE(tree.write(dir.file("t.ot")));
  OctomapImportOptions o;
  const LabelledPoints<3> bt = octomapToPoints(dir.file("t.bt"), o);
  const LabelledPoints<3> ot = octomapToPoints(dir.file("t.ot"), o);
  // 20^3 voxels of 0.1 m, every one known: 4^3 occupied, the rest free, whatever the pruning.
  ASSERT_EQ(bt.size(), 8000);
  EXPECT_EQ(bt.labels.sum(), 64);
  EXPECT_EQ(ot.size(), bt.size());
  EXPECT_EQ(ot.points, bt.points);
  EXPECT_EQ(ot.labels, bt.labels);
  std::set<std::array<long, 3>> seen;
  for (Eigen::Index i = 0; i < bt.size(); ++i) {
    const Vec<3> p = bt.points.row(i).transpose();
    const ::octomap::OcTreeNode* node = tree.search(p[0], p[1], p[2]);
    ASSERT_NE(node, nullptr);
    EXPECT_EQ(tree.isNodeOccupied(node) ? 1 : 0, bt.labels[i]) << p.transpose();
    EXPECT_EQ(bt.scan[i], -1);
    seen.insert({std::lround(p[0] * 20), std::lround(p[1] * 20), std::lround(p[2] * 20)});
  }
  EXPECT_EQ(seen.size(), 8000u);  // every voxel exactly once

  // Without subdivision: one point per leaf.
  o.subdividePruned = false;
  const LabelledPoints<3> leaves = octomapToPoints(dir.file("t.bt"), o);
  const OctomapInfo info = octomapInfo(dir.file("t.bt"));
  EXPECT_EQ(leaves.size(), info.occupiedLeaves + info.freeLeaves);
  EXPECT_EQ(leaves.labels.sum(), info.occupiedLeaves);
  EXPECT_LT(leaves.size(), 8000);
  EXPECT_EQ(info.treeType, "OcTree");
  EXPECT_DOUBLE_EQ(info.resolution, 0.1);
  EXPECT_NEAR(info.bounds.lo[0], -1.0, 1e-5);
  EXPECT_NEAR(info.bounds.hi[2], 1.0, 1e-5);
}

TEST(OctomapImport, ColorOcTreeFullFormat) {
  test::TempDir dir;
  ::octomap::ColorOcTree tree(0.2);
  for (int i = 0; i < 5; ++i) {
    tree.updateNode(::octomap::point3d(0.1f + 0.2f * i, 0.1f, 0.1f), true);
    tree.setNodeColor(0.1f + 0.2f * i, 0.1f, 0.1f, 255, 0, 0);
  }
  tree.updateNode(::octomap::point3d(-0.1f, -0.1f, -0.1f), false);
  ASSERT_TRUE(tree.write(dir.file("c.ot")));
  const LabelledPoints<3> p = octomapToPoints(dir.file("c.ot"));
  EXPECT_EQ(p.size(), 6);
  EXPECT_EQ(p.labels.sum(), 5);
  EXPECT_EQ(octomapInfo(dir.file("c.ot")).treeType, "ColorOcTree");
}

TEST(OctomapImport, SamplingFractionsCapCropAndSeed) {
  test::TempDir dir;
  ::octomap::OcTree tree = syntheticTree();
  ASSERT_TRUE(tree.writeBinary(dir.file("t.bt")));
  OctomapImportOptions o;
  o.freeFraction = 0.25;
  o.seed = 4;
  const LabelledPoints<3> a = octomapToPoints(dir.file("t.bt"), o);
  EXPECT_EQ(a.labels.sum(), 64);
  EXPECT_EQ(a.size() - 64, std::llround(0.25 * (8000 - 64)));
  const LabelledPoints<3> again = octomapToPoints(dir.file("t.bt"), o);
  EXPECT_EQ(a.points, again.points);  // same seed, same points
  o.seed = 5;
  EXPECT_NE(octomapToPoints(dir.file("t.bt"), o).points, a.points);
  // Volume-proportional: free samples spread over the whole free volume, not per leaf.
  int inLowerHalf = 0;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    inLowerHalf += (a.labels[i] == 0 && a.points(i, 2) < 0) ? 1 : 0;
  const double freeKept = static_cast<double>(a.size() - 64);
  EXPECT_NEAR(inLowerHalf / freeKept, 4000.0 / 7936.0, 0.05);

  o.freeFraction = 1;
  o.maxPoints = 1000;
  const LabelledPoints<3> capped = octomapToPoints(dir.file("t.bt"), o);
  EXPECT_EQ(capped.size(), 1000);
  EXPECT_EQ(capped.labels.sum(), std::llround(64 * 1000.0 / 8000.0));

  OctomapImportOptions c;
  c.crop = Box<3>{Vec<3>(0, 0, 0), Vec<3>(0.5, 0.5, 0.5)};
  const LabelledPoints<3> cropped = octomapToPoints(dir.file("t.bt"), c);
  EXPECT_EQ(cropped.size(), 125);  // voxel centres 0.05 .. 0.45
  EXPECT_EQ(cropped.labels.sum(), 64);
  for (Eigen::Index i = 0; i < cropped.size(); ++i)
    EXPECT_TRUE(c.crop->contains(cropped.points.row(i).transpose()));

  OctomapImportOptions bad;
  bad.freeFraction = 1.5;
  EXPECT_THROW(octomapToPoints(dir.file("t.bt"), bad), InvalidArgument);
  OctomapImportOptions few;
  few.maxCandidates = 100;
  EXPECT_NE(errorOf([&] { octomapToPoints(dir.file("t.bt"), few); }).find("maxCandidates"),
            std::string::npos);
}

TEST(OctomapImport, Geb079MatchesTheDatasetReadme) {
  const std::string path = test::datasetFile("octomap/geb079.bt");
  if (path.empty()) GTEST_SKIP() << "dataset folder not found (set SFGMP_DATA)";
  const OctomapInfo info = octomapInfo(path);
  EXPECT_EQ(info.nodes, 532566);
  EXPECT_EQ(info.occupiedLeaves, 143729);
  EXPECT_EQ(info.freeLeaves, 284415);
  EXPECT_DOUBLE_EQ(info.resolution, 0.08);

  OctomapImportOptions o;
  o.subdividePruned = false;  // one point per leaf
  const LabelledPoints<3> p = octomapToPoints(path, o);
  ASSERT_EQ(p.size(), 143729 + 284415);
  EXPECT_EQ(p.labels.sum(), 143729);
  // README: bounding box [-8.0, -7.5, -0.3] .. [31.0, 7.4, 2.8] (one decimal).
  const Vec<3> lo(-8.0, -7.5, -0.3), hi(31.0, 7.4, 2.8);
  EXPECT_TRUE(((info.bounds.lo - lo).cwiseAbs().array() < 0.1).all()) << info.bounds.lo.transpose();
  EXPECT_TRUE(((info.bounds.hi - hi).cwiseAbs().array() < 0.1).all()) << info.bounds.hi.transpose();
  for (Eigen::Index i = 0; i < p.size(); ++i)
    ASSERT_TRUE((p.points.row(i).transpose().array() >= lo.array() - 0.1).all() &&
                (p.points.row(i).transpose().array() <= hi.array() + 0.1).all());

  // Labels agree with OctoMap's own look-up on a sample of points.
  ::octomap::OcTree tree(0.1);
  ASSERT_TRUE(tree.readBinary(path));
  for (Eigen::Index i = 0; i < p.size(); i += 97) {
    const ::octomap::OcTreeNode* node = tree.search(p.points(i, 0), p.points(i, 1), p.points(i, 2));
    ASSERT_NE(node, nullptr);
    EXPECT_EQ(tree.isNodeOccupied(node) ? 1 : 0, p.labels[i]);
  }

  // Volume-proportional sampling of the free space, capped.
  OctomapImportOptions s;
  s.freeFraction = 0.02;
  s.maxPoints = 200000;
  s.seed = 1;
  const LabelledPoints<3> q = octomapToPoints(path, s);
  EXPECT_LE(q.size(), 200000);
  EXPECT_GT(q.labels.sum(), 1000);
  EXPECT_GT(q.size() - q.labels.sum(), 1000);
}

TEST(OctomapImport, TruncatedAndGarbageTreesAreRejected) {
  test::TempDir dir;
  ::octomap::OcTree tree = syntheticTree();
  ASSERT_TRUE(tree.writeBinary(dir.file("t.bt")));
  ASSERT_TRUE(tree.write(dir.file("t.ot")));
  for (const std::string name : {"t.bt", "t.ot"}) {
    const std::string bytes = test::readBytes(dir.file(name));
    const std::string bad = dir.file("bad-" + name);
    for (std::size_t n :
         test::cutPoints(bytes.size(), std::max<std::size_t>(1, bytes.size() / 120))) {
      test::writeBytes(bad, bytes.substr(0, n));
      const std::string msg = errorOf([&] { octomapToPoints(bad); });
      EXPECT_NE(msg.find(bad), std::string::npos) << name << " cut at " << n << ": '" << msg << "'";
    }
  }
  // Garbage after a valid header: random bytes, and a tree that claims to nest too deep.
  std::mt19937 rng(2);
  std::string garbage = "# Octomap OcTree binary file\nid OcTree\nsize 1000\nres 0.1\ndata\n";
  for (int i = 0; i < 5000; ++i) garbage += static_cast<char>(rng());
  test::writeBytes(dir.file("g.bt"), garbage);
  EXPECT_NE(errorOf([&] { octomapToPoints(dir.file("g.bt")); }).find(dir.file("g.bt")),
            std::string::npos);
  std::string deep = "# Octomap OcTree binary file\nid OcTree\nsize 17\nres 0.1\ndata\n";
  for (int i = 0; i < 40; ++i) deep += std::string("\x03\x00", 2);
  test::writeBytes(dir.file("deep.bt"), deep);
  EXPECT_NE(errorOf([&] { octomapToPoints(dir.file("deep.bt")); }).find("depth"),
            std::string::npos);
  test::writeBytes(dir.file("text.bt"), "hello world\n");
  EXPECT_NE(errorOf([&] { octomapToPoints(dir.file("text.bt")); }).find("not an OctoMap tree"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { octomapToPoints(dir.file("absent.bt")); }).find("absent.bt"),
            std::string::npos);
  // Header size disagreeing with the data.
  std::string bytes = test::readBytes(dir.file("t.bt"));
  const std::size_t at = bytes.find("size ");
  bytes.insert(at + 5, "9");
  test::writeBytes(dir.file("size.bt"), bytes);
  EXPECT_NE(errorOf([&] { octomapToPoints(dir.file("size.bt")); }).find("nodes"),
            std::string::npos);
}

TEST(OctomapImport, OptionsAreCheckedByTheirTables) {
  OctomapImportOptions o;
  EXPECT_NO_THROW(o.validate());
  o.freeFraction = 1.5;
  EXPECT_EQ(errorOf([&] { o.validate(); }),
            "OctomapImportOptions::freeFraction must be in [0, 1], got 1.5");
  o = {};
  o.maxCandidates = 0;
  EXPECT_EQ(errorOf([&] { o.validate(); }),
            "OctomapImportOptions::maxCandidates must be > 0, got 0");
  o = {};
  o.crop = Box<3>{Vec<3>(0, 0, 0), Vec<3>(-1, 1, 1)};
  EXPECT_EQ(errorOf([&] { o.validate(); }),
            "OctomapImportOptions::crop must be a box with lo <= hi, got 0,0,0;-1,1,1");
  // The text form (headers, .ini) holds every field, the optional crop included.
  o.crop = Box<3>{Vec<3>(0, -3, -0.3), Vec<3>(8, 3, 2.8)};
  o.seed = 7;
  OctomapImportOptions back;
  fieldsFromText(fieldsToText(o), back, "test");
  ASSERT_TRUE(back.crop.has_value());
  EXPECT_EQ(back.crop->lo, o.crop->lo);
  EXPECT_EQ(back.crop->hi, o.crop->hi);
  EXPECT_EQ(back.seed, 7u);
  EXPECT_EQ(fieldsToText(back), fieldsToText(o));

  ScanGraphImportOptions s;
  EXPECT_NO_THROW(s.validate());
  s.freePerMetre = -1;
  EXPECT_EQ(errorOf([&] { s.validate(); }),
            "ScanGraphImportOptions::freePerMetre must be >= 0, got -1");
  s = {};
  s.crop = Box<3>{Vec<3>(0, 0, 0), Vec<3>(1, 1, std::nan(""))};
  EXPECT_EQ(errorOf([&] { s.validate(); }), "ScanGraphImportOptions::crop is not finite");
}

TEST(ScanGraphImport, SphericalScanMatchesOctomapsReader) {
  const std::string path = test::datasetFile("octomap/spherical_scan.graph");
  if (path.empty()) GTEST_SKIP() << "dataset folder not found (set SFGMP_DATA)";
  ScanGraphImportOptions o;
  o.seed = 3;
  const LabelledPoints<3> p = scanGraphToPoints(path, o);
  ::octomap::ScanGraph graph;
  ASSERT_TRUE(graph.readBinary(path));
  ASSERT_EQ(graph.size(), 1u);
  ::octomap::ScanNode* node = *graph.begin();
  const auto origin = node->pose.trans();
  std::vector<Vec<3>> hits;
  for (const auto& local : *node->scan) {
    const auto w = node->pose.transform(local);
    hits.emplace_back(w.x(), w.y(), w.z());
  }
  ASSERT_EQ(hits.size(), 10201u);
  // Occupied points in order are OctoMap's transformed end points (float precision there).
  std::size_t k = 0;
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    EXPECT_EQ(p.scan[i], 0);
    const Vec<3> x = p.points.row(i).transpose();
    const Vec<3> o3(origin.x(), origin.y(), origin.z());
    if (p.labels[i] == 1) {
      ASSERT_LT(k, hits.size());
      EXPECT_LT((x - hits[k]).norm(), 1e-4) << k;
      ++k;
    } else {
      // Free points lie on the segment from the sensor to the latest hit.
      ASSERT_GT(k, 0u);
      const Vec<3> ray = hits[k - 1] - o3;
      const double t = (x - o3).dot(ray) / ray.squaredNorm();
      EXPECT_GE(t, 0.0);
      EXPECT_LE(t, 1.0);
      EXPECT_LT((o3 + t * ray - x).norm(), 1e-4);
    }
  }
  EXPECT_EQ(k, hits.size());
  // Deterministic per seed; range limit drops far points.
  EXPECT_EQ(scanGraphToPoints(path, o).points, p.points);
  o.maxRange = 2.0;
  EXPECT_LT(scanGraphToPoints(path, o).labels.sum(), 10201);
}

TEST(ScanGraphImport, TruncatedAndGarbageGraphsAreRejected) {
  test::TempDir dir;
  // A graph written by OctoMap itself.
  ::octomap::ScanGraph graph;
  auto* cloud = new ::octomap::Pointcloud();
  for (int i = 0; i < 50; ++i) cloud->push_back(1.0f + 0.01f * i, 0.5f, 0.25f);
  graph.addNode(cloud, ::octomath::Pose6D(1, 2, 3, 0.1, 0.2, 0.3));
  ASSERT_TRUE(graph.writeBinary(dir.file("g.graph")));
  const LabelledPoints<3> good = scanGraphToPoints(dir.file("g.graph"));
  EXPECT_EQ(good.labels.sum(), 50);
  const std::string bytes = test::readBytes(dir.file("g.graph"));
  const std::string bad = dir.file("bad.graph");
  for (std::size_t n : test::cutPoints(bytes.size(), 13)) {
    test::writeBytes(bad, bytes.substr(0, n));
    const std::string msg = errorOf([&] { scanGraphToPoints(bad); });
    EXPECT_NE(msg.find(bad), std::string::npos) << "cut at " << n << ": '" << msg << "'";
  }
  std::string huge = bytes;
  huge[0] = huge[1] = huge[2] = huge[3] = '\xff';  // 4 billion nodes
  test::writeBytes(bad, huge);
  EXPECT_NE(errorOf([&] { scanGraphToPoints(bad); }).find("cannot fit"), std::string::npos);
  std::string points = bytes;
  points[4] = points[5] = points[6] = '\x7f';  // far too many points in scan 0
  test::writeBytes(bad, points);
  EXPECT_NE(errorOf([&] { scanGraphToPoints(bad); }).find("more than the file holds"),
            std::string::npos);
}

}  // namespace
}  // namespace sfgmp::octomap
