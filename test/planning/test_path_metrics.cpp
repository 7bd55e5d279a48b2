/// \file test_path_metrics.cpp
/// \brief Path metrics against brute force and known geometry.

#include "fixtures/worlds.hpp"
#include "sfgmp/path_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace sfgmp {
namespace {

using test::LogisticDisc;

PointSet<2> zigzag() {
  PointSet<2> p(4, 2);
  p << -3, -1, -0.5, 0.3, 1.0, -0.2, 3, 0.4;
  return p;
}

TEST(Densify, KeepsVerticesAndSpacing) {
  const PointSet<2> p = zigzag();
  const PointSet<2> d = densify<2>(p, 0.05);
  for (Eigen::Index i = 0; i + 1 < d.rows(); ++i)
    EXPECT_LE((d.row(i + 1) - d.row(i)).norm(), 0.05 + 1e-12);
  // Every vertex appears exactly.
  for (Eigen::Index v = 0; v < p.rows(); ++v) {
    bool found = false;
    for (Eigen::Index i = 0; i < d.rows() && !found; ++i) found = (d.row(i) == p.row(v));
    EXPECT_TRUE(found) << "vertex " << v;
  }
  EXPECT_NEAR(pathLength<2>(d), pathLength<2>(p), 1e-12);
  EXPECT_THROW(densify<2>(p, 0.0), InvalidArgument);
  EXPECT_THROW(densify<2>(PointSet<2>(0, 2), 0.1), InvalidArgument);
}

TEST(PathLength, MatchesHandComputation) {
  PointSet<2> p(3, 2);
  p << 0, 0, 3, 4, 3, 10;
  EXPECT_DOUBLE_EQ(pathLength<2>(p), 11.0);
}

TEST(EvaluatePath, MaxOccupancyMatchesBruteForce) {
  const LogisticDisc field(Vec<2>(0.2, 0.1), 0.5, 12.0);
  const PointSet<2> p = zigzag();
  const PathMetrics m = evaluatePath<2>(field, p, p.row(0).transpose(), p.row(3).transpose());
  // Brute force at 0.5 mm.
  const PointSet<2> fine = densify<2>(p, 5e-4);
  double best = 0;
  for (Eigen::Index i = 0; i < fine.rows(); ++i)
    best = std::max(best, field.occupancy(Vec<2>(fine.row(i).transpose())));
  // Spacing min(0.02, 0.1 / 2) = 0.02 m; the sampled max is within |grad p| * 0.01 m.
  EXPECT_LE(m.maxOccupancy, best + 1e-12);
  EXPECT_GE(m.maxOccupancy, best - 3.0 * 0.01);
  EXPECT_NEAR(m.length, pathLength<2>(p), 1e-12);
  EXPECT_GE(m.samples, static_cast<long>(std::ceil(m.length / 0.02)));
  EXPECT_EQ(m.success, best < 0.5);
  EXPECT_TRUE(std::isnan(m.minClearance));
}

TEST(EvaluatePath, ClearanceMatchesGeometry) {
  // One straight segment passing 0.8 m from a disc of radius 0.5 centred at the origin.
  const LogisticDisc field(Vec<2>(0, 0), 0.5, 12.0);
  PointSet<2> p(2, 2);
  p << -2, 0.8, 2, 0.8;
  const SignedDistance<2> sd = [](const Vec<2>& x) { return x.norm() - 0.5; };
  const PathMetrics m = evaluatePath<2>(field, p, Vec<2>(-2, 0.8), Vec<2>(2, 0.8), {}, sd);
  EXPECT_NEAR(m.minClearance, 0.3, 1e-3);
  EXPECT_TRUE(m.success);
  // Endpoints not at start / goal -> no success even when collision-free.
  const PathMetrics off = evaluatePath<2>(field, p, Vec<2>(-2, 0.9), Vec<2>(2, 0.8));
  EXPECT_NEAR(off.startError, 0.1, 1e-12);
  EXPECT_FALSE(off.success);
}

TEST(EvaluatePath, RejectsBadInput) {
  const LogisticDisc field(Vec<2>(0, 0), 0.5, 12.0);
  PointSet<2> p(2, 2);
  p << 0, 0, 1, NAN;
  EXPECT_THROW(evaluatePath<2>(field, p, Vec<2>(0, 0), Vec<2>(1, 1)), InvalidArgument);
  EXPECT_THROW(evaluatePath<2>(field, PointSet<2>(1, 2), Vec<2>(0, 0), Vec<2>(1, 1)),
               InvalidArgument);
  PointSet<2> q(2, 2);
  q << 0, 0, 1, 1;
  PathMetricsOptions o;
  o.spacing = -1;
  EXPECT_THROW(evaluatePath<2>(field, q, Vec<2>(0, 0), Vec<2>(1, 1), o), InvalidArgument);
  PointSet<2> huge(2, 2);
  huge << 0, 0, 1e300, 0;
  EXPECT_THROW(evaluatePath<2>(field, huge, Vec<2>(0, 0), Vec<2>(1e300, 0)), InvalidArgument);
}

}  // namespace
}  // namespace sfgmp
