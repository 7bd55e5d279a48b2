/// \file test_raycast.cpp
/// \brief castRay against known geometry: on the distance-based cost field of a world of discs
/// and walls the threshold epsilon / 2 is crossed exactly on the obstacles' boundaries, so the
/// range must equal the analytic ray-obstacle distance; on a fitted Hilbert map it must equal
/// the first crossing found by brute-force sampling.

#include "fixtures/worlds.hpp"
#include "sfgmp/cost_field.hpp"
#include "sfgmp/raycast.hpp"
#include "sfgmp/world.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

using sfgmp::Vec;

namespace {

using sfgmp::test::exactRange;
using sfgmp::test::kInf;

// Discs, thick boxes and two thin walls (5 cm) in a 10 m x 8 m room.
sfgmp::World<2> discsAndWalls() {
  sfgmp::World<2> w;
  w.bounds = {Vec<2>(0, 0), Vec<2>(10, 8)};
  w.discs.push_back({Vec<2>(3, 2), 0.7});
  w.discs.push_back({Vec<2>(7, 5.5), 1.1});
  w.discs.push_back({Vec<2>(2, 6), 0.4});
  w.boxes.push_back({Vec<2>(6, 1.5), Vec<2>(0.8, 0.5)});
  w.boxes.push_back({Vec<2>(9, 4), Vec<2>(0.025, 2.5)});   // thin wall
  w.boxes.push_back({Vec<2>(4.5, 7.5), Vec<2>(3.0, 0.025)});  // thin wall
  return w;
}

}  // namespace

TEST(CastRay, MatchesTheExactDistanceToDiscsAndWalls) {
  const sfgmp::World<2> world = discsAndWalls();
  sfgmp::CostFieldOptions co;
  co.epsilon = 0.5;
  co.resolution = 0.05;  // no coarser than the thin walls
  const sfgmp::DistanceCostField<2> field(world, co);
  sfgmp::RayCastOptions o;
  o.threshold = 0.5 * co.epsilon;  // c = epsilon / 2 exactly where d = 0 (Eq. (19))
  o.maxRange = 15.0;
  o.tolerance = 1e-6;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(0.2, 9.8), uy(0.2, 7.8), ua(-M_PI, M_PI);
  int hits = 0, misses = 0;
  for (int i = 0; i < 400; ++i) {
    const Vec<2> origin(ux(rng), uy(rng));
    if (world.signedDistance(origin) < 0.05) continue;  // rays start in free space
    const double a = ua(rng);
    const Vec<2> u(std::cos(a), std::sin(a));
    double chord = 0;
    const double exact = exactRange(world, origin, u, &chord);
    // A ray that only clips an obstacle over less than the resolution may step over it (the
    // documented limit); such rays are not asked about.
    if (exact < kInf && chord < co.resolution) continue;
    const sfgmp::RayHit h = sfgmp::castRay<2>(field, origin, 3.0 * u, o);  // any length
    // Leaving the bounds first: no hit, the range is the exit distance.
    double exit = kInf;
    for (int k = 0; k < 2; ++k) {
      if (u[k] > 0) exit = std::min(exit, (world.bounds.hi[k] - origin[k]) / u[k]);
      if (u[k] < 0) exit = std::min(exit, (world.bounds.lo[k] - origin[k]) / u[k]);
    }
    if (exact < exit) {
      ASSERT_TRUE(h.hit) << "ray " << i << " from " << origin.transpose() << " exact " << exact;
      // The bisection keeps p(a) < threshold <= p(b) and returns b: never short of the wall.
      EXPECT_GE(h.range, exact - 1e-9) << "ray " << i;
      EXPECT_LE(h.range, exact + o.tolerance + 1e-9) << "ray " << i;
      ++hits;
    } else {
      EXPECT_FALSE(h.hit) << "ray " << i;
      EXPECT_NEAR(h.range, exit, 1e-9) << "ray " << i;
      ++misses;
    }
  }
  EXPECT_GT(hits, 150);
  EXPECT_GT(misses, 10);
}

TEST(CastRay, ThinWallsAreNotSteppedOver) {
  const sfgmp::World<2> world = discsAndWalls();
  sfgmp::CostFieldOptions co;
  co.resolution = 0.05;
  const sfgmp::DistanceCostField<2> field(world, co);
  sfgmp::RayCastOptions o;
  o.threshold = 0.5 * co.epsilon;
  o.step = 1.0;  // asked for more than resolution(): clamped to it
  // Perpendicular and oblique rays at the 5 cm wall x in [8.975, 9.025].
  for (double a : {0.0, 0.3, -0.6, 1.0}) {
    const Vec<2> origin(8.0, 4.0);
    const Vec<2> u(std::cos(a), std::sin(a));
    const sfgmp::RayHit h = sfgmp::castRay<2>(field, origin, u, o);
    ASSERT_TRUE(h.hit) << a;
    EXPECT_NEAR(h.range, 0.975 / std::cos(a), 1e-3) << a;
  }
}

TEST(CastRay, RangeLimitStartInsideAndBadInput) {
  const sfgmp::World<2> world = discsAndWalls();
  const sfgmp::DistanceCostField<2> field(world);
  sfgmp::RayCastOptions o;
  o.threshold = 0.25;
  o.maxRange = 0.5;
  // The disc at (3, 2), r 0.7, is 1.3 m away along +x from (1, 2): out of range.
  sfgmp::RayHit h = sfgmp::castRay<2>(field, Vec<2>(1, 2), Vec<2>(1, 0), o);
  EXPECT_FALSE(h.hit);
  EXPECT_DOUBLE_EQ(h.range, 0.5);
  o.maxRange = 2.0;
  h = sfgmp::castRay<2>(field, Vec<2>(1, 2), Vec<2>(1, 0), o);
  EXPECT_TRUE(h.hit);
  EXPECT_NEAR(h.range, 1.3, 1e-3);
  // Starting inside an obstacle: a hit at 0.
  h = sfgmp::castRay<2>(field, Vec<2>(3, 2), Vec<2>(0, 1), o);
  EXPECT_TRUE(h.hit);
  EXPECT_EQ(h.range, 0.0);
  EXPECT_THROW(sfgmp::castRay<2>(field, Vec<2>(1, 2), Vec<2>(0, 0), o), sfgmp::InvalidArgument);
  EXPECT_THROW(sfgmp::castRay<2>(field, Vec<2>(NAN, 2), Vec<2>(1, 0), o), sfgmp::InvalidArgument);
  o.maxRange = -1;
  EXPECT_THROW(sfgmp::castRay<2>(field, Vec<2>(1, 2), Vec<2>(1, 0), o), sfgmp::InvalidArgument);
}

TEST(CastRay, FirstCrossingOnAHilbertMapMatchesBruteForce) {
  const auto& map = sfgmp::test::fixtureMap();
  const sfgmp::World<2> world = sfgmp::test::fixtureWorld();
  sfgmp::RayCastOptions o;
  o.maxRange = 8.0;
  o.tolerance = 1e-5;
  const int n = 72;
  sfgmp::PointSet<2> dirs(n, 2);
  for (int i = 0; i < n; ++i) dirs.row(i) << std::cos(2 * M_PI * i / n), std::sin(2 * M_PI * i / n);
  std::vector<sfgmp::RayHit> hits;
  const Vec<2> origin = world.start;
  sfgmp::castRays<2>(map, origin, dirs, o, hits);
  ASSERT_EQ(hits.size(), static_cast<std::size_t>(n));
  // Brute force at 1 mm: r0, the first sample with p >= threshold, and r1, the first with
  // p >= threshold + margin. A crossing that rises less than the margin above the threshold
  // over less than a step is the sampling limit and may be missed; any clearer one may not.
  const double margin = 0.02;
  int hitCount = 0, clear = 0;
  for (int i = 0; i < n; ++i) {
    const Vec<2> u = dirs.row(i).transpose();
    double r0 = kInf, r1 = kInf;
    for (double r = 0; r <= o.maxRange; r += 1e-3) {
      const double p = map.occupancy(Vec<2>(origin + r * u));
      if (!map.bounds().contains(Vec<2>(origin + r * u))) break;
      if (p >= o.threshold && r0 == kInf) r0 = r;
      if (p >= o.threshold + margin) {
        r1 = r;
        break;
      }
    }
    if (r1 < kInf) {
      ++clear;
      ASSERT_TRUE(hits[i].hit) << "ray " << i << " crosses at " << r1;
      EXPECT_LE(hits[i].range, r1 + o.tolerance) << "ray " << i;
    }
    if (hits[i].hit) {
      ++hitCount;
      EXPECT_GE(hits[i].range, r0 - 1e-3 - o.tolerance) << "ray " << i;  // never early
      EXPECT_NEAR(map.occupancy(Vec<2>(origin + hits[i].range * u)), o.threshold, 1e-2);
    }
    // Same answer as castRay one ray at a time.
    const sfgmp::RayHit single = sfgmp::castRay<2>(map, origin, u, o);
    EXPECT_EQ(single.hit, hits[i].hit);
    EXPECT_EQ(single.range, hits[i].range);
  }
  EXPECT_GE(hitCount, clear);
  EXPECT_GT(clear, 5);  // rays towards the disc and the box
}
