/// \file test_occupied_boundary.cpp
/// \brief occupiedBoundary against fields whose level sets are known: the logistic room (the
/// boundary p = t lies at distance s_t = w - logit(t) / k from every surface) and fields with
/// no occupied region facing known free space.

#include "logistic_room.hpp"
#include "sfgmp/memory_budget.hpp"
#include "sfgmp/occupied_boundary.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using sfgmp::Vec;

// p = 0.5 + a exp(-|x - c|^2 / r^2): a blob of one sign on unknown space (0.5).
class Blob final : public sfgmp::OccupancyField<2> {
 public:
  explicit Blob(double a) : a_(a) {}
  double occupancy(const Vec<2>& x) const override { return 0.5 + a_ * std::exp(-x.squaredNorm()); }
  double occupancy(const Vec<2>& x, Vec<2>& g) const override {
    const double e = std::exp(-x.squaredNorm());
    g = -2 * a_ * e * x;
    return 0.5 + a_ * e;
  }
  sfgmp::Box<2> bounds() const override {
    sfgmp::Box<2> b;
    b.lo = Vec<2>(-3, -3);
    b.hi = Vec<2>(3, 3);
    return b;
  }
  double resolution() const override { return 0.1; }

 private:
  double a_;
};

}  // namespace

TEST(OccupiedBoundary, PointsLieOnTheLevelSetAtTheKnownDistanceFromEverySurface) {
  const sfgmp::test::LogisticRoom room;
  sfgmp::BoundaryOptions o;
  o.step = 0.05;
  const sfgmp::PointSet<2> points = sfgmp::occupiedBoundary(room, o);
  const double sOcc = room.w - std::log(o.occupiedThreshold / (1 - o.occupiedThreshold)) / room.k;
  ASSERT_GT(sOcc, 0);
  int walls[4] = {0, 0, 0, 0}, box = 0;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const Vec<2> x = points.row(i).transpose();
    EXPECT_NEAR(room.occupancy(x), o.occupiedThreshold, 1e-3) << x.transpose();
    Vec<2> g;
    EXPECT_NEAR(room.distance(x, g), sOcc, 2e-3) << x.transpose();
    walls[0] += x.x() > 3.5;
    walls[1] += x.x() < -3.5;
    walls[2] += x.y() > 3.5;
    walls[3] += x.y() < -3.5;
    box += std::abs(x.x() - 1.0) < 0.8 && std::abs(x.y() + 0.4) < 0.9;
  }
  // Every surface is covered at about one point per lattice step crossing it.
  const double perimeter = 8 * (room.half - sOcc);
  EXPECT_GT(points.rows(), 0.9 * perimeter / o.step);
  for (const int n : walls) EXPECT_GT(n, 0.9 * 2 * (room.half - sOcc) / o.step);
  EXPECT_GT(box, 0.9 * 2 * (1.0 + 1.2) / o.step);
  // Deterministic.
  EXPECT_EQ(sfgmp::occupiedBoundary(room, o), points);
}

TEST(OccupiedBoundary, NothingWhereNoOccupiedRegionFacesKnownFreeSpace) {
  // An occupied blob on unknown space (p -> 0.5 from above) and a free one: no boundary.
  EXPECT_EQ(sfgmp::occupiedBoundary(Blob(0.45)).rows(), 0);
  EXPECT_EQ(sfgmp::occupiedBoundary(Blob(-0.45)).rows(), 0);
  // Even with freeThreshold at the occupied threshold, the occupied blob's edge next to unknown
  // space gives none: p never drops below 0.5.
  sfgmp::BoundaryOptions o;
  o.occupiedThreshold = 0.5;
  o.freeThreshold = 0.5;
  EXPECT_EQ(sfgmp::occupiedBoundary(Blob(0.45), o).rows(), 0);
}

TEST(OccupiedBoundary, BadOptionsAndHugeLatticesAreRefused) {
  const sfgmp::test::LogisticRoom room;
  sfgmp::BoundaryOptions o;
  o.freeThreshold = 0.95;
  EXPECT_THROW(sfgmp::occupiedBoundary(room, o), sfgmp::InvalidArgument);
  o = {};
  o.step = -1;
  EXPECT_THROW(sfgmp::occupiedBoundary(room, o), sfgmp::InvalidArgument);
  o = {};
  o.step = 1e-9;
  sfgmp::ScopedMemoryBudget budget(1 << 20);
  EXPECT_THROW(sfgmp::occupiedBoundary(room, o), sfgmp::ResourceLimit);
}
