/// \file test_grid_baseline.cpp
/// \brief MRPT's occupancy grid fed sfgmp scans: occupied at walls, free in observed space,
/// 0.5 where nothing was seen; MRPT's beam layout and no-return handling as documented.

#include "fixtures/worlds.hpp"
#include "sfgmp/mrpt/grid_baseline.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using sfgmp::PointSet;
using sfgmp::Vec;
using sfgmp::mrpt::GridBaselineOptions;
using sfgmp::mrpt::OccupancyGridBaseline;
using sfgmp::test::kPi;

namespace {

sfgmp::Box<2> bounds(double h) {
  sfgmp::Box<2> b;
  b.lo = Vec<2>(-h, -h);
  b.hi = Vec<2>(h, h);
  return b;
}

double p(const OccupancyGridBaseline& g, double x, double y) {
  PointSet<2> q(1, 2);
  q << x, y;
  return g.probabilities(q)[0];
}

// p of the cell holding the end of a beam: the surface point lies on a cell edge, so take the
// larger of the cells 1 mm before and after it.
double hitCell(const OccupancyGridBaseline& g, double x, double y, double a, double r) {
  return std::max(p(g, x + (r - 1e-3) * std::cos(a), y + (r - 1e-3) * std::sin(a)),
                  p(g, x + (r + 1e-3) * std::cos(a), y + (r + 1e-3) * std::sin(a)));
}

// Fractions of the probe's hit points with p > 0.5, and of points half way along its beams
// (well inside observed free space) with p < 0.5.
void hitAndFreeFractions(const OccupancyGridBaseline& g, const sfgmp::LaserScan& probe,
                         double& hits, double& free) {
  int h = 0, f = 0, n = 0;
  for (size_t i = 0; i < probe.ranges.size(); ++i) {
    const double a = probe.theta + probe.angles[i], r = probe.ranges[i];
    if (r >= probe.maxRange) continue;
    ++n;
    if (hitCell(g, probe.x, probe.y, a, r) > 0.5) ++h;
    if (p(g, probe.x + 0.5 * r * std::cos(a), probe.y + 0.5 * r * std::sin(a)) < 0.5) ++f;
  }
  hits = static_cast<double>(h) / n;
  free = static_cast<double>(f) / n;
}

}  // namespace

TEST(OccupancyGridBaseline, OccupiedAtWallsFreeInObservedSpaceHalfElsewhere) {
  sfgmp::test::Room room;
  sfgmp::Box<2> box;
  box.lo = Vec<2>(1, -1);
  box.hi = Vec<2>(2, 1);
  room.box = box;
  // Dense scans (0.25 degree) so that every wall cell near the probe's rays is hit.
  std::vector<sfgmp::LaserScan> scans;
  for (const auto& pose : std::vector<Vec<2>>{{-2, 0}, {-3, 2}, {-3, -2}, {0, 3}, {0, -3}})
    scans.push_back(sfgmp::test::scanRoom(room, pose.x(), pose.y(), 0.2, 1440, -kPi,
                                          kPi - kPi / 720));
  GridBaselineOptions o;
  o.resolution = 0.05;
  OccupancyGridBaseline grid(bounds(6), o);
  const double seconds = grid.insert(scans);
  EXPECT_GE(seconds, 0.0);
  EXPECT_EQ(grid.insertedScans(), 5);
  EXPECT_DOUBLE_EQ(grid.insertionSeconds(), seconds);

  const auto probe = sfgmp::test::scanRoom(room, -2.5, 0.5, 0, 120, -kPi, kPi - 2 * kPi / 120);
  double hits = 0, free = 0;
  hitAndFreeFractions(grid, probe, hits, free);
  EXPECT_GE(hits, 0.9) << hits;
  EXPECT_GE(free, 0.98) << free;
  // Outside the room nothing was observed; outside the grid neither.
  EXPECT_DOUBLE_EQ(p(grid, 5.6, 5.6), 0.5);
  EXPECT_DOUBLE_EQ(p(grid, 100, 100), 0.5);
  // The obstacle's interior is never seen.
  EXPECT_DOUBLE_EQ(p(grid, 1.5, 0.0), 0.5);

  EXPECT_GT(grid.lookupsPerSecond(PointSet<2>::Random(1000, 2) * 5, 1, 1), 0.0);
  EXPECT_GT(grid.lookupsPerSecond(PointSet<2>::Random(1000, 2) * 5, 2, 1), 0.0);
  Eigen::VectorXd wrong(3);
  EXPECT_THROW(grid.probabilities(PointSet<2>::Zero(4, 2), wrong), sfgmp::InvalidArgument);
}

TEST(OccupancyGridBaseline, ExactBeamAnglesPutIntelLikeHitsOnTheWall) {
  // 180 beams, 1 degree apart, -90 .. +89 degrees, facing a wall at x = 4: MRPT's own beam
  // layout (aperture / N) would miss the wall cells at the ends of the fan.
  sfgmp::test::Room room;
  room.half = 4;
  const auto scan = sfgmp::test::scanRoom(room, 0, 0, 0, 180, -kPi / 2, kPi / 2 - kPi / 180);
  auto wallHits = [&](bool exact) {
    GridBaselineOptions o;
    o.exactBeamAngles = exact;
    OccupancyGridBaseline grid(bounds(6), o);
    grid.insert({scan});
    int hits = 0, n = 0;
    for (size_t i = 0; i < scan.ranges.size(); ++i) {
      const double a = scan.angles[i], r = scan.ranges[i];
      if (std::abs(a) > 1.3) continue;  // the wall x = 4 only
      ++n;
      if (hitCell(grid, 0, 0, a, r) > 0.5) ++hits;
    }
    return static_cast<double>(hits) / n;
  };
  const double exact = wallHits(true), raw = wallHits(false);
  EXPECT_GE(exact, 0.95);
  EXPECT_LT(raw, exact - 0.1) << raw;  // documents MRPT's layout
}

TEST(OccupancyGridBaseline, NoReturnBeamsClearHalfTheLastValidRangeAndMarkNothing) {
  // Beams within 60 degrees of +x see a wall at x = 4; the others return nothing.
  sfgmp::LaserScan s;
  s.maxRange = 80;
  for (int i = 0; i < 180; ++i) {
    const double a = (i - 90) * kPi / 180;
    s.angles.push_back(a);
    s.ranges.push_back(std::abs(a) < kPi / 3 ? 4.0 / std::cos(a) : 80.0);
  }
  GridBaselineOptions o;
  o.rangeLimit = 20;
  OccupancyGridBaseline grid(bounds(25), o);
  grid.insert({s});
  auto along = [&](double deg, double r) {
    const double a = deg * kPi / 180;
    return p(grid, r * std::cos(a), r * std::sin(a));
  };
  // Smallest p along the beam over [r0, r1] (the rasterised ray may miss single probes).
  auto minAlong = [&](double deg, double r0, double r1) {
    double m = 1;
    for (double r = r0; r <= r1; r += 0.02) m = std::min(m, along(deg, r));
    return m;
  };
  auto maxDeviation = [&](double deg, double r0, double r1) {
    double m = 0;
    for (double r = r0; r <= r1; r += 0.02) m = std::max(m, std::abs(along(deg, r) - 0.5));
    return m;
  };
  // After the valid beams (last valid range 4 / cos 59 deg = 7.77 m): free to 3.9 m.
  EXPECT_LT(minAlong(75, 3.5, 3.85), 0.5);
  EXPECT_EQ(maxDeviation(75, 4.1, 20), 0.0);
  // Before any valid beam: free to rangeLimit / 2 = 10 m.
  EXPECT_LT(minAlong(-75, 9.0, 9.9), 0.5);
  EXPECT_EQ(maxDeviation(-75, 10.3, 20), 0.0);
  // Never occupied.
  for (double r = 0.5; r < 20; r += 0.5) {
    EXPECT_LE(along(75, r), 0.5) << r;
    EXPECT_LE(along(-75, r), 0.5) << r;
  }
}

TEST(OccupancyGridBaseline, RejectsBadOptions) {
  GridBaselineOptions o;
  o.resolution = 0;
  EXPECT_THROW(OccupancyGridBaseline(bounds(1), o), sfgmp::InvalidArgument);
  o = {};
  o.updateCertainty = 0.4;
  EXPECT_THROW(OccupancyGridBaseline(bounds(1), o), sfgmp::InvalidArgument);
  sfgmp::Box<2> empty;
  EXPECT_THROW(OccupancyGridBaseline(empty, {}), sfgmp::InvalidArgument);
}
