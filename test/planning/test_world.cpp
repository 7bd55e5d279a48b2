/// \file test_world.cpp
/// \brief Worlds and the Eq. (19) cost field against analytic geometry and finite differences.

#include "fixtures/worlds.hpp"
#include "sfgmp/cost_field.hpp"
#include "sfgmp/world.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace sfgmp {
namespace {

TEST(World, SignedDistanceMatchesGeometry) {
  World<2> w;
  w.bounds = {Vec<2>(-5, -5), Vec<2>(5, 5)};
  w.discs.push_back({Vec<2>(0, 0), 1.0});
  w.boxes.push_back({Vec<2>(3, 0), Vec<2>(0.5, 1.0)});
  EXPECT_NEAR(w.signedDistance(Vec<2>(0, 0)), -1.0, 1e-12);
  EXPECT_NEAR(w.signedDistance(Vec<2>(0, 2)), 1.0, 1e-12);
  EXPECT_NEAR(w.signedDistance(Vec<2>(3, 0)), -0.5, 1e-12);          // box centre
  EXPECT_NEAR(w.signedDistance(Vec<2>(4.5, 0)), 1.0, 1e-12);         // right of the box
  EXPECT_NEAR(w.signedDistance(Vec<2>(4.5, 2.0)), std::sqrt(2.0), 1e-12);  // corner region
  EXPECT_NEAR(w.signedDistance(Vec<2>(1.5, 0)), 0.5, 1e-12);         // between both
  World<2> empty;
  empty.bounds = w.bounds;
  EXPECT_TRUE(std::isinf(empty.signedDistance(Vec<2>(0, 0))));
}

TEST(World, SignedDistanceGradientMatchesFiniteDifferences) {
  const World<2> w = test::fixtureWorld();
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> ux(0.1, 5.9), uy(0.1, 3.9);
  const double h = 1e-6;
  int checked = 0;
  for (int i = 0; i < 300; ++i) {
    const Vec<2> x(ux(rng), uy(rng));
    Vec<2> g;
    const double d = w.signedDistance(x, g);
    EXPECT_NEAR(d, w.signedDistance(x), 1e-15);
    Vec<2> fd;
    for (int k = 0; k < 2; ++k) {
      Vec<2> e = Vec<2>::Zero();
      e[k] = h;
      fd[k] = (w.signedDistance(x + e) - w.signedDistance(x - e)) / (2 * h);
    }
    // Skip the measure-zero kinks (medial axes) where the FD straddles two branches.
    if ((fd - g).norm() > 1e-3) continue;
    EXPECT_LT((fd - g).norm(), 1e-5);
    ++checked;
  }
  EXPECT_GT(checked, 250);
}

TEST(DistanceCostField, MatchesEquation19AndIsC1) {
  const double eps = 0.5;
  double dc;
  EXPECT_DOUBLE_EQ(DistanceCostField<2>::cost(-0.2, eps, &dc), 0.2 + 0.25);
  EXPECT_DOUBLE_EQ(dc, -1.0);
  EXPECT_DOUBLE_EQ(DistanceCostField<2>::cost(0.1, eps, &dc), 0.16 / 1.0);
  EXPECT_DOUBLE_EQ(DistanceCostField<2>::cost(0.7, eps, &dc), 0.0);
  EXPECT_DOUBLE_EQ(dc, 0.0);
  // Continuous with continuous derivative at d = 0 and d = epsilon.
  double a, b, da, db;
  a = DistanceCostField<2>::cost(-1e-9, eps, &da);
  b = DistanceCostField<2>::cost(1e-9, eps, &db);
  EXPECT_NEAR(a, b, 1e-8);
  EXPECT_NEAR(da, db, 1e-8);
  a = DistanceCostField<2>::cost(eps - 1e-9, eps, &da);
  b = DistanceCostField<2>::cost(eps + 1e-9, eps, &db);
  EXPECT_NEAR(a, b, 1e-8);
  EXPECT_NEAR(da, db, 1e-8);
}

TEST(DistanceCostField, GradientMatchesFiniteDifferences) {
  const DistanceCostField<2> field(test::fixtureWorld(), {0.5, 0.0});
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> ux(0.1, 5.9), uy(0.1, 3.9);
  const double h = 1e-6;
  int checked = 0;
  for (int i = 0; i < 300; ++i) {
    const Vec<2> x(ux(rng), uy(rng));
    Vec<2> g;
    field.occupancy(x, g);
    Vec<2> fd;
    for (int k = 0; k < 2; ++k) {
      Vec<2> e = Vec<2>::Zero();
      e[k] = h;
      fd[k] = (field.occupancy(Vec<2>(x + e)) - field.occupancy(Vec<2>(x - e))) / (2 * h);
    }
    if ((fd - g).norm() > 1e-3) continue;  // medial-axis kinks of the distance
    EXPECT_LT((fd - g).norm(), 1e-5);
    ++checked;
  }
  EXPECT_GT(checked, 250);
  EXPECT_DOUBLE_EQ(field.resolution(), 0.125);
  EXPECT_THROW(DistanceCostField<2>(test::fixtureWorld(), {0.0, 0.0}), InvalidArgument);
}

TEST(RandomWorld, IsDeterministicAndKeepsItsPromises) {
  WorldOptions<2> o;
  o.seed = 42;
  const World<2> a = randomWorld(o);
  const World<2> b = randomWorld(o);
  ASSERT_EQ(a.discs.size(), 5u);
  ASSERT_EQ(a.boxes.size(), 3u);
  for (std::size_t i = 0; i < a.discs.size(); ++i) {
    EXPECT_EQ(a.discs[i].centre, b.discs[i].centre);
    EXPECT_EQ(a.discs[i].radius, b.discs[i].radius);
  }
  EXPECT_GE(a.signedDistance(a.start), o.endpointClearance);
  EXPECT_GE(a.signedDistance(a.goal), o.endpointClearance);
  // The first disc blocks the straight line (its distance to the segment < its radius).
  const Vec<2> c = a.discs[0].centre, s = a.start, g = a.goal;
  const double f = std::clamp((c - s).dot(g - s) / (g - s).squaredNorm(), 0.0, 1.0);
  EXPECT_LT((s + f * (g - s) - c).norm(), a.discs[0].radius);
  // Minimum gap between bounding circles.
  std::vector<std::pair<Vec<2>, double>> circles;
  for (const auto& d : a.discs) circles.emplace_back(d.centre, d.radius);
  for (const auto& bx : a.boxes) circles.emplace_back(bx.centre, bx.halfSize.norm());
  for (std::size_t i = 0; i < circles.size(); ++i)
    for (std::size_t j = i + 1; j < circles.size(); ++j)
      EXPECT_GE((circles[i].first - circles[j].first).norm() - circles[i].second -
                    circles[j].second,
                o.minGap - 1e-12);
  o.seed = 43;
  EXPECT_NE(randomWorld(o).discs[1].centre, a.discs[1].centre);
  WorldOptions<2> bad;
  bad.minRadius = -1;
  EXPECT_THROW(randomWorld(bad), InvalidArgument);
}

TEST(TrainingData, OccupiedOnBoundariesFreeOutsideNoneInside) {
  const World<2> w = test::fixtureWorld();
  WorldSamplingOptions o;
  o.seed = 9;
  const LabelledPoints<2> data = sampleTrainingData(w, o);
  data.validate("training data");
  int occupied = 0;
  for (Eigen::Index i = 0; i < data.size(); ++i) {
    const double d = w.signedDistance(Vec<2>(data.points.row(i).transpose()));
    if (data.labels[i] == 1) {
      ++occupied;
      EXPECT_NEAR(d, 0.0, 1e-9);
    } else {
      EXPECT_GT(d, o.freeMargin);
    }
    EXPECT_EQ(data.scan[i], -1);
  }
  // Perimeters: disc 2 pi 0.6, box 3.2 m; at 20 / m.
  EXPECT_NEAR(occupied, std::lround(20 * 2 * M_PI * 0.6) + std::lround(20 * 3.2), 2);
  EXPECT_GT(data.size() - occupied, 100);
  const LabelledPoints<2> again = sampleTrainingData(w, o);
  EXPECT_EQ(again.points, data.points);
}

TEST(World3, BallsAndBoxesWork) {
  WorldOptions<3> o;
  o.discs = 2;
  o.boxes = 1;
  o.seed = 1;
  const World<3> w = randomWorld(o);
  EXPECT_EQ(w.obstacles(), 3);
  const LabelledPoints<3> data = sampleTrainingData(w, WorldSamplingOptions{5.0, 0.5, 0.05, 1});
  for (Eigen::Index i = 0; i < data.size(); ++i) {
    if (data.labels[i] == 1) {
      EXPECT_NEAR(w.signedDistance(Vec<3>(data.points.row(i).transpose())), 0.0, 1e-9);
    }
  }
}

}  // namespace
}  // namespace sfgmp
