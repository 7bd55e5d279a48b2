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

/// The fixture world's Hilbert map (sparse features, as in the simulation study).
inline const HilbertMap<2>& fixtureMap() {
  static const HilbertMap<2> map = [] {
    WorldSamplingOptions s;
    s.seed = 5;
    HilbertMapOptions o;
    o.gamma = 10.0;
    o.spacing = 0.2;
    o.margin = 0.5;
    o.epochs = 5;
    return HilbertMap<2>::fit(sampleTrainingData(fixtureWorld(), s), o);
  }();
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

}  // namespace sfgmp::testing
