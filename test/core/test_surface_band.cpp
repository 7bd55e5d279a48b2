// The surface band of ScanSamplingOptions: where its free points go (against the density it
// promises), that surfaceBandFor balances the default kernel, and the oracle it exists for: a
// straight wall scanned from a few poses comes out of the fit with its 0.5 contour on the wall.
#include "sfgmp/dataset.hpp"
#include "sfgmp/hilbert_map.hpp"
#include "sfgmp/raycast.hpp"
#include "sfgmp/statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace sfgmp {
namespace {

constexpr double kWallY = 3.0;       // the wall: the segment y = 3, |x| <= kWallHalf
constexpr double kWallHalf = 6.0;
constexpr double kMaxRange = 30.0;

// The sampling with the band of the default features (the band is off by default).
ScanSamplingOptions withBand() {
  const HilbertMapOptions m;
  return ScanSamplingOptions{}.surfaceBandFor(m.gamma, m.cutoff);
}

// A scan from (x, y) facing +y, 181 beams over 180 degrees, of the wall (no return elsewhere).
LaserScan wallScan(double x, double y) {
  LaserScan s;
  s.x = x;
  s.y = y;
  s.theta = M_PI / 2;
  s.maxRange = kMaxRange;
  for (int i = 0; i <= 180; ++i) {
    const double a = (i - 90) * M_PI / 180.0, heading = s.theta + a;
    double r = kMaxRange;
    if (std::sin(heading) > 1e-9) {
      const double t = (kWallY - y) / std::sin(heading);
      if (std::abs(x + t * std::cos(heading)) <= kWallHalf) r = std::min(t, kMaxRange);
    }
    s.angles.push_back(a);
    s.ranges.push_back(r);
  }
  return s;
}

// Free points per beam within the last `depth` metres before the hit of beam `beam` of a scan
// from the origin, averaged over `count` copies of the scan (each draws its own points).
double freePointsNearTheHit(const ScanSamplingOptions& o, int beam, int count,
                            double depth = withBand().surfaceFreeDepth) {
  const LaserScan s = wallScan(0, 0);
  const std::vector<LaserScan> scans(static_cast<size_t>(count), s);
  const LabelledPoints<2> d = scansToPoints(scans, o);
  const double heading = s.theta + s.angles[static_cast<size_t>(beam)];
  const Vec<2> u(std::cos(heading), std::sin(heading));
  const double range = s.ranges[static_cast<size_t>(beam)];
  long near = 0;
  for (Eigen::Index i = 0; i < d.size(); ++i) {
    if (d.labels[i] != 0) continue;
    const Vec<2> p = d.points.row(i).transpose();
    if (std::abs(p.x() * u.y() - p.y() * u.x()) > 1e-9 || p.dot(u) < 0) continue;  // other beam
    EXPECT_LE(p.dot(u), range + 1e-12);
    near += p.dot(u) >= range - depth;
  }
  return static_cast<double>(near) / count;
}

TEST(SurfaceBand, OneFreePointPerSpacingOfDepthAcrossTheSurface) {
  ScanSamplingOptions o = withBand();
  o.freePerMetre = 0;  // one uniform free point per beam, on (0, d)
  const double depth = o.surfaceFreeDepth, spacing = o.surfaceFreeSpacing;
  // Beam 90 meets the wall head on (sin a = 1, range 3 m); beam 30 at 30 degrees to it
  // (sin a = 0.5, range 6 m). Expected: depth sin(a) / spacing band points, plus the uniform
  // point's chance depth / d of falling in the band.
  const int n = 4000;
  EXPECT_NEAR(freePointsNearTheHit(o, 90, n), depth / spacing + depth / 3.0, 0.05);
  EXPECT_NEAR(freePointsNearTheHit(o, 30, n), 0.5 * depth / spacing + depth / 6.0, 0.05);
  // Spaced along the beam instead: the same count at any incidence.
  o.surfaceFreeIncidence = false;
  EXPECT_NEAR(freePointsNearTheHit(o, 30, n), depth / spacing + depth / 6.0, 0.05);
  // Without the band: the reference sampling, the uniform point only.
  EXPECT_NEAR(freePointsNearTheHit(ScanSamplingOptions::reference(), 90, n),
              depth / 3.0 * std::max(1.0, std::floor(3.0 * 0.5)), 0.05);
}

TEST(SurfaceBand, FreePointsKeepTheFreeMarginAndTheBandStopsAtTheSensor) {
  ScanSamplingOptions o = withBand();
  o.freeMargin = 0.05;
  o.surfaceFreeDepth = 5.0;  // longer than the 3 m beam: the band is cut at the sensor
  LaserScan s = wallScan(0, 0);
  const LabelledPoints<2> d = scansToPoints({s}, o);
  for (Eigen::Index i = 0; i < d.size(); ++i) {
    if (d.labels[i] != 0) continue;
    const Vec<2> p = d.points.row(i).transpose();
    // Every free point lies on its beam at least the margin before the hit (the beam through
    // p meets the wall at range 3 |p| / p.y), and in front of the sensor.
    ASSERT_GT(p.y(), 0) << i;
    EXPECT_LE(p.norm(), kWallY * p.norm() / p.y() - 0.05 + 1e-9) << i;
  }
}

TEST(SurfaceBand, TheBandForTheDefaultKernelBalancesItAndIsOffByDefault) {
  const HilbertMapOptions m;
  const ScanSamplingOptions o;
  const ScanSamplingOptions b = o.surfaceBandFor(m.gamma, m.cutoff);
  EXPECT_NEAR(b.surfaceFreeSpacing, 0.5 * std::sqrt(M_PI / 60.0), 1e-12);
  EXPECT_NEAR(b.surfaceFreeDepth, std::sqrt(std::log(1000.0) / 60.0), 1e-12);
  EXPECT_NEAR(o.surfaceFreeSpacing, b.surfaceFreeSpacing, 1e-4);  // the documented 0.1144 m
  EXPECT_NEAR(b.surfaceFreeDepth, 0.3393, 1e-4);                    // and 0.3393 m
  EXPECT_EQ(o.surfaceFreeDepth, 0.0);  // off by default: the reference pipeline's sampling
  EXPECT_EQ(ScanSamplingOptions::reference().surfaceFreeDepth, 0.0);
  try {
    o.surfaceBandFor(-1, 1e-3);
    ADD_FAILURE() << "no throw";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("gamma"), std::string::npos) << e.what();
  }
  try {
    o.surfaceBandFor(60, 1.5);
    ADD_FAILURE() << "no throw";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("cutoff"), std::string::npos) << e.what();
  }
}

// Where the fitted map's 0.5 contour crosses x = const, for x in [-2, 2]: signed distances (m)
// from the wall (negative: in front of it, towards the sensors).
std::vector<double> contourOffsets(const ScanSamplingOptions& sampling) {
  std::vector<LaserScan> scans;
  for (double x : {-2.0, -1.0, 0.0, 1.0, 2.0})
    for (double y : {0.5, 1.2, 2.0}) scans.push_back(wallScan(x, y));
  const HilbertMap<2> map = HilbertMap<2>::fit(scansToPoints(scans, sampling), HilbertMapOptions{});
  std::vector<double> offsets;
  for (int k = 0; k <= 40; ++k) {
    const RayHit h = castRay(map, Vec<2>(-2.0 + 0.1 * k, 1.0), Vec<2>(0, 1));
    offsets.push_back(h.hit ? 1.0 + h.range - kWallY : 1e9);
  }
  return offsets;
}

TEST(SurfaceBand, AFittedWallHasItsContourOnTheWall) {
  const std::vector<double> band = contourOffsets(withBand());
  for (double e : band) EXPECT_LE(std::abs(e), 0.04) << "contour off the wall by " << e << " m";
  EXPECT_LE(std::abs(median(band)), 0.02);
  // The reference sampling, same scans: the bias the band removes, the wall in front of itself.
  const std::vector<double> reference = contourOffsets(ScanSamplingOptions::reference());
  EXPECT_LT(median(reference), -0.05);
}

}  // namespace
}  // namespace sfgmp
