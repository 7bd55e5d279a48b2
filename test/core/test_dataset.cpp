// Scans to labelled points: beam geometry on a synthetic scan with known hits, the sampling scheme,
// the block hold-out split.
#include "sfgmp/dataset.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace sfgmp {
namespace {

LaserScan knownScan() {
  // Sensor at (1, 2) facing +y; beams at -90, 0, +90 and 45 degrees relative to the heading.
  LaserScan s;
  s.x = 1;
  s.y = 2;
  s.theta = M_PI / 2;
  s.angles = {-M_PI / 2, 0.0, M_PI / 2, M_PI / 4, 0.1};
  s.ranges = {3.0, 4.0, 2.5, std::sqrt(2.0), 81.83};  // the last is a no-return beam
  s.maxRange = 81.0;
  return s;
}

TEST(ScansToPoints, OccupiedPointsAtKnownHitPositions) {
  ScanSamplingOptions o;
  const auto d = scansToPoints({knownScan()}, o);
  std::vector<Vec<2>> hits;
  for (int i = 0; i < d.size(); ++i)
    if (d.labels[i] == 1) hits.emplace_back(d.points.row(i).transpose());
  ASSERT_EQ(hits.size(), 4u);
  const Vec<2> expected[] = {{4, 2}, {1, 6}, {-1.5, 2}, {0, 3}};
  for (int k = 0; k < 4; ++k) EXPECT_NEAR((hits[k] - expected[k]).norm(), 0.0, 1e-12) << k;
}

TEST(ScansToPoints, FreePointsLieOnTheBeamBeforeTheHitWithTheReferenceCount) {
  // The reference scheme: max(1, floor(d / 2)) free points per beam (test_surface_band.cpp
  // checks the surface band the defaults add).
  ScanSamplingOptions o = ScanSamplingOptions::reference();
  o.seed = 3;
  const LaserScan s = knownScan();
  const auto d = scansToPoints({s}, o);
  // Counts: 3 m -> 1, 4 m -> 2, 2.5 m -> 1, 1.41 m -> 1, no-return -> 0 (cutoff 0).
  EXPECT_EQ(d.size(), 4 + 1 + 2 + 1 + 1);
  for (int i = 0; i < d.size(); ++i) {
    if (d.labels[i] != 0) continue;
    const Vec<2> v = d.points.row(i).transpose() - Vec<2>(s.x, s.y);
    // On one of the beams, at a range below that beam's hit.
    bool onBeam = false;
    for (size_t b = 0; b + 1 < s.angles.size(); ++b) {
      const Vec<2> u(std::cos(s.theta + s.angles[b]), std::sin(s.theta + s.angles[b]));
      const double along = v.dot(u);
      if (std::abs(v.x() * u.y() - v.y() * u.x()) < 1e-9 && along >= 0 && along <= s.ranges[b])
        onBeam = true;
    }
    EXPECT_TRUE(onBeam) << "free point " << i;
  }
}

TEST(ScansToPoints, NoReturnBeamsAndRangeLimit) {
  ScanSamplingOptions o = ScanSamplingOptions::reference();
  o.noReturnCutoff = 6.0;  // free points up to 6 m along the no-return beam: floor(6 / 2) = 3
  o.rangeLimit = 3.5;      // drops the 4 m beam entirely
  const auto d = scansToPoints({knownScan()}, o);
  EXPECT_EQ(d.size(), (1 + 1) + (1 + 1) + (1 + 1) + 3);
  EXPECT_EQ((d.labels.array() == 1).count(), 3);
  const LaserScan s = knownScan();
  const Vec<2> u(std::cos(s.theta + 0.1), std::sin(s.theta + 0.1));
  int along = 0;
  for (int i = 0; i < d.size(); ++i) {
    const Vec<2> v = d.points.row(i).transpose() - Vec<2>(s.x, s.y);
    if (std::abs(v.x() * u.y() - v.y() * u.x()) < 1e-9 && v.dot(u) > 0) {
      EXPECT_EQ(d.labels[i], 0);
      EXPECT_LE(v.norm(), 6.0);
      ++along;
    }
  }
  EXPECT_EQ(along, 3);
}

TEST(ScansToPoints, SeededAndDeterministic) {
  ScanSamplingOptions o;
  o.seed = 11;
  o.freePerMetre = 3;
  const auto a = scansToPoints({knownScan(), knownScan()}, o);
  const auto b = scansToPoints({knownScan(), knownScan()}, o);
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.scan.maxCoeff(), 1);
  o.seed = 12;
  EXPECT_NE(scansToPoints({knownScan(), knownScan()}, o).points, a.points);
}

TEST(ScansToPoints, RejectsNaNAndMismatchedBeams) {
  LaserScan s = knownScan();
  s.ranges[2] = std::nan("");
  try {
    scansToPoints({knownScan(), s});
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("scan 1 beam 2"), std::string::npos) << e.what();
  }
  s = knownScan();
  s.angles.pop_back();
  EXPECT_THROW(scansToPoints({s}), InvalidArgument);
  s = knownScan();
  s.x = std::nan("");
  EXPECT_THROW(scansToPoints({s}), InvalidArgument);
}

TEST(BlockSplit, HoldsOutTheLastBlockOfEveryPeriod) {
  // B = 10, K = 10: scans 90..99, 190..199, ... are held out.
  for (int i = 0; i < 300; ++i) EXPECT_EQ(isHeldOut(i, 10, 10), (i / 10) % 10 == 9) << i;
  EXPECT_TRUE(isHeldOut(2, 1, 3));
  EXPECT_FALSE(isHeldOut(-1, 10, 10));
  EXPECT_THROW(isHeldOut(3, 0, 10), InvalidArgument);

  LabelledPoints<2> all;
  all.resize(200);
  for (int i = 0; i < 200; ++i) {
    all.points.row(i) << i, -i;
    all.labels[i] = i % 2;
    all.scan[i] = i;
  }
  LabelledPoints<2> train, test;
  splitByScanBlocks(all, 10, 10, train, test);
  EXPECT_EQ(test.size(), 20);
  EXPECT_EQ(train.size(), 180);
  for (int i = 0; i < test.size(); ++i) EXPECT_TRUE(isHeldOut(test.scan[i], 10, 10));
  for (int i = 0; i < train.size(); ++i) EXPECT_FALSE(isHeldOut(train.scan[i], 10, 10));
  EXPECT_EQ(test.points(0, 0), 90);
}

TEST(PointSplit, EveryKthInASeededOrderIsDeterministicDisjointAndComplete) {
  LabelledPoints<3> all;
  const int n = 1003;
  all.resize(n);
  for (int i = 0; i < n; ++i) {
    all.points.row(i) << i, 0.5 * i, -i;  // x names the point
    all.labels[i] = (i * 7) % 3 == 0;
    all.scan[i] = -1;
  }
  LabelledPoints<3> train, test, train2, test2, train3, test3;
  splitEveryKth(all, 10, 42, train, test);
  EXPECT_EQ(test.size(), n / 10);
  EXPECT_EQ(train.size() + test.size(), n);
  splitEveryKth(all, 10, 42, train2, test2);
  EXPECT_EQ(test.points, test2.points);
  EXPECT_EQ(train.points, train2.points);
  splitEveryKth(all, 10, 43, train3, test3);
  EXPECT_NE(test.points, test3.points);
  // Disjoint and complete: every point once, with its label; input order kept.
  std::vector<int> seen(n, 0);
  for (const auto* part : {&train, &test})
    for (Eigen::Index i = 0; i < part->size(); ++i) {
      const int id = static_cast<int>(part->points(i, 0));
      ++seen[static_cast<std::size_t>(id)];
      EXPECT_EQ(part->labels[i], all.labels[id]);
      if (i > 0) {
        EXPECT_LT(part->points(i - 1, 0), part->points(i, 0));
      }
    }
  for (int c : seen) EXPECT_EQ(c, 1);
  // Not a stride of the input order: the held-out points are spread over it.
  int firstHalf = 0;
  for (Eigen::Index i = 0; i < test.size(); ++i) firstHalf += test.points(i, 0) < n / 2;
  EXPECT_GT(firstHalf, 30);
  EXPECT_LT(firstHalf, 70);
  EXPECT_THROW(splitEveryKth(all, 0, 1, train, test), InvalidArgument);
  splitEveryKth(all, 1, 1, train, test);
  EXPECT_EQ(test.size(), n);
}

TEST(ObservedMeasure, CountsTheCellsHoldingPoints) {
  PointSet<2> p(5, 2);
  p << 0.05, 0.05, 0.06, 0.01, 0.15, 0.05, -0.05, 0.05, 3.0, 3.0;  // 4 distinct 0.1 m cells
  EXPECT_NEAR(observedMeasure<2>(p, 0.1), 4 * 0.01, 1e-12);
  PointSet<3> q(2, 3);
  q << 0, 0, 0, 1e9, 1e9, 1e9;  // far away still counts
  EXPECT_NEAR(observedMeasure<3>(q, 0.5), 2 * 0.125, 1e-12);
  EXPECT_THROW(observedMeasure<2>(p, 0.0), InvalidArgument);
}

}  // namespace
}  // namespace sfgmp
