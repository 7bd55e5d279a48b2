#pragma once
/// \file fixtures.hpp
/// \brief Shared fixture worlds and fields of the planning tests.

#include "sfgmp/cost_field.hpp"
#include "sfgmp/hilbert_map.hpp"
#include "sfgmp/occupancy_field.hpp"
#include "sfgmp/world.hpp"

#include <memory>

namespace sfgmp::testing {

/// A 6 m x 4 m world with one disc slightly off the start-goal line and one box beside it.
inline World<2> fixtureWorld() {
  World<2> w;
  w.bounds = {Vec<2>(0, 0), Vec<2>(6, 4)};
  w.discs.push_back({Vec<2>(3.0, 2.25), 0.6});
  w.boxes.push_back({Vec<2>(4.8, 0.8), Vec<2>(0.4, 0.4)});
  w.start = Vec<2>(0.7, 2.0);
  w.goal = Vec<2>(5.3, 2.0);
  return w;
}

/// A 6 m x 4 m x 4 m world with one ball slightly off the start-goal line, and its
/// the 3D planners are tested on its distance-based cost field (Eq. (19)).
inline World<3> fixtureWorld3() {
  World<3> w;
  w.bounds = {Vec<3>(0, 0, 0), Vec<3>(6, 4, 4)};
  w.discs.push_back({Vec<3>(3.0, 2.2, 2.1), 0.7});
  w.start = Vec<3>(0.7, 2, 2);
  w.goal = Vec<3>(5.3, 2, 2);
  return w;
}

/// A Hilbert map of a world (sparse features, as in the simulation study).
inline HilbertMap<2> fitWorldMap(const World<2>& world) {
  WorldSamplingOptions s;
  s.seed = 5;
  HilbertMapOptions o;
  o.gamma = 10.0;
  o.spacing = 0.2;
  o.margin = 0.5;
  o.epochs = 5;
  return HilbertMap<2>::fit(sampleTrainingData(world, s), o);
}

/// The fixture world's Hilbert map.
inline const HilbertMap<2>& fixtureMap() {
  static const HilbertMap<2> map = fitWorldMap(fixtureWorld());
  return map;
}

/// p = 0 everywhere (pure smoothness runs).
template <int D>
class ZeroField final : public OccupancyField<D> {
 public:
  explicit ZeroField(Box<D> b) : bounds_(b) {}
  double occupancy(const Vec<D>&) const override { return 0.0; }
  double occupancy(const Vec<D>&, Vec<D>& g) const override {
    g.setZero();
    return 0.0;
  }
  Box<D> bounds() const override { return bounds_; }
  double resolution() const override { return 0.1; }

 private:
  Box<D> bounds_;
};

/// A smooth analytic field: a logistic bump around a disc, p = sigma(k (r - |x - c|)).
class LogisticDisc final : public OccupancyField<2> {
 public:
  LogisticDisc(Vec<2> c, double r, double k) : c_(c), r_(r), k_(k) {}
  double occupancy(const Vec<2>& x) const override {
    return 1.0 / (1.0 + std::exp(-k_ * (r_ - (x - c_).norm())));
  }
  double occupancy(const Vec<2>& x, Vec<2>& g) const override {
    const double p = occupancy(x);
    const double n = std::max((x - c_).norm(), 1e-12);
    g = -k_ * p * (1 - p) * (x - c_) / n;
    return p;
  }
  Box<2> bounds() const override { return {Vec<2>(-10, -10), Vec<2>(10, 10)}; }
  double resolution() const override { return 0.1; }

 private:
  Vec<2> c_;
  double r_, k_;
};

/// An occupancy field from exact geometry: p = sigma(-k d(x)), d the world's signed distance,
/// so p < 0.5 exactly outside the obstacles (the global stage's oracle worlds).
template <int D>
class GeometryField final : public OccupancyField<D> {
 public:
  explicit GeometryField(World<D> w, double sharpness = 20.0, double resolution = 0.1)
      : world_(std::move(w)), k_(sharpness), resolution_(resolution) {}
  double occupancy(const Vec<D>& x) const override {
    return 1.0 / (1.0 + std::exp(k_ * world_.signedDistance(x)));
  }
  double occupancy(const Vec<D>& x, Vec<D>& g) const override {
    Vec<D> dg;
    const double d = world_.signedDistance(x, dg);
    const double p = 1.0 / (1.0 + std::exp(k_ * d));
    g = -k_ * p * (1 - p) * dg;
    return p;
  }
  Box<D> bounds() const override { return world_.bounds; }
  double resolution() const override { return resolution_; }
  const World<D>& world() const { return world_; }

 private:
  World<D> world_;
  double k_, resolution_;
};

/// A straight segment as a polyline.
template <int D>
PointSet<D> segment(const Vec<D>& a, const Vec<D>& b) {
  PointSet<D> p(2, D);
  p.row(0) = a.transpose();
  p.row(1) = b.transpose();
  return p;
}

/// A 10 m x 10 m maze with one solution: three walls from the sides leave gaps at alternate
/// ends (x in [8, 10], [0, 2], [8, 10]); start (1, 1), goal (1, 9).
inline World<2> mazeWorld() {
  World<2> w;
  w.bounds = {Vec<2>(0, 0), Vec<2>(10, 10)};
  w.boxes.push_back({Vec<2>(4, 2.5), Vec<2>(4, 0.15)});
  w.boxes.push_back({Vec<2>(6, 5), Vec<2>(4, 0.15)});
  w.boxes.push_back({Vec<2>(4, 7.5), Vec<2>(4, 0.15)});
  w.start = Vec<2>(1, 1);
  w.goal = Vec<2>(1, 9);
  return w;
}

/// The maze's shortest path: the taut string round the gaps' inner corners (m).
inline double mazeShortestLength() {
  const Vec<2> pts[] = {Vec<2>(1, 1),    Vec<2>(8, 2.35), Vec<2>(8, 2.65), Vec<2>(2, 4.85),
                        Vec<2>(2, 5.15), Vec<2>(8, 7.35), Vec<2>(8, 7.65), Vec<2>(1, 9)};
  double len = 0;
  for (int i = 1; i < 8; ++i) len += (pts[i] - pts[i - 1]).norm();
  return len;
}

/// One box off the start-goal line: the corridor below it is 2 sqrt(10) + 2 m long, the one
/// above 2 sqrt(13) + 2 m.
inline World<2> twoCorridorWorld() {
  World<2> w;
  w.bounds = {Vec<2>(0, 0), Vec<2>(10, 6)};
  w.boxes.push_back({Vec<2>(5, 3.5), Vec<2>(1, 1.5)});
  w.start = Vec<2>(1, 3);
  w.goal = Vec<2>(9, 3);
  return w;
}

/// A closed room round the start (walls 0.2 m thick): no path to the goal outside.
inline World<2> sealedWorld() {
  World<2> w;
  w.bounds = {Vec<2>(0, 0), Vec<2>(8, 6)};
  w.boxes.push_back({Vec<2>(3, 1.5), Vec<2>(1.6, 0.1)});
  w.boxes.push_back({Vec<2>(3, 4.5), Vec<2>(1.6, 0.1)});
  w.boxes.push_back({Vec<2>(1.5, 3), Vec<2>(0.1, 1.6)});
  w.boxes.push_back({Vec<2>(4.5, 3), Vec<2>(0.1, 1.6)});
  w.start = Vec<2>(3, 3);
  w.goal = Vec<2>(7, 3);
  return w;
}

/// A disc centred on the start-goal line: the straight line crosses it through its centre.
inline World<2> centreBlockedWorld() {
  World<2> w;
  w.bounds = {Vec<2>(0, 0), Vec<2>(6, 4)};
  w.discs.push_back({Vec<2>(3.0, 2.0), 0.7});
  w.start = Vec<2>(0.7, 2.0);
  w.goal = Vec<2>(5.3, 2.0);
  return w;
}

/// Its Hilbert map.
inline const HilbertMap<2>& centreBlockedMap() {
  static const HilbertMap<2> map = fitWorldMap(centreBlockedWorld());
  return map;
}

}  // namespace sfgmp::testing
